#include "uavsim/scheduler/matching.h"

#include <stdexcept>
#include <string>

#include "feasibility.h"
#include "matching_counter.h"
#include "state_index.h"
#include "uavsim/scheduler/prediction.h"

namespace uavsim::scheduler {
namespace {

[[noreturn]] void ThrowBadAssignment(const Assignment& a, const std::string& why) {
  throw std::invalid_argument("matching entry {uav " + std::to_string(a.uav) + ", tower " +
                              std::to_string(a.tower) + "}: " + why);
}

}  // namespace

std::vector<std::vector<bool>> FeasiblePairs(const State& state) {
  std::vector<std::vector<bool>> feasible(state.uavs.size(),
                                          std::vector<bool>(state.towers.size()));
  for (std::size_t j = 0; j < state.uavs.size(); ++j) {
    for (std::size_t i = 0; i < state.towers.size(); ++i) {
      feasible[j][i] = Feasible(state, static_cast<int>(j), static_cast<int>(i));
    }
  }
  return feasible;
}

void CheckMatching(const State& state, const StateIndex& index,
                   const std::vector<Assignment>& matching) {
  std::vector<int> used_panels(state.towers.size(), 0);
  std::vector<bool> matched(state.uavs.size(), false);
  for (const Assignment& a : matching) {
    const int j = index.Uav(a.uav);
    const int i = index.Tower(a.tower);
    if (j < 0) ThrowBadAssignment(a, "no UAV has this id");
    if (i < 0) ThrowBadAssignment(a, "no tower has this id");
    if (matched[j]) ThrowBadAssignment(a, "the UAV is matched twice");
    matched[j] = true;
    if (++used_panels[i] > state.towers[i].panels) {
      ThrowBadAssignment(
          a, "the tower has only " + std::to_string(state.towers[i].panels) + " panel(s)");
    }
    if (!Feasible(state, j, i)) {
      ThrowBadAssignment(a,
                         "infeasible pair (dead UAV, round trip longer than the epoch, or "
                         "below the energy reserve on arrival)");
    }
  }
}

void CheckMatching(const State& state, const std::vector<Assignment>& matching) {
  CheckMatching(state, StateIndex(state), matching);
}

void ForEachFeasibleMatching(const State& state,
                             const std::function<void(const std::vector<Assignment>&)>& visit) {
  const StateIndex index(state);
  const std::vector<std::vector<bool>> feasible = FeasiblePairs(state);
  std::vector<int> free_panels;
  for (const TowerSnapshot& t : state.towers) free_panels.push_back(t.panels);
  std::vector<Assignment> matching;
  const int uavs = static_cast<int>(state.uavs.size());
  // Depth-first over the UAVs by id; at each, "not scheduled" first, then the towers by id.
  const std::function<void(int)> branch = [&](int rank) {
    if (rank == uavs) {
      visit(matching);
      return;
    }
    branch(rank + 1);
    const int j = index.uavs_by_id[rank];
    for (const int i : index.towers_by_id) {
      if (free_panels[i] == 0 || !feasible[j][i]) continue;
      --free_panels[i];
      matching.push_back({state.uavs[j].id, state.towers[i].id});
      branch(rank + 1);
      matching.pop_back();
      ++free_panels[i];
    }
  };
  branch(0);
}

double CountFeasibleMatchings(const State& state) {
  return MatchingCounter(state).Count();
}

}  // namespace uavsim::scheduler
