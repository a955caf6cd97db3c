// The waypoint table and its epochs (paper Table "Waypoints of UAVs"; docs/model.md section 2,
// "Waypoints and epochs").
// Epoch k (k = 1..K) spans [(k-1) u, k u); at its start each UAV flies to row k's waypoint at the
// cruise speed and then surveys (hovers) there.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace uavsim::world {

struct FlightPlan {
  double epoch_s = 0.0;                                 ///< u [s]
  /// waypoints_xy[k][j]: row k (epoch k + 1) for UAV j [m].
  std::vector<std::vector<Eigen::Vector2d>> waypoints_xy;
  std::vector<double> altitude_m;  ///< flight altitude of each UAV [m]

  int epochs() const { return static_cast<int>(waypoints_xy.size()); }
  int uavs() const { return waypoints_xy.empty() ? 0 : static_cast<int>(waypoints_xy.front().size()); }
  double duration_s() const { return epoch_s * epochs(); }

  /// 0-based epoch index of time t (clamped to the last epoch after the plan ends).
  int EpochAt(double t_s) const;
  /// 3D waypoint of UAV j in 0-based epoch k [m].
  Eigen::Vector3d Waypoint(int epoch, int uav) const;
};

}  // namespace uavsim::world
