// Solvers of the one-step problem: the feasible matching of maximum reward R = eps R_data +
// (1 - eps) R_power (docs/scheduler.md sections 2 and 4). Sections 6 and 7 there derive the bounds
// and give the measured gap, section 10 the speed.
//
// All of them validate the state (ValidateState: StateError) and epsilon (in [0, 1], else
// std::invalid_argument), and return a Decision whose reward terms are Reward(Predict(matching)).
// Ties are broken deterministically: the same state gives the same matching.
#pragma once

#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// The exact optimum by branch and bound: UAVs by buffer (largest first), branches by upper bound;
/// a subtree is pruned when its upper bound cannot beat the incumbent, which starts from
/// SolveLargeFleet. The bounds (docs/scheduler.md): R_power by each remaining UAV's best gain
/// with the panels priced by a Lagrangian relaxation, R_data by a water-filling relaxation of
/// where the remaining frames can go, and a joint bound that values frames at the largest R_data
/// per frame. Exact up to a relative 1e-14 (the pruning slack that absorbs the bounds' rounding).
Decision SolveExact(const State& state, double epsilon, RewardKind kind);

/// The `count` best feasible matchings (fewer when fewer exist), best first, by the same branch
/// and bound pruned against the count-th best found so far.
std::vector<Decision> SolveTopMatchings(const State& state, double epsilon, RewardKind kind,
                                        int count);

/// The exact optimum by enumerating every feasible matching (ForEachFeasibleMatching) and
/// evaluating each with Reward(Predict(...)): the reference for SolveExact. Exponential.
Decision SolveBruteForce(const State& state, double epsilon, RewardKind kind);

/// A scalable heuristic for large fleets (1000 UAVs x 100 towers): a greedy pass by marginal
/// reward, then local search (add, drop, move, replace, swap) to a local optimum with O(1) move
/// evaluation from running sums. Not exact.
Decision SolveLargeFleet(const State& state, double epsilon, RewardKind kind);

}  // namespace uavsim::scheduler
