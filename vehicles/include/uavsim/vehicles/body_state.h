// Plain kinematic state of a rigid body, read from the physics engine after a step.
#pragma once

#include <Eigen/Geometry>

namespace uavsim::vehicles {

/// Rigid-body state in the world frame W (x east, y north, z up) with body frame B.
struct BodyState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< position of the centre of mass [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< velocity [m/s]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude, body to world
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();             ///< angular velocity in B [rad/s]

  double horizontal_speed() const { return v_W.head<2>().norm(); }
};

}  // namespace uavsim::vehicles
