#include "uavsim/pipeline/compare.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "uavsim/records/writing.h"
#include "uavsim/engine/data_dir.h"
#include "uavsim/engine/python_policy.h"

extern char** environ;

namespace uavsim::pipeline {
namespace {

namespace fs = std::filesystem;
using engine::Scenario;
using engine::ScenarioOverride;

Scenario LoadFor(const CompareRequest& request, const std::string& policy, std::int64_t seed) {
  std::vector<ScenarioOverride> overrides = request.overrides;
  overrides.push_back({"scheduler.policy", policy, "--policies " + policy});
  if (seed >= 0) overrides.push_back({"scenario.seed", std::to_string(seed), "seed " + std::to_string(seed)});
  return engine::LoadScenarioArgument(request.scenario_file, overrides);
}

/// Runs scripts/report with `args`; its own messages go to stderr, its confirmation is dropped.
void RunReportScript(const std::vector<std::string>& args) {
  const std::string script = engine::ReportScript().string();
  // The script reads the runs and the policy registry through this program when it is uavsim;
  // from another (a test, a program of the user's) it finds uavsim itself.
  const fs::path running = engine::RunningProgram();
  const std::string program = running.filename() == "uavsim" ? running.string() : std::string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(script.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  if (!program.empty()) {
    argv.push_back(const_cast<char*>("--uavsim"));
    argv.push_back(const_cast<char*>(program.c_str()));
  }
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, script.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("cannot start " + script + " (" + std::strerror(spawned) + ")");
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(script + " failed (status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                             "); the run folders are complete, rerun it by hand");
  }
}

}  // namespace

std::vector<scheduler::PolicyInfo> RunPolicies() {
  std::vector<scheduler::PolicyInfo> policies = {
      {"none", "no charging: the UAVs survey until their batteries run out", "#222222", false}};
  const auto& registry = scheduler::PolicyRegistry();
  policies.insert(policies.end(), registry.begin(), registry.end());
  return policies;
}

std::string RunPoliciesJson() {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const scheduler::PolicyInfo& p : RunPolicies()) {
    list.push_back({{"name", p.name}, {"summary", p.summary}, {"colour", p.colour}, {"paper", p.paper}});
  }
  return list.dump();
}

void WriteRunReport(const fs::path& run_dir) { RunReportScript({run_dir.string()}); }

void WriteSweepReport(const fs::path& sweep_dir) { RunReportScript({"--sweep", sweep_dir.string()}); }

CompareResult RunComparison(const CompareRequest& request, const CompareProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  // A py:FILE policy goes by its label (py-<stem>) in folders and plots; labels must differ.
  std::vector<std::string> labels;
  for (const std::string& policy : request.policies) {
    const std::string label = engine::PolicyLabel(policy);
    if (std::find(labels.begin(), labels.end(), label) != labels.end()) {
      throw engine::ScenarioError("--policies: '" + policy + "' goes by the name '" + label +
                                  "' of another policy; name the files apart");
    }
    labels.push_back(label);
  }
  const Scenario first = LoadFor(request, request.policies.front(), -1);
  sweep::SweepSpec spec;
  spec.name = "compare-" + first.name;
  spec.scenario = request.scenario_file.empty() ? "paper" : request.scenario_file;
  spec.policies = request.policies;
  for (int k = 0; k < request.seeds; ++k) spec.seeds.push_back(first.seed + k);
  if (request.duration_s > 0.0) spec.duration_s = request.duration_s;
  spec.render = spec.train = request.train;
  spec.set = request.overrides;
  // Every scenario is loaded before anything runs, so a bad policy or key costs no simulation.
  const std::vector<sweep::SweepPoint> points = sweep::Points(spec);
  for (const sweep::SweepPoint& point : points) engine::LoadScenarioArgument(spec.scenario, point.overrides);

  sweep::SweepOptions options;
  options.out_dir = request.out_dir;
  options.jobs = request.jobs;
  options.run_args = {"--test-frames", std::to_string(request.test_frames_per_class)};
  options.train_args = {"--model", request.model, "--epochs", std::to_string(request.epochs)};
  options.train_threads = request.train_threads;
  const sweep::SweepResult swept = sweep::RunSweep(spec, options, progress.sweep);
  CompareResult result;
  result.primary = swept.primary;
  if (!swept.primary) return result;
  std::string failures;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (swept.results[k].status != sweep::PointResult::Status::kFailed) continue;
    failures += "\n  " + points[k].id + ": " + swept.results[k].error;
  }
  if (!failures.empty()) {
    throw std::runtime_error("compare: runs failed (their messages are in " +
                             (request.out_dir / "logs").string() +
                             "; compare started again flies only these):" + failures);
  }

  nlohmann::ordered_json manifest;
  manifest["scenario"] = first.name;
  manifest["policies"] = labels;
  manifest["seeds"] = spec.seeds;
  manifest["trained"] = request.train;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const sweep::SweepPoint& point : points) {
    runs.push_back({{"policy", engine::PolicyLabel(point.policy)},
                    {"seed", point.seed},
                    {"dir", (fs::path("runs") / point.id).string()}});
  }
  manifest["runs"] = runs;
  result.runs = static_cast<int>(points.size());
  manifest["wall_s"] = swept.wall_s;
  records::WriteTextAtomically(request.out_dir / "compare.json", manifest.dump(2) + "\n");
  if (progress.stage) progress.stage("writing the report");
  RunReportScript({"--compare", request.out_dir.string()});
  result.report = request.out_dir / "report.html";
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace uavsim::pipeline
