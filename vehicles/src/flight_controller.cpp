#include "uavsim/vehicles/flight_controller.h"

#include <algorithm>
#include <cmath>

namespace uavsim::vehicles {
namespace {

Eigen::Vector2d ClampNorm(const Eigen::Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector2d(v * (max_norm / n)) : v;
}

}  // namespace

FlightController::FlightController(const ControllerSpec& spec, const QuadrotorSpec& airframe,
                                   double gravity_mps2, double control_dt_s)
    : spec_(spec), airframe_(airframe), mixer_(airframe), gravity_(gravity_mps2),
      dt_(control_dt_s) {}

double FlightController::HoverRotorSpeed() const {
  return std::sqrt(airframe_.mass_kg * gravity_ / (4.0 * airframe_.thrust_coeff));
}

std::array<double, 4> FlightController::Update(const FlightTarget& target, const BodyState& state,
                                               ControllerState& memory) const {
  const double m = airframe_.mass_kg;

  // Position loop. Horizontally the speed command is the smallest of the cruise speed, the
  // proportional law and the speed from which the vehicle can still brake at half its
  // acceleration limit, so long legs fly at cruise speed and arrive without overshoot.
  const Eigen::Vector3d e_p = target.position_W - state.p_W;
  const Eigen::Vector2d e_h = e_p.head<2>();
  const double dist_h = e_h.norm();
  Eigen::Vector3d v_cmd = Eigen::Vector3d::Zero();
  if (dist_h > 1e-9) {
    const double brake_speed = std::sqrt(spec_.max_accel_mps2 * dist_h);
    const double speed = std::min({spec_.max_speed_mps, spec_.position_gain * dist_h, brake_speed});
    v_cmd.head<2>() = e_h * (speed / dist_h);
  }
  if (!target.steer_W.isZero()) {
    v_cmd.head<2>() = ClampNorm(v_cmd.head<2>() + target.steer_W, spec_.max_speed_mps);
  }
  const double max_vertical = target.max_vertical_mps > 0.0
                                  ? std::min(target.max_vertical_mps, spec_.max_climb_mps)
                                  : spec_.max_climb_mps;
  v_cmd.z() = std::clamp(spec_.position_gain * e_p.z(), -max_vertical, max_vertical);

  // Velocity loop (PI) with drag feed-forward, giving the wanted acceleration.
  const Eigen::Vector3d e_v = v_cmd - state.v_W;
  Eigen::Vector3d a_cmd = spec_.velocity_gain * e_v +
                          spec_.velocity_integral_gain * memory.velocity_error_integral;
  bool saturated = a_cmd.head<2>().norm() > spec_.max_accel_mps2;
  a_cmd.head<2>() = ClampNorm(a_cmd.head<2>(), spec_.max_accel_mps2);
  Eigen::Vector3d force = m * (a_cmd + Eigen::Vector3d(0.0, 0.0, gravity_)) - airframe_.Drag(state.v_W);

  // Tilt limit: keep the vertical component, shorten the horizontal one.
  force.z() = std::max(force.z(), 0.2 * m * gravity_);
  const double max_horizontal = force.z() * std::tan(spec_.max_tilt_rad);
  saturated = saturated || force.head<2>().norm() > max_horizontal;
  force.head<2>() = ClampNorm(force.head<2>(), max_horizontal);

  // Integrate only while neither the acceleration nor the tilt limit is active (anti-windup: a
  // long acceleration to cruise speed would otherwise wind it up and overshoot), and bound it.
  if (!saturated) {
    memory.velocity_error_integral += e_v * dt_;
    const double bound = 2.0 / std::max(spec_.velocity_integral_gain, 1e-9);  // <= 2 m/s^2
    memory.velocity_error_integral = memory.velocity_error_integral.cwiseMax(-bound).cwiseMin(bound);
  }

  // Desired attitude: body z along the force, body x towards the held yaw.
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d heading(std::cos(target.yaw_rad), std::sin(target.yaw_rad), 0.0);
  const Eigen::Vector3d b2 = b3.cross(heading).normalized();
  const Eigen::Vector3d b1 = b2.cross(b3);
  Eigen::Matrix3d R_WD;
  R_WD << b1, b2, b3;
  const Eigen::Quaterniond q_WD(R_WD);

  // Collective thrust: the force projected on the current body z axis.
  const Eigen::Matrix3d R_WB = state.q_WB.toRotationMatrix();
  const double collective = std::max(force.dot(R_WB.col(2)), 0.0);

  // Attitude loop: rate command proportional to the error quaternion, shortest way round.
  Eigen::Quaterniond q_BD = state.q_WB.conjugate() * q_WD;
  if (q_BD.w() < 0.0) q_BD.coeffs() = -q_BD.coeffs();
  memory.attitude_error_rad = 2.0 * std::atan2(q_BD.vec().norm(), q_BD.w());
  Eigen::Vector3d rate_cmd = 2.0 * spec_.attitude_gain * q_BD.vec();
  rate_cmd = rate_cmd.cwiseMax(-spec_.max_rate_radps).cwiseMin(spec_.max_rate_radps);

  // Rate loop with gyroscopic compensation: tau = J k_r (w_cmd - w) + w x J w.
  const Eigen::Vector3d& J = airframe_.inertia_kgm2;
  const Eigen::Vector3d torque =
      J.cwiseProduct(spec_.rate_gain * (rate_cmd - state.w_B)) + state.w_B.cross(J.cwiseProduct(state.w_B));

  // Mixer: thrust per rotor, saturated, then rotor speeds.
  const std::array<double, 4> thrust = mixer_.Mix(collective, torque);
  const double max_rotor_thrust = airframe_.thrust_coeff * airframe_.max_rotor_speed_radps * airframe_.max_rotor_speed_radps;
  std::array<double, 4> speed{};
  for (int i = 0; i < 4; ++i) {
    speed[i] = std::sqrt(std::clamp(thrust[i], 0.0, max_rotor_thrust) / airframe_.thrust_coeff);
  }
  return speed;
}

}  // namespace uavsim::vehicles
