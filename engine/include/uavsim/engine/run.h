// One whole run into a run folder: the resolved scenario, telemetry.csv and summary.json.
// Every file is written under a temporary name and renamed when complete, so an interrupted or
// failed run never leaves a half-written file behind.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {

struct RunOptions {
  std::filesystem::path out_dir;  ///< created if missing
  std::string policy = "none";    ///< the scheduling policy (only "none" until the scheduler lands)
  double duration_s = 0.0;        ///< stop early; 0 runs every epoch of the plan
};

/// Called once per simulated second with the running simulation (progress display).
using ProgressFn = std::function<void(const Simulation&)>;

struct RunResult {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  int uavs_alive = 0;
};

/// The telemetry header, exactly as written.
inline constexpr const char* kTelemetryHeader =
    "t_s,uav,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,thrust_n,power_w,energy_j,soc,mode";

/// Runs `scenario` and writes the run folder. Throws std::runtime_error if a file cannot be
/// written (the folder then holds only files from complete earlier runs).
RunResult RunToFolder(const Scenario& scenario, const RunOptions& options, const ProgressFn& progress = {});

}  // namespace uavsim::engine
