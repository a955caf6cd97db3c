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
  s.max_rotor_speed_radps = 1000.0;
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

// The layout as docs/model.md ("Rotors") documents it, written out apart from the code: rotor i sits at
// kRotorXy[i] * arm / sqrt(2) and spins counter-clockwise seen from above where kCcw[i]. A CCW
// rotor's drag torque pushes the body clockwise: -k_m w^2 about z.
constexpr double kRotorXy[4][2] = {{+1, +1}, {-1, +1}, {-1, -1}, {+1, -1}};
constexpr bool kCcw[4] = {true, false, true, false};

/// The body torque [N m] of rotor thrusts `thrust` [N]: sum of r_i x (0, 0, T_i) and the yaw
/// torques, T_i k_m / k_f each.
Eigen::Vector3d HandTorque(const QuadrotorSpec& spec, const std::array<double, 4>& thrust) {
  const double a = spec.arm_length_m / std::sqrt(2.0);
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r(a * kRotorXy[i][0], a * kRotorXy[i][1], 0.0);
    torque += r.cross(Eigen::Vector3d(0.0, 0.0, thrust[i]));
    torque.z() += (kCcw[i] ? -1.0 : 1.0) * spec.torque_coeff / spec.thrust_coeff * thrust[i];
  }
  return torque;
}

TEST(RotorSet, EachRotorPushesWhereTheLayoutPutsIt) {
  const QuadrotorSpec spec = Airframe();
  const double w = 700.0;
  const double thrust = spec.thrust_coeff * w * w;  // 4.9 N
  for (int i = 0; i < 4; ++i) {
    RotorSet rotors(spec, kDt);
    std::array<double, 4> speed{};
    speed[i] = w;
    rotors.SetSpeeds(speed);
    const Wrench wrench = rotors.Step(BodyState{});
    std::array<double, 4> alone{};
    alone[i] = thrust;
    // Rotor 0 at (+a, +a), CCW: (a T, -a T, -k_m w^2) = (0.606, -0.606, -0.0784) N m.
    EXPECT_LT((wrench.torque_W - HandTorque(spec, alone)).norm(), 1e-12) << "rotor " << i;
    EXPECT_NEAR(wrench.force_W.z(), thrust, 1e-12) << "rotor " << i;
  }
}

TEST(RotorMixer, InvertsTheDocumentedRotorGeometry) {
  const QuadrotorSpec spec = Airframe();
  const RotorMixer mixer(spec);
  for (const Eigen::Vector3d& torque_B :
       {Eigen::Vector3d(0.02, -0.015, 0.004), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0),
        Eigen::Vector3d(0, 0, 0.01)}) {
    const std::array<double, 4> thrust = mixer.Mix(14.0, torque_B);
    EXPECT_NEAR(thrust[0] + thrust[1] + thrust[2] + thrust[3], 14.0, 1e-12);
    EXPECT_LT((HandTorque(spec, thrust) - torque_B).norm(), 1e-12) << torque_B.transpose();
  }
  // A positive roll torque (about +x) lifts the +y side: rotors 0 and 1 push harder.
  const std::array<double, 4> roll = mixer.Mix(14.0, {0.1, 0, 0});
  EXPECT_GT(roll[0], roll[3]);
  EXPECT_GT(roll[1], roll[2]);
  // A positive yaw torque comes from the clockwise rotors, 1 and 3.
  const std::array<double, 4> yaw = mixer.Mix(14.0, {0, 0, 0.01});
  EXPECT_GT(yaw[1], yaw[0]);
  EXPECT_GT(yaw[3], yaw[2]);
}

TEST(RotorMixer, RotorsSpunToTheMixedThrustsGiveTheCommandedWrench) {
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
