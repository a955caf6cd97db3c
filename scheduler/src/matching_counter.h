// Counting feasible matchings by dynamic programming over the free panels, and drawing one
// uniformly from the counts.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/state.h"
#include "uavsim/world/random.h"

namespace uavsim::scheduler {

/// count(j, free) = number of feasible matchings of UAVs j..M-1 (by index) given the free panels
/// per tower: count(j + 1, free) (j idle) plus count(j + 1, free - one panel of i) for every
/// feasible tower i with a free panel. Memoized on (j, free): at most M prod_i (H_i + 1) entries
/// (MemoBound).
class MatchingCounter {
 public:
  explicit MatchingCounter(const State& state);

  /// M prod_i (H_i + 1), saturated at `cap`: what the memo may grow to.
  static double MemoBound(const State& state, double cap);

  /// The number of feasible matchings (a double: it grows as (N + 1)^M).
  double Count() { return CountFrom(0); }

  /// A matching drawn uniformly from all feasible ones: each has probability 1 / Count().
  std::vector<Assignment> Draw(world::Rng& rng);

 private:
  double CountFrom(std::size_t j);  // with free_panels_ as the free panels

  const State& state_;
  std::vector<std::vector<bool>> feasible_;  // [uav index][tower index]
  std::vector<int> free_panels_;
  std::vector<std::map<std::vector<int>, double>> memo_;  // per UAV index
};

}  // namespace uavsim::scheduler
