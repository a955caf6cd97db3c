// Solvers of the one-step problem: the feasible matching of maximum reward R = eps R_data +
// (1 - eps) R_power (docs/scheduler.md sections 2 and 4). Sections 6 and 7 there derive the bounds
// and give the measured gap, section 10 the speed.
//
// All of them validate the state (ValidateState: StateError) and epsilon (in [0, 1], else
// std::invalid_argument), and return a Decision whose reward terms are Reward(Predict(matching)).
// Ties are broken deterministically: the same state gives the same matching.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// No limit on the branch and bound's work.
inline constexpr std::int64_t kUnlimitedNodes = std::numeric_limits<std::int64_t>::max();

/// The exact optimum by branch and bound: UAVs by buffer (largest first), branches by upper bound;
/// a subtree is pruned when its upper bound cannot beat the incumbent, which starts from
/// SolveLargeFleet. The bounds (docs/scheduler.md): R_power by each remaining UAV's best gain
/// with the panels priced by a Lagrangian relaxation, R_data by a water-filling relaxation of
/// where the remaining frames can go, and a joint bound that values frames at the largest R_data
/// per frame. Exact up to a relative 1e-14 (the pruning slack that absorbs the bounds' rounding).
///
/// `max_nodes` (>= 1, else std::invalid_argument) limits the work: node evaluations, the root's
/// bound, each child's bound and each leaf's objective (Decision::nodes says how many were
/// spent). When the search finishes within it the decision is exact (solver "exact", gap 0);
/// otherwise it stops and returns its best matching, SolveLargeFleet's or better, with the upper
/// bound it proved (solver "anytime"; docs/scheduler.md section 11).
Decision SolveExact(const State& state, double epsilon, RewardKind kind,
                    std::int64_t max_nodes = kUnlimitedNodes);

/// The `count` best feasible matchings (fewer when fewer exist), best first, by the same branch
/// and bound pruned against the count-th best found so far. Each decision's upper_bound bounds the
/// best one-step reward. Stopped by `max_nodes`: the best found so far, with SolveLargeFleet's
/// matching among them if it ranks (solver "anytime").
std::vector<Decision> SolveTopMatchings(const State& state, double epsilon, RewardKind kind,
                                        int count, std::int64_t max_nodes = kUnlimitedNodes);

/// The exact optimum by enumerating every feasible matching (ForEachFeasibleMatching) and
/// evaluating each with Reward(Predict(...)): the reference for SolveExact. Exponential.
Decision SolveBruteForce(const State& state, double epsilon, RewardKind kind);

/// A scalable heuristic for large fleets (1000 UAVs x 100 towers): a greedy pass by marginal
/// reward, then local search (add, drop, move, replace, swap) to a local optimum with O(1) move
/// evaluation from running sums. Not exact: solver "heuristic", nothing proven.
Decision SolveLargeFleet(const State& state, double epsilon, RewardKind kind);

/// The node limit a time budget buys each of `solves` branch and bound searches of states the
/// size of `state` (docs/scheduler.md section 11): a deterministic function of the budget, the
/// numbers of UAVs and towers and the panels, from a conservative cost model measured on the
/// development machine, so that the searches, their problem building and large-fleet seeds
/// included, take well under `time_budget_s` of wall time. At least 1. Throws
/// std::invalid_argument unless time_budget_s > 0 (finite) and solves >= 1.
std::int64_t NodeLimit(const State& state, double time_budget_s, int solves = 1);

/// The cost model's estimate [s] of one search's fixed part (building the problem, the
/// large-fleet seed, the search's tables, the decision) at the size of `state`.
double SearchSetupSeconds(const State& state);

}  // namespace uavsim::scheduler
