// Feasibility helpers shared inside the module.
#pragma once

#include <vector>

#include "state_index.h"
#include "uavsim/scheduler/matching.h"

namespace uavsim::scheduler {

/// CheckMatching(state, matching) for a caller that has `index` = StateIndex(state).
void CheckMatching(const State& state, const StateIndex& index,
                   const std::vector<Assignment>& matching);

/// Feasible(state, j, i) for every UAV index j (outer) and tower index i (inner).
std::vector<std::vector<bool>> FeasiblePairs(const State& state);

}  // namespace uavsim::scheduler
