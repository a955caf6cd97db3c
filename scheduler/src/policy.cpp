#include "uavsim/scheduler/policy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "field_error.h"
#include "lookahead_policy.h"
#include "matching_problem.h"
#include "random_matching.h"
#include "time_budget.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {

Policy::~Policy() = default;

ExternalPolicy::ExternalPolicy(std::string name, double epsilon, RewardKind reward)
    : name_(std::move(name)), epsilon_(epsilon), reward_(reward) {}

Decision ExternalPolicy::Decide(const State& state) {
  ValidateState(state);
  const int epoch = ++epoch_;
  std::vector<Assignment> matching = Match(state, epoch);
  try {
    CheckMatching(state, matching);
  } catch (const std::invalid_argument& e) {
    throw MatchingError("epoch " + std::to_string(epoch) + ": the " + name_ + " policy's matching: " + e.what());
  }
  Decision decision = DecisionFor(state, std::move(matching), epsilon_, reward_);
  decision.solver = "external";
  return decision;
}

namespace {

// The threshold policy's state of charge below which a UAV goes to charge.
constexpr double kThresholdSoc = 0.5;

// proposed, comp1, comp2, exact: the exact one-step optimum, anytime beyond the node limit the
// time budget buys at the state's size.
class ExactPolicy : public Policy {
 public:
  ExactPolicy(std::string name, double epsilon, RewardKind kind, double time_budget_s)
      : name_(std::move(name)), epsilon_(epsilon), kind_(kind), time_budget_s_(time_budget_s) {}
  Decision Decide(const State& state) override {
    return SolveExact(state, epsilon_, kind_, NodeLimit(state, time_budget_s_));
  }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  double epsilon_;
  RewardKind kind_;
  double time_budget_s_;
};

// comp3: a uniformly random feasible matching; the generator carries over between epochs.
class RandomPolicy : public Policy {
 public:
  RandomPolicy(double epsilon, RewardKind kind, std::uint64_t seed)
      : epsilon_(epsilon), kind_(kind), rng_(seed) {}
  Decision Decide(const State& state) override {
    ValidateState(state);
    Decision decision = DecisionFor(state, RandomFeasibleMatching(state, rng_), epsilon_, kind_);
    SetProof(decision, "random", std::numeric_limits<double>::quiet_NaN(), 0);
    return decision;
  }
  std::string name() const override { return "comp3"; }

 private:
  double epsilon_;
  RewardKind kind_;
  world::Rng rng_;
};

// nearest and threshold: UAVs below `soc_below`, lowest state of charge first (ties by index),
// each to the nearest tower (ties by index) that is feasible and has a free panel.
class NearestTowerPolicy : public Policy {
 public:
  NearestTowerPolicy(std::string name, double soc_below, double epsilon, RewardKind kind)
      : name_(std::move(name)), soc_below_(soc_below), epsilon_(epsilon), kind_(kind) {}

  Decision Decide(const State& state) override {
    ValidateState(state);
    std::vector<int> order;
    for (int j = 0; j < static_cast<int>(state.uavs.size()); ++j) {
      if (state.uavs[j].alive && Soc(state, j) < soc_below_) order.push_back(j);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return Soc(state, a) < Soc(state, b); });
    std::vector<int> free_panels;
    for (const TowerSnapshot& t : state.towers) free_panels.push_back(t.panels);
    std::vector<Assignment> matching;
    for (int j : order) {
      int nearest = -1;
      double nearest_m = std::numeric_limits<double>::infinity();
      for (int i = 0; i < static_cast<int>(state.towers.size()); ++i) {
        if (free_panels[i] == 0 || !Feasible(state, j, i)) continue;
        const double distance_m = (state.towers[i].panel_xyz - state.uavs[j].xyz).norm();
        if (distance_m < nearest_m) {
          nearest = i;
          nearest_m = distance_m;
        }
      }
      if (nearest < 0) continue;
      --free_panels[nearest];
      matching.push_back({state.uavs[j].id, state.towers[nearest].id});
    }
    Decision decision = DecisionFor(state, std::move(matching), epsilon_, kind_);
    SetProof(decision, "rule", std::numeric_limits<double>::quiet_NaN(), 0);
    return decision;
  }
  std::string name() const override { return name_; }

 private:
  static double Soc(const State& state, int j) {
    return state.uavs[j].energy_j / state.uavs[j].capacity_j;
  }

  std::string name_;
  double soc_below_;
  double epsilon_;
  RewardKind kind_;
};

}  // namespace

const std::vector<PolicyInfo>& PolicyRegistry() {
  static const std::vector<PolicyInfo> registry = {
      {"proposed", "the paper's: the exact one-step optimum of the reward, epsilon 0.5", "#1f5fa8", true},
      {"comp1", "the paper's energy-only comparison: the exact one-step optimum, epsilon 0", "#2e9e44", true},
      {"comp2", "the paper's data-only comparison: the exact one-step optimum, epsilon 1", "#e8820c", true},
      {"comp3", "the paper's random comparison: a uniformly random feasible matching", "#8a8a8a", true},
      {"exact", "the exact one-step optimum with the epsilon given", "#8e5cc2", false},
      {"lookahead", "a finite-horizon MDP over 3 epochs, discount 0.95", "#8c564b", false},
      {"nearest", "lowest state of charge first, each to its nearest free feasible tower", "#d45fae", false},
      {"threshold", "UAVs below state of charge 0.5, lowest first, each to its nearest free tower", "#17a2b8",
       false},
  };
  return registry;
}

std::vector<std::string> PolicyNames() {
  std::vector<std::string> names;
  for (const PolicyInfo& p : PolicyRegistry()) names.push_back(p.name);
  return names;
}

std::vector<std::string> PaperPolicyNames() {
  std::vector<std::string> names;
  for (const PolicyInfo& p : PolicyRegistry()) {
    if (p.paper) names.push_back(p.name);
  }
  return names;
}

std::unique_ptr<Policy> MakePolicy(const std::string& name, double epsilon, RewardKind reward,
                                   std::uint64_t seed, double time_budget_s) {
  const auto names = PolicyNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw std::invalid_argument("unknown policy '" + name + "'; allowed: " + AllowedText(PolicyNames()));
  }
  CheckTimeBudget(time_budget_s);
  if (std::isnan(epsilon) || epsilon > 1.0) {
    throw std::invalid_argument("epsilon = " + NumberText(epsilon) +
                                ": must be in [0, 1], or negative for the policy's default");
  }
  const bool given = epsilon >= 0.0;
  const auto or_default = [&](double fallback) { return given ? epsilon : fallback; };
  const auto exact = [&](double eps) {
    return std::make_unique<ExactPolicy>(name, eps, reward, time_budget_s);
  };
  if (name == "proposed") return exact(or_default(0.5));
  if (name == "comp1") return exact(or_default(0.0));
  if (name == "comp2") return exact(or_default(1.0));
  if (name == "exact") {
    if (!given) {
      throw std::invalid_argument(
          "policy 'exact' needs an epsilon in [0, 1]; 'proposed', "
          "'comp1' and 'comp2' are exact with 0.5, 0 and 1");
    }
    return exact(epsilon);
  }
  if (name == "comp3") {
    return std::make_unique<RandomPolicy>(or_default(kReportEpsilon), reward, seed);
  }
  if (name == "lookahead") {
    LookaheadOptions options;
    options.epsilon = or_default(options.epsilon);
    options.reward = reward;
    options.time_budget_s = time_budget_s;
    return MakeLookaheadPolicy(options);
  }
  if (name == "nearest") {
    // Everyone qualifies: the threshold is above any state of charge.
    return std::make_unique<NearestTowerPolicy>(name, std::numeric_limits<double>::infinity(),
                                                or_default(kReportEpsilon), reward);
  }
  return std::make_unique<NearestTowerPolicy>(name, kThresholdSoc, or_default(kReportEpsilon),
                                              reward);
}

}  // namespace uavsim::scheduler
