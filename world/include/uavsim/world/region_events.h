// Region events (docs/model.md section 8, "Region events"): every region is default, smoke or
// fire. Initial states are drawn i.i.d.; at each epoch boundary every region moves by a Markov
// chain.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "uavsim/world/random.h"

namespace uavsim::world {

enum class RegionState : int { kDefault = 0, kSmoke = 1, kFire = 2 };
inline constexpr int kRegionStateCount = 3;
std::string_view RegionStateName(RegionState state);

/// A distribution over the three states, indexed by RegionState.
using StateDistribution = std::array<double, kRegionStateCount>;

struct RegionEventSpec {
  StateDistribution initial{};                                   ///< P(state) at t = 0
  std::array<StateDistribution, kRegionStateCount> transition{};  ///< transition[from][to]
};

/// The evolving states of every region of the map.
class RegionEvents {
 public:
  RegionEvents(const RegionEventSpec& spec, int regions, std::uint64_t seed);

  /// One epoch boundary: every region draws its next state from its row of the chain.
  void Advance();

  RegionState state(int region) const { return states_[region]; }
  const std::vector<RegionState>& states() const { return states_; }
  /// Distribution of `region`'s state `epochs_ahead` boundaries from now (the chain's power).
  StateDistribution Forecast(int region, int epochs_ahead) const;

 private:
  RegionState Draw(const StateDistribution& p);

  RegionEventSpec spec_;
  Rng rng_;
  std::vector<RegionState> states_;
};

}  // namespace uavsim::world
