#include "uavsim/world/region_events.h"

namespace uavsim::world {

std::string_view RegionStateName(RegionState state) {
  switch (state) {
    case RegionState::kDefault: return "default";
    case RegionState::kSmoke: return "smoke";
    case RegionState::kFire: return "fire";
  }
  return "?";
}

RegionEvents::RegionEvents(const RegionEventSpec& spec, int regions, std::uint64_t seed)
    : spec_(spec), rng_(seed, /*stream=*/1) {
  states_.reserve(regions);
  for (int r = 0; r < regions; ++r) states_.push_back(Draw(spec.initial));
}

RegionState RegionEvents::Draw(const StateDistribution& p) {
  const double u = rng_.Uniform();
  double cumulative = 0.0;
  for (int s = 0; s < kRegionStateCount - 1; ++s) {
    cumulative += p[s];
    if (u < cumulative) return static_cast<RegionState>(s);
  }
  return static_cast<RegionState>(kRegionStateCount - 1);
}

void RegionEvents::Advance() {
  for (RegionState& s : states_) s = Draw(spec_.transition[static_cast<int>(s)]);
}

StateDistribution RegionEvents::Forecast(int region, int epochs_ahead) const {
  StateDistribution p{};
  p[static_cast<int>(states_[region])] = 1.0;
  for (int k = 0; k < epochs_ahead; ++k) {
    StateDistribution next{};
    for (int from = 0; from < kRegionStateCount; ++from) {
      for (int to = 0; to < kRegionStateCount; ++to) next[to] += p[from] * spec_.transition[from][to];
    }
    p = next;
  }
  return p;
}

}  // namespace uavsim::world
