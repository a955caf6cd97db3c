// `uavsim compare`: the policies flown on one scenario over the same seeds as a sweep
// (docs/sweeps.md), each run's dataset rendered and its towers trained, and the comparison
// written as a report (scripts/report) that judges the paper's findings over the seeds:
//   <out>/runs/<policy>-s<seed>/   a run folder each, with dataset/ and training.json when trained
//   <out>/results.csv, timings.csv, sweep.toml   the sweep's
//   <out>/compare.json        what was compared: scenario, policies, seeds, run folders, wall time
//   <out>/report.html         the paper's figures and tables, and its findings judged
//   <out>/findings.json       the findings, with their paired differences and intervals
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/sweep/sweep.h"

namespace uavsim::pipeline {

struct CompareRequest {
  std::string scenario_file;                   ///< laid over the paper's; empty: the paper's
  std::vector<engine::ScenarioOverride> overrides;     ///< --set, applied to every run
  std::vector<std::string> policies = scheduler::PaperPolicyNames();
  int seeds = 10;                              ///< seeds scenario.seed, scenario.seed + 1, ...
  double duration_s = 0.0;                     ///< 0: every epoch
  bool train = true;                           ///< render the datasets and train the towers
  std::string model = "cnn";                   ///< the towers' (uavsim train --model)
  int epochs = 20;
  int train_threads = 1;                       ///< each training's: the runs at once share the cores
  int test_frames_per_class = 300;
  int jobs = 0;                                ///< runs at once; 0: the machine's cores
  std::filesystem::path out_dir;
};

/// What the comparison is doing, for a progress display: a line when a stage begins, and the
/// sweep's figures as each run ends.
struct CompareProgress {
  std::function<void(const std::string& stage)> stage;
  std::function<void(const sweep::SweepProgress&)> sweep;
};

struct CompareResult {
  int runs = 0;
  double wall_s = 0.0;  ///< the whole comparison, its report included
  std::filesystem::path report;
  /// Whether this process wrote the comparison: false on an MPI job's ranks other than 0.
  bool primary = true;
};

/// Runs the comparison, its runs resumed as a sweep's are. Throws ScenarioError on a bad scenario
/// or policy (before anything runs), std::runtime_error naming the runs that failed (the others
/// are kept), or if a file cannot be written or the report fails.
CompareResult RunComparison(const CompareRequest& request, const CompareProgress& progress = {});

/// Every policy a run can fly, as the reports draw them: "none" (no charging) and then the
/// scheduler's registry (scheduler::PolicyRegistry()).
std::vector<scheduler::PolicyInfo> RunPolicies();

/// RunPolicies() as the JSON array `uavsim policies --json` prints and scripts/report reads:
/// objects with name, summary, colour and paper.
std::string RunPoliciesJson();

/// Writes `run_dir/report.html` for one run folder with scripts/report. Throws std::runtime_error
/// with the script's exit status if it fails.
void WriteRunReport(const std::filesystem::path& run_dir);
/// scripts/report --sweep: `sweep_dir`/report.html and statistics.csv of a sweep's results.
void WriteSweepReport(const std::filesystem::path& sweep_dir);

}  // namespace uavsim::pipeline
