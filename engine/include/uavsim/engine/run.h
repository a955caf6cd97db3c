// One whole run into a run folder: the resolved scenario, telemetry.csv, towers.csv,
// decisions.csv, events.csv, contents.csv, summary.json, with dump_states the scheduler's input of
// every epoch, and the videos asked for.
// Every file is written under a temporary name and renamed when complete, so an interrupted or
// failed run never leaves a half-written file behind.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {

struct RunOptions {
  std::filesystem::path out_dir;  ///< created if missing
  double duration_s = 0.0;        ///< stop early; 0 runs every epoch of the plan
  bool dump_states = false;       ///< write states/epoch_<k>.json, the scheduler's input
  bool video = false;             ///< write video.mp4 (see run_video.h)
  /// Also write onboard_<uav>.mp4 from this UAV's own camera (see run_video.h).
  std::optional<int> onboard_video_uav = std::nullopt;
};

/// Called once per simulated second with the running simulation (progress display).
using ProgressFn = std::function<void(const Simulation&)>;

struct RunResult {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  int uavs_alive = 0;
};

/// Checks what `options` ask of `scenario` (an onboard video's UAV must be in the fleet):
/// std::invalid_argument saying what is allowed otherwise.
void CheckRunOptions(const Scenario& scenario, const RunOptions& options);

/// Runs `scenario` and writes the run folder. Options are checked by CheckRunOptions before the
/// folder is created. Throws std::runtime_error if a file cannot be written (the folder then
/// holds only files from complete earlier runs).
RunResult RunToFolder(const Scenario& scenario, const RunOptions& options, const ProgressFn& progress = {});

}  // namespace uavsim::engine
