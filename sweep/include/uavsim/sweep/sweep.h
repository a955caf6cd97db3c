// Sweeps (docs/sweeps.md): a grid of runs, policies x seeds x parameter values, from one TOML
// file, each point a run folder as `uavsim run` writes it, gathered into results.csv. The file is
// strict like a scenario: every key known, every value checked, messages with file:line.
//
//   [sweep]
//   name = "speed-and-panels"
//   scenario = "paper"          # a built-in name or a scenario file; the overrides go over it
//   policies = ["proposed", "comp1", "comp2", "comp3"]
//   seeds = 10                  # 1..10, or a list [3, 7, 11]
//   duration_s = 6000           # optional
//   render = false              # render each run's dataset
//   train = false               # train each run's towers (renders too)
//   [sweep.set]                 # overrides of every run
//   "fleet.altitude_m" = 100.0
//   [sweep.grid]                # the cartesian product of these
//   "fleet.cruise_speed_mps" = [15.0, 20.0]
//   "towers.panels" = [1, 2]
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/engine/scenario.h"

namespace uavsim::sweep {

/// A sweep file that is not one: the message starts with file:line and says what is allowed.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One key of [sweep.grid]: its values as TOML text, in the file's order.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

struct SweepSpec {
  std::string name;
  std::string scenario = "paper";
  std::vector<std::string> policies;
  std::vector<std::int64_t> seeds;
  std::optional<double> duration_s;
  bool render = false;
  bool train = false;                         ///< implies render
  std::vector<engine::ScenarioOverride> set;  ///< [sweep.set], in the file's order
  std::vector<GridAxis> grid;                 ///< [sweep.grid], in the file's order
  std::filesystem::path file;                 ///< where it was read from (messages)
};

/// Reads and checks a sweep file: unknown keys, values of the wrong type or range, keys of
/// [sweep.set] and [sweep.grid] that are not scenario keys (docs/scenario-keys.md), and policies
/// the scenario refuses throw SweepError naming file:line. A value of the grid that one point's
/// scenario refuses is that point's failure, not the file's (RunSweep records it).
SweepSpec LoadSweepFile(const std::filesystem::path& file);

/// The sweep as TOML, seeds listed: DIR/sweep.toml.
std::string ResolvedSweepToml(const SweepSpec& spec);

/// One run of the sweep.
struct SweepPoint {
  std::string id;  ///< its folder under runs/: "<policy>-s<seed>", "g<k>-" in front with a grid
  int grid_index = -1;  ///< into the grid's cartesian product (last key fastest), -1 without a grid
  std::string policy;
  std::int64_t seed = 0;
  std::vector<std::string> grid_values;  ///< TOML text, one a grid key
  /// Everything laid over the sweep's scenario: [sweep.set], the grid values, policy, seed.
  std::vector<engine::ScenarioOverride> overrides;
};

/// Every point, grid point by grid point, then policy, then seed.
std::vector<SweepPoint> Points(const SweepSpec& spec);

struct SweepOptions {
  std::filesystem::path out_dir;
  int jobs = 0;  ///< runs at once; 0: the machine's cores
  /// The uavsim program each run is flown by (a child process each); empty: this one.
  std::filesystem::path program;
  /// Added to each point's `uavsim run` and `uavsim train` (compare's dataset and training
  /// options). A finished point is one of the same scenario whatever these were.
  std::vector<std::string> run_args;
  std::vector<std::string> train_args;
  int train_threads = 1;  ///< each training's threads: the runs at once share the cores
};

/// How a point ended.
struct PointResult {
  enum class Status { kDone, kSkipped, kFailed };
  Status status = Status::kFailed;
  std::string error;  ///< why it failed, a line
  double wall_s = 0.0;
};

/// What the sweep stands at, after each point ends.
struct SweepProgress {
  int done = 0;  ///< finished now or before (skipped)
  int failed = 0;
  int running = 0;
  int left = 0;  ///< not started
  double elapsed_s = 0.0;
  double to_go_s = -1.0;  ///< estimate from the runs finished here; negative: none yet
};

struct SweepResult {
  std::vector<SweepPoint> points;
  std::vector<PointResult> results;  ///< one a point
  double wall_s = 0.0;
  /// Whether this process wrote the results: false on an MPI job's ranks other than 0.
  bool primary = true;
};

/// Runs every point not finished before into out_dir/runs/<id>/ (under MPI: RunSweepUnderMpi) (a
/// run folder is finished when its summary.json is there, and training.json when trained, and its
/// scenario.toml is the point's resolved scenario to the byte), up to `jobs` at once, each by the
/// program in a process of its own; a point that fails (its scenario refused, its run's exit
/// status) is recorded and the sweep goes on. Writes out_dir/sweep.toml, results.csv
/// (deterministic) and timings.csv (the wall times), and each failed run's messages to
/// out_dir/logs/<id>.txt.
SweepResult RunSweep(const SweepSpec& spec, const SweepOptions& options,
                     const std::function<void(const SweepProgress&)>& progress = {});

/// Whether this process is a rank of an MPI job (started by Open MPI's mpirun, or Slurm's srun
/// with PMIx): RunSweep then shares the points out over the ranks.
bool UnderMpi();

/// The environment variable a sweep sets for each run and training it starts: the sweep's pid.
inline constexpr const char* kSweepParentVariable = "UAVSIM_SWEEP_PARENT";

/// For a program a sweep started (kSweepParentVariable set): it is killed when the sweep's
/// process ends, so a sweep killed with `kill -9` leaves no run going on in its folder
/// (docs/faults.md). The variable is removed, so that what this program starts does not follow.
void FollowParentSweep();

/// This process's rank as the MPI launcher tells it, before MPI starts; 0 outside MPI.
int LauncherRank();

/// RunSweep under MPI: rank 0 checks each point and hands it to the next rank that asks, itself
/// included, one run at a time a rank, and writes the files once every point is back; the run
/// folders are written by the ranks' runs into out_dir, which every rank must see. The results
/// are those of a sweep on one machine, to the byte.
SweepResult RunSweepUnderMpi(const SweepSpec& spec, const SweepOptions& options,
                             const std::function<void(const SweepProgress&)>& progress);

/// results.csv of `points` as their run folders under `out_dir` stand: one row a point, its id,
/// policy, seed, grid values, status and error, then every scalar of summary.json but the
/// wall-clock ones and those already named, then training.json's totals when `trained`.
std::string ResultsCsv(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                       const std::vector<PointResult>& results,
                       const std::filesystem::path& out_dir);

}  // namespace uavsim::sweep
