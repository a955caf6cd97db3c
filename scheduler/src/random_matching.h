// comp3's draw: a uniformly random feasible matching.
#pragma once

#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/state.h"
#include "uavsim/world/random.h"

namespace uavsim::scheduler {

/// A feasible matching drawn uniformly from all of them. Exact (MatchingCounter: each matching
/// has probability 1 / count) when the count's memo is sure to stay under 200,000 entries
/// (M prod_i (H_i + 1): 320 for the paper's 10 x 5); beyond that (1000 x 100), approximately
/// uniform: a Metropolis random walk over matchings, started empty, each step proposing one UAV
/// (uniform) a new option (idle or a tower, uniform) and taking it when feasible. The proposal is
/// symmetric, so the walk's stationary distribution is uniform; it runs 20 proposals per (UAV,
/// option) pair.
std::vector<Assignment> RandomFeasibleMatching(const State& state, world::Rng& rng);

}  // namespace uavsim::scheduler
