#include "uavsim/scheduler/prediction.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "feasibility.h"
#include "state_index.h"

namespace uavsim::scheduler {
namespace {

void CheckIndex(const char* what, int index, std::size_t size) {
  if (index < 0 || static_cast<std::size_t>(index) >= size) {
    throw std::out_of_range(std::string(what) + " index " + std::to_string(index) +
                            " is outside 0.." + std::to_string(size) + " - 1");
  }
}

}  // namespace

ChargingTrip PlanChargingTrip(const State& state, int uav_index, int tower_index) {
  CheckIndex("UAV", uav_index, state.uavs.size());
  CheckIndex("tower", tower_index, state.towers.size());
  const UavSnapshot& uav = state.uavs[uav_index];
  const Eigen::Vector3d& panel = state.towers[tower_index].panel_xyz;
  const PowerFigures& p = state.power;
  ChargingTrip trip;
  const double go_mps = p.GroundSpeed(uav.xyz, panel, state.cruise_speed_mps);
  trip.go_s = (panel - uav.xyz).norm() / go_mps;
  trip.go_w = p.Leg(uav.xyz, panel, go_mps);
  if (state.departure == Departure::kInTime) {
    const double back_mps = p.GroundSpeed(panel, uav.next_waypoint_xyz, state.cruise_speed_mps);
    trip.back_s = (uav.next_waypoint_xyz - panel).norm() / back_mps;
    trip.back_w = p.Leg(panel, uav.next_waypoint_xyz, back_mps);
  }
  trip.charge_s = state.epoch_s - trip.go_s - trip.back_s - state.trip_overhead_s;
  return trip;
}

bool Feasible(const State& state, int uav_index, int tower_index) {
  const ChargingTrip trip = PlanChargingTrip(state, uav_index, tower_index);
  const UavSnapshot& uav = state.uavs[uav_index];
  return uav.alive && trip.charge_s >= 0.0 &&
         uav.energy_j - trip.go_w * trip.go_s >= state.reserve_fraction * uav.capacity_j;
}

double ScheduledEnergy(const State& state, int uav_index, int tower_index) {
  const ChargingTrip trip = PlanChargingTrip(state, uav_index, tower_index);
  const UavSnapshot& uav = state.uavs[uav_index];
  const TowerSnapshot& tower = state.towers[tower_index];
  const double charge_w = tower.tx_power_w * tower.eta_t * uav.eta_u;
  const double arrive_j = uav.energy_j - trip.go_w * trip.go_s - state.power.Hover() * state.trip_overhead_s;
  const double on_panel_j = state.Charged(arrive_j, uav.capacity_j, charge_w, trip.charge_s);
  return std::max(on_panel_j - trip.back_w * trip.back_s, 0.0);
}

double UnscheduledEnergy(const State& state, int uav_index) {
  CheckIndex("UAV", uav_index, state.uavs.size());
  const UavSnapshot& uav = state.uavs[uav_index];
  if (!uav.alive) return 0.0;
  const PowerFigures& p = state.power;
  const double ground_mps = p.GroundSpeed(uav.xyz, uav.next_waypoint_xyz, state.cruise_speed_mps);
  const double flight_s = (uav.next_waypoint_xyz - uav.xyz).norm() / ground_mps;
  const double hover_s = std::max(state.epoch_s - flight_s, 0.0);
  return std::max(uav.energy_j - p.Leg(uav.xyz, uav.next_waypoint_xyz, ground_mps) * flight_s - p.Hover() * hover_s,
                  0.0);
}

Prediction Predict(const State& state, const std::vector<Assignment>& matching) {
  const StateIndex index(state);
  CheckMatching(state, index, matching);
  const std::size_t towers = state.towers.size();
  const std::size_t uavs = state.uavs.size();

  Prediction p;
  p.energy_j.resize(uavs);
  p.buffer_frames.resize(uavs);
  p.tower_frames.resize(towers);
  p.xyz.resize(uavs);
  for (std::size_t i = 0; i < towers; ++i) p.tower_frames[i] = state.towers[i].data_frames;
  for (std::size_t j = 0; j < uavs; ++j) {
    p.energy_j[j] = UnscheduledEnergy(state, static_cast<int>(j));
    p.buffer_frames[j] = state.uavs[j].alive ? state.uavs[j].buffer_frames : 0.0;
    p.xyz[j] = state.uavs[j].next_waypoint_xyz;
  }
  for (const Assignment& a : matching) {
    const int j = index.Uav(a.uav);
    const int i = index.Tower(a.tower);
    p.energy_j[j] = ScheduledEnergy(state, j, i);
    p.tower_frames[i] += state.uavs[j].buffer_frames;
    p.buffer_frames[j] = 0.0;
    if (state.departure == Departure::kWhenFull) p.xyz[j] = state.towers[i].panel_xyz;
  }
  return p;
}

Prediction Realized(const State& state) {
  Prediction realized;
  for (const UavSnapshot& u : state.uavs) {
    realized.energy_j.push_back(u.alive ? u.energy_j : 0.0);
    realized.buffer_frames.push_back(u.alive ? u.buffer_frames : 0.0);
    realized.xyz.push_back(u.xyz);
  }
  for (const TowerSnapshot& t : state.towers) realized.tower_frames.push_back(t.data_frames);
  return realized;
}

State AdvanceEpoch(const State& state, const Prediction& prediction) {
  if (prediction.energy_j.size() != state.uavs.size() ||
      prediction.buffer_frames.size() != state.uavs.size() || prediction.xyz.size() != state.uavs.size() ||
      prediction.tower_frames.size() != state.towers.size()) {
    throw std::invalid_argument("AdvanceEpoch: the prediction is not of this state's size");
  }
  State next = state;
  for (std::size_t i = 0; i < next.towers.size(); ++i) {
    next.towers[i].data_frames = prediction.tower_frames[i];
  }
  for (std::size_t j = 0; j < next.uavs.size(); ++j) {
    UavSnapshot& uav = next.uavs[j];
    uav.xyz = prediction.xyz[j];
    if (!uav.later_waypoints_xyz.empty()) {
      uav.next_waypoint_xyz = uav.later_waypoints_xyz.front();
      uav.later_waypoints_xyz.erase(uav.later_waypoints_xyz.begin());
    }
    uav.energy_j = prediction.energy_j[j];
    uav.alive = uav.alive && uav.energy_j > 0.0;
    uav.buffer_frames = prediction.buffer_frames[j];
    if (!uav.expected_frames_per_epoch.empty()) {
      if (uav.alive) uav.buffer_frames += uav.expected_frames_per_epoch.front();
      uav.expected_frames_per_epoch.erase(uav.expected_frames_per_epoch.begin());
    }
  }
  return next;
}

}  // namespace uavsim::scheduler
