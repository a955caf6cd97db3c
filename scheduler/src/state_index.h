// Id to index lookup of a state's towers and UAVs.
#pragma once

#include <unordered_map>
#include <vector>

#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// Where each id sits in `State::towers` and `State::uavs`: ids are any distinct non-negative
/// integers, as a fleet numbers its UAVs and towers. Construction throws StateError (the message
/// of ValidateState) for a negative or repeated id.
struct StateIndex {
  explicit StateIndex(const State& state);

  /// The index of tower `id`, or -1 when no tower has it.
  int Tower(int id) const { return Find(tower_of_id, id); }
  /// The index of UAV `id`, or -1 when no UAV has it.
  int Uav(int id) const { return Find(uav_of_id, id); }
  /// Indices of the towers and of the UAVs in increasing order of their ids.
  std::vector<int> towers_by_id;
  std::vector<int> uavs_by_id;

 private:
  static int Find(const std::unordered_map<int, int>& index, int id) {
    const auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
  }
  std::unordered_map<int, int> tower_of_id;
  std::unordered_map<int, int> uav_of_id;
};

}  // namespace uavsim::scheduler
