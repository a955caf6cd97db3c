// The scheduler's view of the network at one decision epoch (paper §III-C-1; docs/scheduler.md
// section 1): a plain snapshot that the engine fills in and that can be copied freely for
// lookahead, replay and tests. SI units: m, s, W, J; data is counted in frames.
//
// Indices and ids: the towers are `State::towers[0..N-1]` and the UAVs `State::uavs[0..M-1]`.
// Their `id` fields are what decisions and JSON files name; a valid state numbers the towers
// 0..N-1 and the UAVs 0..M-1, each id once, in any order (see ValidateState). Functions that take
// an index say so.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <vector>

namespace uavsim::scheduler {

/// Tower i: its charging panels and the data it has received.
struct TowerSnapshot {
  int id = 0;
  Eigen::Vector3d panel_xyz = Eigen::Vector3d::Zero();  ///< q_i, landing point on the panels [m]
  int panels = 1;                                       ///< H_i, UAVs it can charge at once
  double data_frames = 0.0;                             ///< d_i, frames received so far
  double tx_power_w = 0.0;                              ///< P_tx,i [W]
  double eta_t = 0.0;                                   ///< eta_T,i, transmitter efficiency [-]
};

/// UAV j at the start of the epoch.
struct UavSnapshot {
  int id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();                ///< p_j, position now [m]
  Eigen::Vector3d next_waypoint_xyz = Eigen::Vector3d::Zero();  ///< w_j, where the epoch ends [m]
  double energy_j = 0.0;                                        ///< e_j, battery energy now [J]
  double capacity_j = 0.0;                                      ///< E_j, battery capacity [J]
  double eta_u = 0.0;          ///< eta_U,j, receiver efficiency [-]
  double buffer_frames = 0.0;  ///< b_j, frames stored on board, not yet uploaded
  bool alive = true;           ///< false once the battery ran out: never scheduled, counts 0

  /// Optional, for lookahead (may be empty): the waypoints of the epochs after this one, in order.
  std::vector<Eigen::Vector3d> later_waypoints_xyz;
  /// Optional (may be empty): expected frames generated in this epoch and in each later one, so
  /// 1 + later_waypoints_xyz.size() entries.
  std::vector<double> expected_frames_per_epoch;
};

/// The battery's power at the two speeds the epoch model uses: the rotors' through the drivetrain
/// (docs/model.md section 6); and in a wind, the power by airspeed and the wind it blows
/// (docs/scheduler.md section 3, "Wind").
struct PowerFigures {
  double hover_w = 0.0;   ///< P_0 = P(0) [W]
  double cruise_w = 0.0;  ///< P_v = P(v) at the cruise speed [W]
  /// The mean horizontal wind [m/s]; zero (still air): hover_w and cruise_w are the whole model.
  Eigen::Vector2d wind_xy_mps = Eigen::Vector2d::Zero();
  /// With a wind: the power at airspeeds 0, 1, 2, ... m/s, linear between, held beyond [W].
  std::vector<double> by_airspeed_w;
  /// With a wind: the fastest the UAVs fly through the air [m/s].
  double max_airspeed_mps = 0.0;

  bool still_air() const { return wind_xy_mps.isZero(0.0); }
  /// The power hovering: hover_w in still air, else at the wind's speed.
  double Hover() const;
  /// The ground speed of a leg along `from` -> `to` at cruise speed `cruise_mps`: the cruise speed,
  /// or in a headwind the most the airspeed limit allows; 0 when the wind is too strong to make way.
  double GroundSpeed(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double cruise_mps) const;
  /// The power of that leg flown at `ground_mps`: cruise_w in still air, else at its airspeed.
  double Leg(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double ground_mps) const;
  /// The power at airspeed `mps`, from by_airspeed_w.
  double AtAirspeed(double mps) const;
};

/// When a UAV on its panel takes off again, which decides how its trip is predicted
/// (docs/scheduler.md section 3; the simulator's `charging.departure`, docs/model.md section 8).
enum class Departure {
  kInTime,    ///< in time to be back at its next waypoint by the epoch's end (the paper's)
  kWhenFull,  ///< at the epoch's end, or once full: the UAV ends the epoch on its panel
};

/// "in_time" or "when_full", as scenarios and state files spell them.
const char* DepartureName(Departure departure);
/// Every DepartureName, in the enum's order.
std::vector<std::string> DepartureNames();
/// The departure named `name`; throws StateError naming the allowed ones for any other name.
Departure DepartureFromName(const std::string& name);

/// Everything the scheduler knows at a decision epoch.
struct State {
  double epoch_s = 0.0;           ///< u, epoch length [s]
  double cruise_speed_mps = 0.0;  ///< v [m/s]
  double reserve_fraction = 0.0;  ///< f_res: a trip must leave e_j - P_v t_go >= f_res E_j
  Departure departure = Departure::kInTime;
  PowerFigures power;
  /// The time a trip takes beyond its straight legs and its time on the panel (descent, climb,
  /// braking, the return margin), flown at hover power; 0: the paper's trip [s]
  /// (docs/scheduler.md section 3, "The flown trip").
  double trip_overhead_s = 0.0;
  /// The most the battery stores a second while charging, at stored-energy fractions 0, 1/20,
  /// ..., 1, linear between; empty: the panel's power whole up to full (the paper's) [W].
  std::vector<double> charge_limit_w;
  std::vector<TowerSnapshot> towers;
  std::vector<UavSnapshot> uavs;

  /// The energy after `t_s` on a panel that supplies `supply_w`, from `energy_j` of `capacity_j`:
  /// min(e + supply t, E) for the paper's panel, else with the charge limit.
  double Charged(double energy_j, double capacity_j, double supply_w, double t_s) const;
};

/// Bad state input. The message names the field by its path (`uavs[3].energy_j`), its value, and
/// what is allowed.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks every field of `state` against its allowed range and the id rules above; throws
/// StateError for the first violation, e.g.
/// "uavs[3].energy_j = -5: must be in [0, capacity_j = 367697]". Requires at least one tower and
/// one UAV, finite numbers, epoch_s > 0, cruise_speed_mps > 0, reserve_fraction and efficiencies
/// in [0, 1], powers, frames and tx power >= 0, panels >= 1, capacity_j > 0, energy_j in
/// [0, capacity_j], and expected_frames_per_epoch empty or of size 1 + later_waypoints_xyz.size().
void ValidateState(const State& state);

}  // namespace uavsim::scheduler
