// The lookahead policy: a finite-horizon MDP over several epochs (paper §III-C-5; docs/scheduler.md
// section 8, "Lookahead").
#pragma once

#include <memory>

#include "uavsim/scheduler/policy.h"

namespace uavsim::scheduler {

struct LookaheadOptions {
  int horizon_epochs = 3;        ///< H, epochs planned (fewer when the waypoints run out)
  double discount = 0.95;        ///< gamma, weight of the next epoch's reward
  int matchings_per_stage = 16;  ///< K, best one-step matchings tried at each non-final stage
  double epsilon = 0.5;          ///< weight of R_data in every stage's reward
  RewardKind reward = RewardKind::kNormalized;
};

/// Plans H epochs ahead on the certainty-equivalent model: a stage is one epoch, its reward the
/// one-step reward of its matching, and the next stage's state AdvanceEpoch of the prediction
/// (the UAVs' known later waypoints, their expected frames per epoch). It maximizes
///   r(s_0, a_0) + gamma r(s_1, a_1) + ... + gamma^(H-1) r(s_(H-1), a_(H-1))
/// exactly over the action sets A(s) = the K best one-step matchings of s plus the empty one at
/// stages 0..H-2, and over every feasible matching at the last stage (whose best is the exact
/// one-step optimum), and returns the first matching of the best plan. H is cut to
/// 1 + the fewest later waypoints of any alive UAV; at H = 1 it is the exact one-step optimum.
std::unique_ptr<Policy> MakeLookaheadPolicy(const LookaheadOptions& options);

}  // namespace uavsim::scheduler
