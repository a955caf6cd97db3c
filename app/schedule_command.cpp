// `uavsim schedule`: one scheduling decision for a state file.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "cli.h"
#include "commands.h"
#include "uavsim/engine/python_policy.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state_json.h"

namespace uavsim::app {
namespace {

struct ScheduleArgs {
  std::string state_file;
  std::string policy = scheduler::PolicyNames().front();
  std::string epsilon;
  std::string reward = scheduler::RewardNames().front();
  std::uint64_t seed = 1;
  std::string time_budget = "1";
};

/// `uavsim schedule`: one decision for a state file, as JSON on stdout, with the wall time the
/// decision took (docs/scheduler.md section 11).
void Schedule(const ScheduleArgs& a) {
  std::ifstream in(a.state_file, std::ios::binary);
  if (!in) throw UsageError(a.state_file + ": cannot open the state file");
  std::ostringstream text;
  text << in.rdbuf();
  double epsilon = scheduler::kPolicyDefaultEpsilon;
  if (!a.epsilon.empty()) {
    char* end = nullptr;
    epsilon = std::strtod(a.epsilon.c_str(), &end);
    if (end == a.epsilon.c_str() || *end != '\0' || !(epsilon >= 0.0 && epsilon <= 1.0)) {
      throw UsageError("--epsilon " + a.epsilon + ": expected a number in [0, 1]");
    }
  }
  scheduler::RewardKind kind;
  try {
    kind = scheduler::RewardFromName(a.reward);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--" + std::string(e.what()));
  }
  char* budget_end = nullptr;
  const double time_budget_s = std::strtod(a.time_budget.c_str(), &budget_end);
  if (budget_end == a.time_budget.c_str() || *budget_end != '\0' || !(time_budget_s > 0.0) ||
      !std::isfinite(time_budget_s)) {
    throw UsageError("--time-budget " + a.time_budget + ": expected a number of seconds > 0");
  }
  std::unique_ptr<scheduler::Policy> policy;
  try {
    policy = engine::MakeAnyPolicy(a.policy, epsilon, kind, a.seed, time_budget_s);
  } catch (const engine::PythonPolicyError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--policy ") + a.policy + ": " + e.what());
  }
  scheduler::State state;
  try {
    state = scheduler::StateFromJson(text.str());
  } catch (const scheduler::StateError& e) {
    throw UsageError(a.state_file + ": " + e.what());
  }
  const auto start = std::chrono::steady_clock::now();
  const scheduler::Decision decision = policy->Decide(state);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s\n", scheduler::DecisionToJson(decision, wall_s).c_str());
  return;
}

}  // namespace

void AddScheduleCommand(CLI::App& app) {
  auto args = std::make_shared<ScheduleArgs>();
  ScheduleArgs& schedule = *args;
  CLI::App* schedule_cmd =
      app.add_subcommand("schedule", "Print one scheduling decision for a state file as JSON");
  schedule_cmd
      ->add_option("--state", schedule.state_file,
                   "State JSON (the format of states/epoch_<k>.json)")
      ->required();
  schedule_cmd->add_option("--policy", schedule.policy,
                           "Policy: " + NameList("", scheduler::PolicyNames()) + ", or py:FILE.py (docs/python.md)");
  schedule_cmd->add_option("--epsilon", schedule.epsilon,
                           "Weight on R_data in [0, 1] (default: the policy's own)");
  schedule_cmd->add_option("--reward", schedule.reward,
                           "Reward: " + NameList("", scheduler::RewardNames()));
  schedule_cmd->add_option("--seed", schedule.seed, "Seed of comp3's random matching")
      ->capture_default_str();
  schedule_cmd
      ->add_option("--time-budget", schedule.time_budget,
                   "Seconds per decision, as a deterministic node limit of the search "
                   "(docs/scheduler.md section 11)")
      ->capture_default_str();
  schedule_cmd->callback([args] { Schedule(*args); });
}

}  // namespace uavsim::app
