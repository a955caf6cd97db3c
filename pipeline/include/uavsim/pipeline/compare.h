// `uavsim compare`: the policies flown on one scenario over the same seeds, each run's dataset
// rendered and its towers trained, and the comparison written as a report (scripts/report):
//   <out>/<policy>/seed<k>/   a run folder each, with dataset/, training.json and report.html
//   <out>/compare.json        what was compared: scenario, policies, seeds, run folders, wall time
//   <out>/report.html         the paper's figures and tables, and its findings checked
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/learning/training_run.h"
#include "uavsim/scheduler/policy.h"

namespace uavsim::pipeline {

struct CompareRequest {
  std::string scenario_file;                   ///< laid over the paper's; empty: the paper's
  std::vector<engine::ScenarioOverride> overrides;     ///< --set, applied to every run
  std::vector<std::string> policies = scheduler::PaperPolicyNames();
  int seeds = 1;                               ///< seeds scenario.seed, scenario.seed + 1, ...
  double duration_s = 0.0;                     ///< 0: every epoch
  bool train = true;                           ///< render the datasets and train the towers
  learning::TrainingOptions training;
  int test_frames_per_class = 300;
  std::filesystem::path out_dir;
};

/// What the comparison is doing, for a progress display: a line when a stage begins, and the
/// running simulation and training.
struct CompareProgress {
  std::function<void(const std::string& stage)> stage;
  engine::ProgressFn run;
  learning::TowerProgress training;
};

struct CompareResult {
  int runs = 0;
  double wall_s = 0.0;
  std::filesystem::path report;
};

/// Runs the comparison. Throws ScenarioError on a bad scenario or policy (before anything runs),
/// std::runtime_error if a file cannot be written or the report fails.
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
