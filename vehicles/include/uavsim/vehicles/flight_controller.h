// Cascaded flight controller: position -> velocity -> attitude -> body rates -> rotor speeds.
// It runs at the control rate; between its ticks the rotor commands are held (zero-order hold).
#pragma once

#include <array>

#include <Eigen/Core>

#include "uavsim/vehicles/body_state.h"
#include "uavsim/vehicles/quadrotor.h"

namespace uavsim::vehicles {

/// Gains and limits of the cascade. Each loop is a first-order target with the bandwidth given
/// [1/s]; the loops are spaced by about 3x so the inner one has settled when the outer one moves.
struct ControllerSpec {
  double position_gain = 0.0;          ///< [1/s]
  double velocity_gain = 0.0;          ///< [1/s]
  double velocity_integral_gain = 0.0; ///< [1/s^2]
  double attitude_gain = 0.0;          ///< [1/s]
  double rate_gain = 0.0;              ///< [1/s]
  double max_speed_mps = 0.0;          ///< horizontal speed limit (the cruise speed v)
  double max_climb_mps = 0.0;          ///< vertical speed limit, both ways [m/s]
  double max_accel_mps2 = 0.0;         ///< horizontal acceleration limit [m/s^2]
  double max_tilt_rad = 0.0;           ///< tilt of the thrust axis from vertical [rad]
  double max_rate_radps = 0.0;         ///< body-rate limit [rad/s]
};

/// Where the controller should take the vehicle.
struct FlightTarget {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();  ///< [m]
  double yaw_rad = 0.0;                                  ///< heading held [rad]
  double max_vertical_mps = 0.0;  ///< a tighter vertical speed limit (landing); 0: the spec's
  /// Added to the position loop's horizontal speed command, the sum held to the speed limit:
  /// steering aside from another UAV (engine/separation.h). Zero leaves the command untouched.
  Eigen::Vector2d steer_W = Eigen::Vector2d::Zero();  ///< [m/s]
};

/// Evolving controller memory (integrator), copyable with the rest of the vehicle state.
struct ControllerState {
  Eigen::Vector3d velocity_error_integral = Eigen::Vector3d::Zero();  ///< [m]
  /// The last tick's angle between the wanted and the actual attitude: what a diverging loop
  /// makes grow (docs/model.md section 4, "Stability") [rad].
  double attitude_error_rad = 0.0;
};

class FlightController {
 public:
  FlightController(const ControllerSpec& spec, const QuadrotorSpec& airframe, double gravity_mps2,
                   double control_dt_s);

  /// One control tick: rotor speed commands [rad/s] that steer `state` towards `target`.
  std::array<double, 4> Update(const FlightTarget& target, const BodyState& state,
                               ControllerState& memory) const;

  /// Rotor speed [rad/s] at which four rotors carry the weight m g.
  double HoverRotorSpeed() const;

 private:
  ControllerSpec spec_;
  QuadrotorSpec airframe_;
  RotorMixer mixer_;
  double gravity_ = 0.0;
  double dt_ = 0.0;
};

}  // namespace uavsim::vehicles
