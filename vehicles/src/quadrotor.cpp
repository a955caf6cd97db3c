#include "uavsim/vehicles/quadrotor.h"

#include <algorithm>
#include <cmath>

namespace uavsim::vehicles {
namespace {
constexpr std::array<double, 4> kSpinDirection = {+1.0, -1.0, +1.0, -1.0};  // +1 = CCW from above
constexpr std::array<double, 4> kArmX = {+1.0, -1.0, -1.0, +1.0};
constexpr std::array<double, 4> kArmY = {+1.0, +1.0, -1.0, -1.0};
}  // namespace

RotorMixer::RotorMixer(const QuadrotorSpec& spec) {
  // Rows: collective thrust, torque about x, y, z, as linear functions of the rotor thrusts.
  const double a = spec.arm_length_m / std::sqrt(2.0);
  const double c = spec.torque_coeff / spec.thrust_coeff;  // yaw torque per newton of thrust [m]
  Eigen::Matrix4d mix;
  for (int i = 0; i < 4; ++i) {
    mix(0, i) = 1.0;
    mix(1, i) = a * kArmY[i];
    mix(2, i) = -a * kArmX[i];
    mix(3, i) = -c * kSpinDirection[i];
  }
  inverse_ = mix.inverse();
}

std::array<double, 4> RotorMixer::Mix(double collective_n, const Eigen::Vector3d& torque_B) const {
  const Eigen::Vector4d thrust =
      inverse_ * Eigen::Vector4d(collective_n, torque_B.x(), torque_B.y(), torque_B.z());
  return {thrust[0], thrust[1], thrust[2], thrust[3]};
}

RotorSet::RotorSet(const QuadrotorSpec& spec, double physics_dt_s) : spec_(spec) {
  lag_factor_ = spec.motor_time_constant_s > 0.0
                    ? 1.0 - std::exp(-physics_dt_s / spec.motor_time_constant_s)
                    : 1.0;
}

void RotorSet::Command(const std::array<double, 4>& speed_cmd) {
  for (int i = 0; i < 4; ++i) speed_cmd_[i] = std::clamp(speed_cmd[i], 0.0, spec_.max_rotor_speed_radps);
}

void RotorSet::SetSpeeds(const std::array<double, 4>& speed) {
  Command(speed);
  speed_ = speed_cmd_;
}

double RotorSet::TotalThrust() const {
  double total = 0.0;
  for (double w : speed_) total += spec_.thrust_coeff * w * w;
  return total;
}

Wrench RotorSet::Step(const BodyState& state, const Eigen::Vector3d& wind_W) {
  const double a = spec_.arm_length_m / std::sqrt(2.0);
  double thrust_total = 0.0;
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    speed_[i] += (speed_cmd_[i] - speed_[i]) * lag_factor_;
    const double w2 = speed_[i] * speed_[i];
    const double thrust = spec_.thrust_coeff * w2;
    thrust_total += thrust;
    torque_B.x() += a * kArmY[i] * thrust;
    torque_B.y() -= a * kArmX[i] * thrust;
    torque_B.z() -= kSpinDirection[i] * spec_.torque_coeff * w2;
  }
  const Eigen::Matrix3d R_WB = state.q_WB.toRotationMatrix();
  Wrench wrench;
  wrench.force_W = R_WB.col(2) * thrust_total;
  wrench.torque_W = R_WB * torque_B;
  wrench.force_W += spec_.Drag(state.v_W - wind_W);
  return wrench;
}

}  // namespace uavsim::vehicles
