// `uavsim compare`: the policies over the same seeds as a sweep, trained, into one report.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "uavsim/learning/training_run.h"
#include "uavsim/sweep/sweep.h"
#include "uavsim/pipeline/compare.h"
#include "uavsim/scheduler/policy.h"

namespace uavsim::app {
namespace {

struct CompareArgs {
  std::string scenario;
  std::string policies = CommaList(scheduler::PaperPolicyNames());
  int seeds = 0;
  bool no_train = false;
  std::string out;
  double duration_s = 0.0;
  std::vector<std::string> sets;
  std::string model = "cnn";
  int epochs = 20;
  int jobs = 0;
  int threads = 1;
  int test_frames = 300;
  bool quiet = false;
  bool force = false;
};

/// Seeds by default: ten without training, three with it (each trained run costs minutes here).
constexpr int kDefaultSeeds = 10;
constexpr int kDefaultTrainedSeeds = 3;

/// `uavsim compare`: the policies over the same seeds, trained, into one report.
void Compare(const CompareArgs& a) {
  pipeline::CompareRequest request;
  request.scenario_file = a.scenario;
  for (const std::string& s : a.sets) request.overrides.push_back(engine::ParseOverride(s));
  request.policies.clear();
  std::stringstream list(a.policies);
  for (std::string p; std::getline(list, p, ',');) {
    if (p.empty())
      throw UsageError("--policies " + a.policies + ": expected names separated by commas");
    request.policies.push_back(p);
  }
  if (request.policies.empty()) throw UsageError("--policies: expected at least one policy");
  request.seeds = a.seeds > 0 ? a.seeds : a.no_train ? kDefaultSeeds : kDefaultTrainedSeeds;
  request.duration_s = a.duration_s;
  request.train = !a.no_train;
  request.model = a.model;
  request.epochs = a.epochs;
  request.train_threads = a.threads;
  request.jobs = a.jobs;
  request.test_frames_per_class = a.test_frames;
  const engine::Scenario first = LoadScenario(a.scenario, a.sets, std::nullopt);
  request.out_dir = a.out.empty() ? std::filesystem::path("runs") / ("compare-" + first.name)
                                  : std::filesystem::path(a.out);

  const bool primary = sweep::LauncherRank() == 0;  // under MPI, rank 0 alone claims and speaks
  const bool speaks = !a.quiet && primary;
  if (primary) ClaimOutput(request.out_dir, "compare", "--out " + request.out_dir.string(), a.force, Restart::kResume, a.quiet);
  if (speaks) {
    std::fprintf(stderr, "compare: %zu policies x %d seeds%s into %s\n", request.policies.size(),
                 request.seeds, request.train ? ", each rendered and trained" : "",
                 request.out_dir.c_str());
    if (request.train && a.model != "cnn")
      std::fprintf(stderr, "note: %s on a CPU takes long; cnn is the CPU default\n", a.model.c_str());
  }
  std::optional<SweepProgressLine> line(std::in_place, speaks);
  pipeline::CompareProgress progress;
  progress.sweep = [&](const sweep::SweepProgress& p) { line->Update(p); };
  progress.stage = [&](const std::string& stage) {
    line.reset();
    if (speaks) std::fprintf(stderr, "%s\n", stage.c_str());
  };
  const pipeline::CompareResult result = pipeline::RunComparison(request, progress);
  if (primary) FinishOutput(request.out_dir);
  if (speaks && result.primary) {
    std::printf("compared %zu policies over %d seed(s) (%d runs) in %.0f s; report: %s\n",
                request.policies.size(), request.seeds, result.runs, result.wall_s,
                result.report.c_str());
  }
}

}  // namespace

void AddCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CompareArgs& compare = *args;
  CLI::App* compare_cmd =
      app.add_subcommand("compare",
                         "Fly the policies over the same seeds as a sweep, train the towers, and "
                         "write report.html with the paper's figures and its findings judged "
                         "over the seeds");
  compare_cmd
      ->add_option(
          "scenario", compare.scenario,
          "Scenario TOML laid over the paper's, or a built-in scenario: paper (the default), city, realistic")
      ->check(ScenarioFileOrName());
  compare_cmd->add_option("--policies", compare.policies,
                          "Policies, comma-separated, of " + CommaList(scheduler::PolicyNames()) +
                              ", none and py:FILE.py (uavsim policies; docs/python.md)")
      ->capture_default_str();
  compare_cmd
      ->add_option("--seeds", compare.seeds,
                   "Seeds per policy: the scenario's seed and the next ones (default: " +
                       std::to_string(kDefaultSeeds) + ", " + std::to_string(kDefaultTrainedSeeds) +
                       " when training)")
      ->check(CLI::Range(1, 1000));
  compare_cmd->add_flag("--no-train", compare.no_train,
                        "Skip datasets and training (energy, data and fairness only)");
  compare_cmd->add_option("--out", compare.out,
                          "Output folder (default: runs/compare-<scenario>); a comparison started "
                          "again there flies only the runs it has not finished");
  compare_cmd
      ->add_option("--duration", compare.duration_s,
                   "Stop each run after S simulated seconds (default: every epoch)")
      ->check(Positive("a number of seconds"));
  compare_cmd->add_option("--set", compare.sets,
                          "Override a scenario key in every run (repeatable)");
  compare_cmd
      ->add_option("--model", compare.model,
                   "Tower model: cnn (CPU default), resnet18, resnet50, vgg16")
      ->check(CLI::IsMember(uavsim::learning::ModelNames()))
      ->capture_default_str();
  compare_cmd->add_option("--epochs", compare.epochs, "Training epochs (the paper: 20)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  compare_cmd->add_option("--jobs", compare.jobs, "Runs at once (default: the machine's cores)")
      ->check(CLI::Range(1, 1024));
  compare_cmd
      ->add_option("--threads", compare.threads,
                   "Threads of each run's training (the runs at once share the cores)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  compare_cmd->add_option("--test-frames", compare.test_frames, "Held-out test frames per class")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  compare_cmd->add_flag("--quiet", compare.quiet, "Print nothing but errors");
  compare_cmd->add_flag("--force", compare.force,
                        "Empty the output folder first: start afresh instead of going on where an "
                        "interrupted comparison stopped (docs/faults.md)");
  compare_cmd->callback([args] { Compare(*args); });
}

}  // namespace uavsim::app
