#include "uavsim/scheduler/state.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "field_error.h"
#include "state_index.h"

namespace uavsim::scheduler {

std::string AllowedText(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

const char* DepartureName(Departure departure) {
  return departure == Departure::kWhenFull ? "when_full" : "in_time";
}

std::vector<std::string> DepartureNames() {
  return {DepartureName(Departure::kInTime), DepartureName(Departure::kWhenFull)};
}

Departure DepartureFromName(const std::string& name) {
  for (Departure d : {Departure::kInTime, Departure::kWhenFull}) {
    if (name == DepartureName(d)) return d;
  }
  throw StateError("departure = \"" + name + "\": must be one of " + AllowedText(DepartureNames()));
}

std::string NumberText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Plain digits where they stay short (400000, not 4e+05), exponents for the rest.
  const double magnitude = std::abs(value);
  const bool plain = magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e16);
  char text[64];
  const auto end = plain ? std::to_chars(text, text + sizeof text, value, std::chars_format::fixed)
                         : std::to_chars(text, text + sizeof text, value);
  return std::string(text, end.ptr);
}

void ThrowFieldError(const std::string& path, const std::string& value,
                     const std::string& requirement) {
  throw StateError(path + " = " + value + ": " + requirement);
}

namespace {

// Every check fails for NaN, and the ranges are finite, so "finite" comes with each of them.
void CheckPositive(const std::string& path, double value) {
  if (!(value > 0.0 && std::isfinite(value))) {
    ThrowFieldError(path, NumberText(value), "must be finite and > 0");
  }
}

void CheckNonNegative(const std::string& path, double value) {
  if (!(value >= 0.0 && std::isfinite(value))) {
    ThrowFieldError(path, NumberText(value), "must be finite and >= 0");
  }
}

void CheckUnitInterval(const std::string& path, double value) {
  if (!(value >= 0.0 && value <= 1.0))
    ThrowFieldError(path, NumberText(value), "must be in [0, 1]");
}

void CheckPoint(const std::string& path, const Eigen::Vector3d& xyz) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(xyz[k])) {
      ThrowFieldError(path + "[" + std::to_string(k) + "]", NumberText(xyz[k]), "must be finite");
    }
  }
}

// Position of each id of `items` ("towers" or "uavs"), and the positions in increasing order of
// id; the ids must be distinct and non-negative.
template <typename Snapshot>
std::unordered_map<int, int> IndexIds(const std::string& kind, const std::vector<Snapshot>& items,
                                      std::vector<int>& by_id) {
  std::unordered_map<int, int> index;
  for (int k = 0; k < static_cast<int>(items.size()); ++k) {
    const int id = items[k].id;
    const std::string path = kind + "[" + std::to_string(k) + "].id";
    if (id < 0) ThrowFieldError(path, std::to_string(id), "must be a non-negative integer");
    const auto [at, fresh] = index.emplace(id, k);
    if (!fresh) {
      ThrowFieldError(path, std::to_string(id), "duplicate id; " + kind + "[" + std::to_string(at->second) + "] has it");
    }
    by_id.push_back(k);
  }
  std::sort(by_id.begin(), by_id.end(), [&](int a, int b) { return items[a].id < items[b].id; });
  return index;
}

}  // namespace

double PowerFigures::AtAirspeed(double mps) const {
  const double last = static_cast<double>(by_airspeed_w.size() - 1);
  const double x = std::clamp(mps, 0.0, last);
  const std::size_t k = std::min(static_cast<std::size_t>(x), by_airspeed_w.size() - 2);
  const double f = x - static_cast<double>(k);
  return by_airspeed_w[k] * (1.0 - f) + by_airspeed_w[k + 1] * f;
}

double State::Charged(double energy_j, double capacity_j, double supply_w, double t_s) const {
  if (charge_limit_w.empty()) return std::min(energy_j + supply_w * t_s, capacity_j);
  // dE/dt = min(supply, limit(E / capacity)), by the midpoint rule in steps of at most 10 s: the
  // limit changes over minutes.
  const auto rate = [&](double e) {
    const double x = std::clamp(e / capacity_j, 0.0, 1.0) * static_cast<double>(charge_limit_w.size() - 1);
    const std::size_t k = std::min(static_cast<std::size_t>(x), charge_limit_w.size() - 2);
    const double f = x - static_cast<double>(k);
    return std::min(supply_w, charge_limit_w[k] * (1.0 - f) + charge_limit_w[k + 1] * f);
  };
  const int steps = std::max(1, static_cast<int>(std::ceil(t_s / 10.0)));
  const double h = std::max(t_s, 0.0) / steps;
  double e = energy_j;
  for (int k = 0; k < steps; ++k) e = std::min(e + h * rate(e + 0.5 * h * rate(e)), capacity_j);
  return e;
}

double PowerFigures::Hover() const { return still_air() ? hover_w : AtAirspeed(wind_xy_mps.norm()); }

double PowerFigures::GroundSpeed(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double cruise_mps) const {
  const Eigen::Vector2d d = (to - from).head<2>();
  if (still_air() || d.norm() == 0.0) return cruise_mps;
  // The ground speed g along d flies at airspeed |g d - w|: the most g with |g d - w| <= the
  // airspeed limit is (d.w) + sqrt((d.w)^2 - |w|^2 + limit^2), none where that has no root.
  const Eigen::Vector2d dir = d.normalized();
  const double along = dir.dot(wind_xy_mps);
  const double disc = along * along - wind_xy_mps.squaredNorm() + max_airspeed_mps * max_airspeed_mps;
  if (disc < 0.0) return 0.0;
  return std::clamp(along + std::sqrt(disc), 0.0, cruise_mps);
}

double PowerFigures::Leg(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double ground_mps) const {
  if (still_air()) return cruise_w;
  const Eigen::Vector2d d = (to - from).head<2>();
  const Eigen::Vector2d dir = d.norm() > 0.0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
  return AtAirspeed((dir * ground_mps - wind_xy_mps).norm());
}

StateIndex::StateIndex(const State& state)
    : tower_of_id(IndexIds("towers", state.towers, towers_by_id)), uav_of_id(IndexIds("uavs", state.uavs, uavs_by_id)) {}

void ValidateState(const State& state) {
  CheckPositive("epoch_s", state.epoch_s);
  CheckPositive("cruise_speed_mps", state.cruise_speed_mps);
  CheckUnitInterval("reserve_fraction", state.reserve_fraction);
  CheckNonNegative("power.hover_w", state.power.hover_w);
  CheckNonNegative("power.cruise_w", state.power.cruise_w);
  CheckNonNegative("trip_overhead_s", state.trip_overhead_s);
  if (state.charge_limit_w.size() == 1) {
    ThrowFieldError("charge_limit_w", "1 value", "must be empty or hold at least 2 (fractions 0 to 1)");
  }
  for (std::size_t k = 0; k < state.charge_limit_w.size(); ++k) {
    CheckNonNegative("charge_limit_w[" + std::to_string(k) + "]", state.charge_limit_w[k]);
  }
  if (!state.power.wind_xy_mps.allFinite()) ThrowFieldError("power.wind_xy_mps", "non-finite", "must be finite");
  if (!state.power.still_air()) {
    // In a wind the legs' powers come from the curve (docs/scheduler.md section 3, "Wind").
    if (state.power.by_airspeed_w.size() < 2) {
      ThrowFieldError("power.by_airspeed_w", std::to_string(state.power.by_airspeed_w.size()) + " values",
                      "must hold the power at airspeeds 0, 1, 2, ... m/s, at least 2, when wind_xy_mps is not zero");
    }
    for (std::size_t k = 0; k < state.power.by_airspeed_w.size(); ++k) {
      CheckNonNegative("power.by_airspeed_w[" + std::to_string(k) + "]", state.power.by_airspeed_w[k]);
    }
    CheckPositive("power.max_airspeed_mps", state.power.max_airspeed_mps);
  }
  if (state.towers.empty()) throw StateError("towers: must hold at least one tower");
  if (state.uavs.empty()) throw StateError("uavs: must hold at least one UAV");

  const StateIndex index(state);  // checks the ids

  for (std::size_t i = 0; i < state.towers.size(); ++i) {
    const TowerSnapshot& t = state.towers[i];
    const std::string path = "towers[" + std::to_string(i) + "].";
    CheckPoint(path + "panel_xyz", t.panel_xyz);
    if (t.panels < 1) ThrowFieldError(path + "panels", std::to_string(t.panels), "must be >= 1");
    CheckNonNegative(path + "data_frames", t.data_frames);
    CheckNonNegative(path + "tx_power_w", t.tx_power_w);
    CheckUnitInterval(path + "eta_t", t.eta_t);
  }
  for (std::size_t j = 0; j < state.uavs.size(); ++j) {
    const UavSnapshot& u = state.uavs[j];
    const std::string path = "uavs[" + std::to_string(j) + "].";
    CheckPoint(path + "xyz", u.xyz);
    CheckPoint(path + "next_waypoint_xyz", u.next_waypoint_xyz);
    CheckPositive(path + "capacity_j", u.capacity_j);
    if (!(u.energy_j >= 0.0 && u.energy_j <= u.capacity_j)) {
      ThrowFieldError(path + "energy_j", NumberText(u.energy_j),
                      "must be in [0, capacity_j = " + NumberText(u.capacity_j) + "]");
    }
    CheckUnitInterval(path + "eta_u", u.eta_u);
    CheckNonNegative(path + "buffer_frames", u.buffer_frames);
    for (std::size_t k = 0; k < u.later_waypoints_xyz.size(); ++k) {
      CheckPoint(path + "later_waypoints_xyz[" + std::to_string(k) + "]", u.later_waypoints_xyz[k]);
    }
    const std::size_t frames = u.expected_frames_per_epoch.size();
    if (frames != 0 && frames != 1 + u.later_waypoints_xyz.size()) {
      ThrowFieldError(path + "expected_frames_per_epoch", std::to_string(frames) + " entries",
                      "must be empty or hold 1 + size of later_waypoints_xyz = " +
                          std::to_string(1 + u.later_waypoints_xyz.size()) + " entries");
    }
    for (std::size_t k = 0; k < frames; ++k) {
      CheckNonNegative(path + "expected_frames_per_epoch[" + std::to_string(k) + "]",
                       u.expected_frames_per_epoch[k]);
    }
  }
}

}  // namespace uavsim::scheduler
