// One whole run into a run folder: the resolved scenario, telemetry.csv, towers.csv,
// decisions.csv, events.csv, contents.csv, summary.json, with dump_states the scheduler's input of
// every epoch, and the videos asked for.
// Every file is written under a temporary name and renamed when complete, and the folder holds an
// INCOMPLETE marker while its files are written (records/writing.h, docs/faults.md), so an
// interrupted or failed run never leaves a half-written file behind.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {

/// Something that records a run beside its records, as the videos do: it sees the simulation at
/// the start and after every tick, and writes its files into the run folder at the end.
class RunRecorder {
 public:
  /// Entries a recorder adds to summary.json, in order: name and integer value.
  using SummaryEntries = std::vector<std::pair<std::string, std::int64_t>>;

  virtual ~RunRecorder() = default;
  /// The simulation before its first tick and after each.
  virtual void Observe(const Simulation& sim) = 0;
  /// The run is over: writes what it recorded into `out_dir` (atomically, as every file of a run
  /// folder) and says what summary.json should add.
  virtual SummaryEntries Finish(const Simulation& sim, const std::filesystem::path& out_dir) = 0;
};

struct RunOptions {
  std::filesystem::path out_dir;  ///< created if missing
  double duration_s = 0.0;        ///< stop early; 0 runs every epoch of the plan
  bool dump_states = false;       ///< write states/epoch_<k>.json, the scheduler's input
  /// Recorders of the run, not owned; each finishes, in order, after the records are written.
  std::vector<RunRecorder*> recorders = {};
};

/// Called once per simulated second with the running simulation (progress display).
using ProgressFn = std::function<void(const Simulation&)>;

struct RunResult {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  int uavs_alive = 0;
  std::string deaths;  ///< the dead by cause (DeathsText), empty when none died
};

/// summary.json of `sim` as it stands, `wall_s` its wall time so far (what RunToFolder writes,
/// less what the recorders add).
std::string SummaryJson(const Simulation& sim, double wall_s);

/// The records a run keeps as it goes (telemetry.csv and towers.csv, in temporary files) and the
/// run folder they end in: what RunToFolder writes, and what a simulation stepped from elsewhere
/// (the Python module's Simulation.write) writes the same way.
class RunLog {
 public:
  /// Starts the records of `sim` before its first tick: the headers and the rows of t = 0.
  explicit RunLog(const Simulation& sim);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// After each tick of `sim`: the rows due at its time.
  void Observe(const Simulation& sim);
  /// Writes the run folder of `sim` as it stands into `out_dir` (created if missing), every file
  /// atomically: the records, the recorders' files, scenario.toml and summary.json, whose wall
  /// time runs from `started` to when the recorders are done. Returns that wall time [s]. The
  /// folder is marked incomplete from the first file to the last. The log goes on and can write
  /// again. Throws records::WriteError if a file cannot be written (the marker then stays).
  double Write(const Simulation& sim, const std::filesystem::path& out_dir, bool dump_states,
               std::chrono::steady_clock::time_point started, const std::vector<RunRecorder*>& recorders = {}) const;

 private:
  std::FILE* telemetry_;
  std::FILE* towers_;
  std::int64_t towers_every_;
};

/// Runs `scenario` and writes the run folder. Throws records::WriteError if a file cannot be
/// written: the folder then holds complete files only, and its INCOMPLETE marker.
RunResult RunToFolder(const Scenario& scenario, const RunOptions& options, const ProgressFn& progress = {});

}  // namespace uavsim::engine
