#include "matching_counter.h"

#include <algorithm>
#include <utility>

#include "feasibility.h"

namespace uavsim::scheduler {
MatchingCounter::MatchingCounter(const State& state)
    : state_(state), feasible_(FeasiblePairs(state)), memo_(state.uavs.size()) {
  for (const TowerSnapshot& t : state.towers) free_panels_.push_back(t.panels);
}

double MatchingCounter::MemoBound(const State& state, double cap) {
  double bound = static_cast<double>(state.uavs.size());
  for (const TowerSnapshot& t : state.towers) {
    bound = std::min(bound * (t.panels + 1), cap);
  }
  return bound;
}

double MatchingCounter::CountFrom(std::size_t j) {
  if (j == state_.uavs.size()) return 1.0;
  const auto found = memo_[j].find(free_panels_);
  if (found != memo_[j].end()) return found->second;
  double total = CountFrom(j + 1);
  for (std::size_t i = 0; i < state_.towers.size(); ++i) {
    if (free_panels_[i] == 0 || !feasible_[j][i]) continue;
    --free_panels_[i];
    total += CountFrom(j + 1);
    ++free_panels_[i];
  }
  memo_[j].emplace(free_panels_, total);
  return total;
}

std::vector<Assignment> MatchingCounter::Draw(world::Rng& rng) {
  std::vector<Assignment> matching;
  std::vector<std::pair<int, double>> choices;  // (tower index or -1, matchings that follow)
  // UAV j goes idle or to tower i with probability count(after that choice) / count(before).
  for (std::size_t j = 0; j < state_.uavs.size(); ++j) {
    choices.assign(1, {-1, CountFrom(j + 1)});
    double total = choices.front().second;
    for (std::size_t i = 0; i < state_.towers.size(); ++i) {
      if (free_panels_[i] == 0 || !feasible_[j][i]) continue;
      --free_panels_[i];
      choices.push_back({static_cast<int>(i), CountFrom(j + 1)});
      total += choices.back().second;
      ++free_panels_[i];
    }
    double pick = rng.Uniform() * total;
    int chosen = choices.back().first;  // when rounding leaves pick at the very end
    for (const auto& [tower, count] : choices) {
      if (pick < count) {
        chosen = tower;
        break;
      }
      pick -= count;
    }
    if (chosen < 0) continue;
    --free_panels_[chosen];
    matching.push_back({state_.uavs[j].id, state_.towers[chosen].id});
  }
  for (std::size_t i = 0; i < state_.towers.size(); ++i) free_panels_[i] = state_.towers[i].panels;
  std::sort(matching.begin(), matching.end(),
            [](const Assignment& a, const Assignment& b) { return a.uav < b.uav; });
  return matching;
}

}  // namespace uavsim::scheduler
