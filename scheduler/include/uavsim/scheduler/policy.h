// Scheduling policies (paper §IV-A): the paper's proposed / comp1 / comp2 / comp3, an exact
// one-step optimum with any epsilon, a finite-horizon lookahead, and two baselines a practitioner
// tries first. docs/scheduler.md section 5, "Policies", describes each.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// Pass as MakePolicy's epsilon to get the policy's own default.
inline constexpr double kPolicyDefaultEpsilon = -1.0;

/// The epsilon that policies optimizing no reward (comp3, nearest, threshold, and policies from
/// outside the scheduler) report their decisions' reward with when none is given.
inline constexpr double kReportEpsilon = 0.5;

/// MakePolicy's default time budget per decision [s] (docs/scheduler.md section 11).
inline constexpr double kPolicyDefaultTimeBudgetS = 1.0;

/// A policy maps a state to a matching. Decide validates the state (StateError) and may keep
/// state between calls (comp3's random generator).
class Policy {
 public:
  virtual ~Policy();
  /// The matching for this epoch, with its one-step reward (policy's epsilon and reward kind).
  virtual Decision Decide(const State& state) = 0;
  /// The name MakePolicy knows it by.
  virtual std::string name() const = 0;
};

/// A matching from outside the scheduler that is not a feasible action, or not a matching at
/// all: bad input, which the program reports with exit status 2.
class MatchingError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A policy decided outside the scheduler (a Python callable, a `py:` file; docs/python.md): it
/// supplies the matching, and this checks the matching like any policy's and reports its one-step
/// reward with `epsilon` and `reward`, so every consumer of decisions sees what it sees from the
/// scheduler's own policies. Decide throws MatchingError naming the epoch (counted from
/// 1 over the calls to Decide) and the offending pair when the matching is not a feasible action.
class ExternalPolicy : public Policy {
 public:
  ExternalPolicy(std::string name, double epsilon, RewardKind reward);
  Decision Decide(const State& state) final;
  std::string name() const final { return name_; }

 protected:
  /// The matching of the epoch numbered `epoch` (from 1) for `state`, in any order.
  virtual std::vector<Assignment> Match(const State& state, int epoch) = 0;

 private:
  std::string name_;
  double epsilon_;
  RewardKind reward_;
  int epoch_ = 0;
};

/// Makes a policy by name:
///   proposed   exact one-step optimum, eps = 0.5          (paper)
///   comp1      exact one-step optimum, eps = 0            (paper: energy only)
///   comp2      exact one-step optimum, eps = 1            (paper: data only)
///              (exact within the time budget, anytime beyond it; see below)
///   comp3      uniformly random feasible matching, from `seed`   (paper)
///   exact      exact one-step optimum with the given eps (required)
///   lookahead  finite-horizon MDP over 3 epochs, discount 0.95, eps = 0.5 by default
///   nearest    lowest state of charge first, each to its nearest free feasible tower
///   threshold  UAVs below state of charge 0.5, lowest first, each to its nearest free tower
/// `epsilon` < 0 (kPolicyDefaultEpsilon) means the policy's default above; epsilon in [0, 1]
/// overrides it, also for proposed, comp1 and comp2. Policies that do not optimize a reward
/// (comp3, nearest, threshold) use epsilon, default 0.5, only to report their decision's reward.
/// `reward` is the reward the policy optimizes and reports. `time_budget_s` bounds the work of
/// the reward-based policies (proposed, comp1, comp2, exact, lookahead): it becomes a node limit
/// of the branch and bound (NodeLimit in solvers.h), a deterministic function of the budget and
/// the state's size, never a clock, so the same state always gets the same decision; a search
/// that does not finish within it returns its best matching and the bound it proved (solver
/// "anytime"). Throws std::invalid_argument naming the allowed names for an unknown name, and for
/// epsilon above 1, NaN, or missing for "exact", and a time budget that is not a finite number
/// of seconds > 0.
std::unique_ptr<Policy> MakePolicy(const std::string& name, double epsilon, RewardKind reward,
                                   std::uint64_t seed,
                                   double time_budget_s = kPolicyDefaultTimeBudgetS);

/// One policy as every part of uavsim lists it: `--help`, `uavsim compare`, the reports' colours
/// and the tests read PolicyRegistry(), and MakePolicy makes each of its entries.
struct PolicyInfo {
  std::string name;
  std::string summary;  ///< what it does, in a line
  std::string colour;   ///< "#rrggbb": its colour in every plot of every report
  bool paper = false;   ///< one of the paper's four (§IV-A), what a comparison flies by default
};

/// Every policy MakePolicy makes, in the order above.
const std::vector<PolicyInfo>& PolicyRegistry();
/// The registry's names, in its order.
std::vector<std::string> PolicyNames();
/// The paper's four (§IV-A), in the registry's order: what a comparison flies by default.
std::vector<std::string> PaperPolicyNames();

}  // namespace uavsim::scheduler
