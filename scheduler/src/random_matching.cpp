#include "random_matching.h"

#include <algorithm>
#include <cstdint>

#include "feasibility.h"
#include "matching_counter.h"

namespace uavsim::scheduler {
namespace {

constexpr double kMaxExactEntries = 200'000;
constexpr std::uint64_t kProposalsPerOption = 20;

std::vector<Assignment> RandomWalkMatching(const State& state, world::Rng& rng) {
  const std::vector<std::vector<bool>> feasible = FeasiblePairs(state);
  const std::uint64_t uavs = state.uavs.size();
  const std::uint64_t towers = state.towers.size();
  std::vector<int> tower_of(uavs, -1);
  std::vector<int> used(towers, 0);
  const std::uint64_t steps = kProposalsPerOption * uavs * (towers + 1);
  for (std::uint64_t step = 0; step < steps; ++step) {
    const int j = static_cast<int>(rng.Below(uavs));
    const int to = static_cast<int>(rng.Below(towers + 1)) - 1;  // -1: idle
    const int from = tower_of[j];
    if (to == from) continue;
    if (to >= 0 && (!feasible[j][to] || used[to] == state.towers[to].panels)) continue;
    if (from >= 0) --used[from];
    if (to >= 0) ++used[to];
    tower_of[j] = to;
  }
  std::vector<Assignment> matching;
  for (std::size_t j = 0; j < uavs; ++j) {
    if (tower_of[j] >= 0) matching.push_back({state.uavs[j].id, state.towers[tower_of[j]].id});
  }
  std::sort(matching.begin(), matching.end(),
            [](const Assignment& a, const Assignment& b) { return a.uav < b.uav; });
  return matching;
}

}  // namespace

std::vector<Assignment> RandomFeasibleMatching(const State& state, world::Rng& rng) {
  if (MatchingCounter::MemoBound(state, kMaxExactEntries) >= kMaxExactEntries) {
    return RandomWalkMatching(state, rng);
  }
  return MatchingCounter(state).Draw(rng);
}

}  // namespace uavsim::scheduler
