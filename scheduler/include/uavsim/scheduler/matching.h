// Actions of the MDP (paper §III-C-2; docs/scheduler.md section 2): matchings of UAVs to towers.
// x_ij = 1 for each assignment; at most H_i UAVs per tower (its panels), at most one tower per UAV
// (the constraint the paper forgets), and only feasible pairs (see Feasible in prediction.h).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// x_ij = 1: UAV `uav` charges at tower `tower` this epoch (ids as in the State).
struct Assignment {
  int uav = 0;
  int tower = 0;

  bool operator==(const Assignment&) const = default;
};

/// A policy's decision: the matching and the one-step reward R = eps R_data + (1 - eps) R_power
/// of its prediction, with the policy's epsilon and reward kind, and what was proven about it
/// (docs/scheduler.md section 11, "Time budget").
struct Decision {
  std::vector<Assignment> matching;  ///< sorted by UAV id
  double reward = 0;
  double r_data = 0;
  double r_power = 0;
  /// Who decided: "exact" (proven optimal), "anytime" (the branch and bound's work limit stopped
  /// it: its best matching so far), "heuristic" (SolveLargeFleet), "random" (comp3), "rule"
  /// (nearest, threshold), "lookahead", "external" (a policy decided outside the scheduler, such as
  /// one written in Python: ExternalPolicy in policy.h).
  std::string solver;
  /// A proven upper bound on the best one-step reward of any feasible matching: equal to `reward`
  /// when exact, NaN when nothing is proven.
  double upper_bound = std::numeric_limits<double>::quiet_NaN();
  /// (upper_bound - reward) / max(|upper_bound|, tiny): 0 when exact, NaN when nothing is proven.
  double gap = std::numeric_limits<double>::quiet_NaN();
  /// Work spent: node evaluations of the branch and bound (matchings for the enumeration), 0 for
  /// the policies that search nothing.
  std::int64_t nodes = 0;
};

/// Throws std::invalid_argument, naming the offending assignment, when `matching` is not a
/// feasible action of `state`: an id that is not in the state, a UAV matched twice, a tower given
/// more UAVs than panels, or an infeasible pair.
void CheckMatching(const State& state, const std::vector<Assignment>& matching);

/// Calls `visit` once for every feasible matching of `state`, the empty one included, each sorted
/// by UAV id. The order is deterministic. Exponential: meant for small states.
void ForEachFeasibleMatching(const State& state,
                             const std::function<void(const std::vector<Assignment>&)>& visit);

/// The number of feasible matchings, by dynamic programming over the panels still free (no
/// enumeration); a double because the count grows as (N + 1)^M. For the paper's 10 UAVs, 5
/// towers of one panel and every pair feasible it is sum_k C(5, k) 10! / (10 - k)! = 63,591.
double CountFeasibleMatchings(const State& state);

}  // namespace uavsim::scheduler
