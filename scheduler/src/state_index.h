// Id to index lookup of a state's towers and UAVs.
#pragma once

#include <vector>

#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// Where each id sits in `State::towers` and `State::uavs`. Construction throws StateError (the
/// message of ValidateState) when the ids are not 0..n-1 each once.
struct StateIndex {
  explicit StateIndex(const State& state);

  std::vector<int> tower_of_id;
  std::vector<int> uav_of_id;
};

}  // namespace uavsim::scheduler
