// Quadrotor airframe: X-configuration rotors with first-order motor lag, thrust and yaw torque
// from rotor speed, linear and quadratic body drag. Pure dynamics: it turns rotor commands and a
// body state into a wrench; the engine applies that wrench to the Bullet body and steps it.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "uavsim/vehicles/body_state.h"

namespace uavsim::vehicles {

/// Constant airframe description. SI units.
struct QuadrotorSpec {
  double mass_kg = 0.0;                                         ///< [kg]
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d::Zero();       ///< principal inertia, body axes
  Eigen::Vector3d collision_box_m = Eigen::Vector3d::Zero();    ///< full extents of the hull [m]
  double arm_length_m = 0.0;                                    ///< centre to rotor axis [m]
  double thrust_coeff = 0.0;        ///< k_f: rotor thrust = k_f w^2 [N/(rad/s)^2]
  double torque_coeff = 0.0;        ///< k_m: rotor drag torque = k_m w^2 [N m/(rad/s)^2]
  double max_rotor_speed_radps = 0.0;  ///< [rad/s]
  double motor_time_constant_s = 0.0;  ///< first-order lag of rotor speed [s]
  Eigen::Vector3d drag_linear = Eigen::Vector3d::Zero();     ///< F = -c1 v, per world axis [N s/m]
  Eigen::Vector3d drag_quadratic = Eigen::Vector3d::Zero();  ///< F = -c2 |v| v [N s^2/m^2]

  double max_total_thrust_n() const {
    return 4.0 * thrust_coeff * max_rotor_speed_radps * max_rotor_speed_radps;
  }
  /// Air drag [N] at velocity `v_W` through the air: -(c1 v + c2 |v| v), per world axis.
  Eigen::Vector3d Drag(const Eigen::Vector3d& v_W) const {
    return -(drag_linear.cwiseProduct(v_W) + drag_quadratic.cwiseProduct(v_W) * v_W.norm());
  }
};

/// Force and torque on the body, both in the world frame, about the centre of mass.
struct Wrench {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   ///< [N], without gravity
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();  ///< [N m]
};

/// Rotor layout (X configuration, viewed from above, x forward):
///   rotor 0 at (+a, +a) spins CCW, 1 at (-a, +a) CW, 2 at (-a, -a) CCW, 3 at (+a, -a) CW,
/// with a = arm / sqrt(2). A CCW rotor's drag torque pushes the body clockwise (-z).
/// The mixer maps collective thrust and body torques to the four rotor thrusts.
class RotorMixer {
 public:
  explicit RotorMixer(const QuadrotorSpec& spec);
  /// Thrust [N] of each rotor for collective thrust [N] and body torque [N m], unsaturated.
  std::array<double, 4> Mix(double collective_n, const Eigen::Vector3d& torque_B) const;

 private:
  Eigen::Matrix4d inverse_;
};

/// The four rotors of one vehicle: their speeds (state) and the commands they lag behind.
class RotorSet {
 public:
  explicit RotorSet(const QuadrotorSpec& spec, double physics_dt_s);

  /// Rotor speed commands [rad/s], clamped to [0, max_rotor_speed_radps].
  void Command(const std::array<double, 4>& speed_cmd);
  /// All commands to zero: the motors stop (they spin down with the motor lag).
  void Stop() { speed_cmd_.fill(0.0); }
  /// Sets rotor speeds and commands at once, skipping the lag (test set-ups, initial hover).
  void SetSpeeds(const std::array<double, 4>& speed);

  /// Advances the motor lag one physics step and returns the wrench of rotors and drag, the drag
  /// from the velocity through air moving at `wind_W`.
  Wrench Step(const BodyState& state, const Eigen::Vector3d& wind_W = Eigen::Vector3d::Zero());

  /// Total rotor thrust [N] at the current rotor speeds.
  double TotalThrust() const;
  const std::array<double, 4>& speeds() const { return speed_; }

 private:
  QuadrotorSpec spec_;
  double lag_factor_ = 0.0;  ///< 1 - exp(-dt / tau): exact discretisation of the first-order lag
  std::array<double, 4> speed_{};
  std::array<double, 4> speed_cmd_{};
};

}  // namespace uavsim::vehicles
