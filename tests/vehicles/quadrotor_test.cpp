// Rotor set: motor lag, mixer, thrust and torque against closed forms.
#include "uavsim/vehicles/quadrotor.h"

#include <cmath>

#include <gtest/gtest.h>

namespace uavsim::vehicles {
namespace {

QuadrotorSpec Airframe() {
  QuadrotorSpec s;
  s.mass_kg = 1.375;
  s.inertia_kgm2 = {0.014, 0.014, 0.025};
  s.collision_box_m = {0.35, 0.35, 0.12};
  s.arm_length_m = 0.175;
  s.thrust_coeff = 1.0e-5;
  s.torque_coeff = 1.6e-7;
  s.max_rotor_speed = 1000.0;
  s.motor_time_constant_s = 0.03;
  return s;
}

constexpr double kDt = 1.0 / 240.0;

TEST(RotorSet, MotorLagFollowsTheFirstOrderStepResponse) {
  RotorSet rotors(Airframe(), kDt);
  rotors.SetSpeeds({400, 400, 400, 400});
  rotors.Command({800, 800, 800, 800});
  const BodyState level;
  for (int n = 1; n <= 48; ++n) {
    rotors.Step(level);
    // w(t) = w1 + (w0 - w1) exp(-t / tau): the discretisation is exact, so only rounding remains.
    const double expected = 800.0 - 400.0 * std::exp(-n * kDt / 0.03);
    ASSERT_NEAR(rotors.speeds()[0], expected, 1e-9) << "step " << n;
  }
}

TEST(RotorSet, CommandsAreClampedToTheMotorRange) {
  RotorSet rotors(Airframe(), kDt);
  rotors.SetSpeeds({-5, 2000, 500, 0});
  EXPECT_EQ(rotors.speeds()[0], 0.0);
  EXPECT_EQ(rotors.speeds()[1], 1000.0);
  EXPECT_EQ(rotors.speeds()[2], 500.0);
}

TEST(RotorSet, EqualRotorsGiveThrustAlongBodyZAndNoTorque) {
  RotorSet rotors(Airframe(), kDt);
  rotors.SetSpeeds({600, 600, 600, 600});
  BodyState tilted;
  tilted.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Wrench w = rotors.Step(tilted);
  const double thrust = 4.0 * 1.0e-5 * 600.0 * 600.0;
  EXPECT_NEAR(rotors.TotalThrust(), thrust, 1e-12);
  EXPECT_LT((w.force_W - tilted.q_WB * Eigen::Vector3d(0, 0, thrust)).norm(), 1e-12);
  EXPECT_LT(w.torque_W.norm(), 1e-12);  // the spin directions alternate, so yaw torques cancel
}

TEST(RotorMixer, InvertsTheRotorGeometry) {
  const QuadrotorSpec spec = Airframe();
  RotorSet rotors(spec, kDt);
  const Eigen::Vector3d torque_B(0.02, -0.015, 0.004);
  const std::array<double, 4> thrust = RotorMixer(spec).Mix(14.0, torque_B);
  std::array<double, 4> speed{};
  for (int i = 0; i < 4; ++i) speed[i] = std::sqrt(thrust[i] / spec.thrust_coeff);
  rotors.SetSpeeds(speed);
  const Wrench w = rotors.Step(BodyState{});
  // Level body: world and body axes coincide, so the wrench is the commanded one.
  EXPECT_NEAR(w.force_W.z(), 14.0, 1e-9);
  EXPECT_LT((w.torque_W - torque_B).norm(), 1e-9);
}

TEST(RotorSet, DragOpposesVelocityLinearlyAndQuadratically) {
  QuadrotorSpec spec = Airframe();
  spec.drag_linear = {0.1, 0.1, 0.2};
  spec.drag_quadratic = {0.01, 0.01, 0.02};
  RotorSet rotors(spec, kDt);
  BodyState moving;
  moving.v_W = {20.0, 0.0, 0.0};
  const Wrench w = rotors.Step(moving);  // rotors stopped: drag only
  EXPECT_NEAR(w.force_W.x(), -(0.1 * 20.0 + 0.01 * 20.0 * 20.0), 1e-12);
  EXPECT_NEAR(w.force_W.y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace uavsim::vehicles
