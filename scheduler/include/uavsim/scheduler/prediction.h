// The one-epoch prediction every reward-based policy uses (docs/scheduler.md section 3), with
// P_v = P(v), P_0 = P(0), p_j the UAV's position, w_j its next waypoint, q_i the tower's panel, e_j
// and E_j the UAV's energy and capacity, u the epoch:
//
//   scheduled j -> i:  t_go = |q_i - p_j| / v,  t_back = |w_j - q_i| / v,  t_c = u - t_go - t_back
//                      feasible iff alive, t_c >= 0 and e_j - P_v t_go >= f_res E_j
//                      E'_j = min(e_j - P_v t_go + P_tx,i eta_T,i eta_U,j t_c, E_j) - P_v t_back
//                      d'_i = d_i + b_j,  b'_j = 0 (uploaded on landing)
//   not scheduled:     t_f = |w_j - p_j| / v,  E'_j = e_j - P_v t_f - P_0 max(u - t_f, 0),
//                      b'_j = b_j
//   dead:              E'_j = 0, b'_j = 0 (a dead UAV's storage is lost)
//
// Energies are clipped at 0; distances are between the 3D points given. The max(u - t_f, 0) only
// matters when the next waypoint is more than one epoch of flight away: the UAV then hovers for no
// time instead of being credited the negative hover time the formula as written would give.
//
// That is the paper's trip, State::departure = kInTime. With kWhenFull the scheduled UAV stays on
// its panel to the epoch's end: t_back = 0, so t_c = u - t_go and E'_j = min(e_j - P_v t_go +
// P_tx,i eta_T,i eta_U,j t_c, E_j), and it ends the epoch at q_i instead of w_j.
#pragma once

#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// Times of UAV j's charging trip to tower i within one epoch.
struct ChargingTrip {
  double go_s = 0.0;      ///< t_go, position to panel [s]
  double back_s = 0.0;    ///< t_back, panel to next waypoint within the epoch (0 for kWhenFull) [s]
  double charge_s = 0.0;  ///< t_c = u - t_go - t_back - the trip's overhead, on the panel (negative: no fit) [s]
  double go_w = 0.0;      ///< the battery's power on the way there: P_v in still air [W]
  double back_w = 0.0;    ///< on the way back [W]
};

/// The trip of UAV `uav_index` to tower `tower_index` (indices into the state's vectors).
ChargingTrip PlanChargingTrip(const State& state, int uav_index, int tower_index);

/// Whether UAV `uav_index` may be matched to tower `tower_index`: alive, t_c >= 0 and
/// e_j - P_v t_go >= f_res E_j. Panel capacity is a property of the whole matching (see
/// CheckMatching). Throws std::out_of_range for an index outside the state.
bool Feasible(const State& state, int uav_index, int tower_index);

/// E'_j [J] of UAV `uav_index` if it is scheduled to tower `tower_index` (the pair must be
/// feasible).
double ScheduledEnergy(const State& state, int uav_index, int tower_index);

/// E'_j [J] of UAV `uav_index` if it is not scheduled (0 for a dead UAV).
double UnscheduledEnergy(const State& state, int uav_index);

/// The predicted state at the end of the epoch, by index into the state's vectors.
struct Prediction {
  std::vector<double> energy_j;       ///< E'_j [J] per UAV
  std::vector<double> tower_frames;   ///< d'_i per tower
  std::vector<double> buffer_frames;  ///< b'_j per UAV
  std::vector<Eigen::Vector3d> xyz;   ///< where each UAV ends the epoch: w_j, or q_i (kWhenFull)
};

/// Applies `matching` (ids as in the state) for one epoch. Throws std::invalid_argument when the
/// matching is not feasible (see CheckMatching).
Prediction Predict(const State& state, const std::vector<Assignment>& matching);

/// The outcome `state` is, as what a perfect prediction of the epoch that ended in it would have
/// been: alive UAVs' energies and buffers (0 for dead ones, whose storage is lost) and the
/// towers' frames. Scoring it with Reward gives the reward an epoch realised.
Prediction Realized(const State& state);

/// The state at the start of the next epoch when the epoch goes as `prediction` says: every UAV
/// sits where the prediction ends it, and its next waypoint is the first of `later_waypoints_xyz`
/// (a UAV without later waypoints keeps its waypoint); energies and tower frames are the predicted ones; buffers
/// are b'_j plus the first of `expected_frames_per_epoch` (0 when empty), whose remaining entries
/// move up; a UAV predicted to end with no energy is dead from then on.
State AdvanceEpoch(const State& state, const Prediction& prediction);

}  // namespace uavsim::scheduler
