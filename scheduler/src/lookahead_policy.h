// The lookahead policy: a finite-horizon MDP over several epochs (paper §III-C-5; docs/scheduler.md
// section 8, "Lookahead").
#pragma once

#include <cstdint>
#include <memory>

#include "uavsim/scheduler/policy.h"

namespace uavsim::scheduler {

/// Fewer nodes than this per search and the lookahead plans with a smaller K (then H): a search
/// stopped that early is barely more than its large-fleet seed, and the decision's fixed costs
/// (problem building, seeds, tables, per search) would take the budget (docs/scheduler.md
/// section 11).
inline constexpr std::int64_t kMinNodesPerSearch = 500;

struct LookaheadOptions {
  int horizon_epochs = 3;        ///< H, epochs planned (fewer when the waypoints run out)
  double discount = 0.95;        ///< gamma, weight of the next epoch's reward
  int matchings_per_stage = 16;  ///< K, best one-step matchings tried at each non-final stage
  double epsilon = 0.5;          ///< weight of R_data in every stage's reward
  RewardKind reward = RewardKind::kNormalized;
  double time_budget_s = kPolicyDefaultTimeBudgetS;  ///< per decision, shared by its searches
};

/// Plans H epochs ahead on the certainty-equivalent model: a stage is one epoch, its reward the
/// one-step reward of its matching, and the next stage's state AdvanceEpoch of the prediction
/// (the UAVs' known later waypoints, their expected frames per epoch). It maximizes
///   r(s_0, a_0) + gamma r(s_1, a_1) + ... + gamma^(H-1) r(s_(H-1), a_(H-1))
/// exactly over the action sets A(s) = the K best one-step matchings of s plus the empty one at
/// stages 0..H-2, and over every feasible matching at the last stage (whose best is the exact
/// one-step optimum), and returns the first matching of the best plan. H is cut to
/// 1 + the fewest later waypoints of any alive UAV; at H = 1 it is the exact one-step optimum.
/// The time budget becomes one node limit for all the searches of a decision; where it would
/// leave a search fewer than kMinNodesPerSearch nodes, K and then H are lowered, deterministically
/// (docs/scheduler.md section 11). Its decision's solver is "lookahead", its upper_bound the
/// stage-0 search's bound on the best one-step reward, nodes the work of all its searches.
std::unique_ptr<Policy> MakeLookaheadPolicy(const LookaheadOptions& options);

}  // namespace uavsim::scheduler
