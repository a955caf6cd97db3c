// The controller's stability check against closed forms, and against the controller itself
// flying a hand-integrated rigid body (docs/model.md section 4, "Stability").
#include "uavsim/vehicles/loop_stability.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>

#include "uavsim/vehicles/quadrotor.h"

namespace uavsim::vehicles {
namespace {

constexpr double kControlDt = 1.0 / 48.0;
constexpr double kPhysicsDt = 1.0 / 240.0;
constexpr double kMotorLagS = 0.03;
constexpr double kGravity = 9.81;
constexpr LoopTiming kPaperTiming{kControlDt, kPhysicsDt, kMotorLagS};
constexpr LoopTiming kNoLag{kControlDt, kPhysicsDt, 0.0};

/// docs/model.md section 4's gains.
ControllerSpec PaperGains() {
  ControllerSpec c;
  c.position_gain = 0.8;
  c.velocity_gain = 2.0;
  c.velocity_integral_gain = 0.4;
  c.attitude_gain = 6.0;
  c.rate_gain = 18.0;
  c.max_speed_mps = 20.0;
  c.max_climb_mps = 5.0;
  c.max_accel_mps2 = 4.0;
  c.max_tilt_rad = 35.0 * M_PI / 180.0;
  c.max_rate_radps = 200.0 * M_PI / 180.0;
  return c;
}

QuadrotorSpec Airframe() {
  QuadrotorSpec s;
  s.mass_kg = 1.375;
  s.inertia_kgm2 = {0.014, 0.014, 0.025};
  s.arm_length_m = 0.175;
  s.thrust_coeff = 1.0e-5;
  s.torque_coeff = 1.6e-7;
  s.max_rotor_speed_radps = 1000.0;
  s.motor_time_constant_s = kMotorLagS;
  return s;
}

TEST(Stability, WithoutMotorLagTheRateLoopHoldsBelowTwiceTheControlRate) {
  // w_{k+1} = (1 - K_r dt) w_k: stable while K_r dt < 2.
  ControllerSpec c = PaperGains();
  c.rate_gain = 60.0;
  EXPECT_NEAR(SpectralRadius(c, Loop::kRate, kNoLag), std::abs(1.0 - 60.0 * kControlDt), 1e-12);
  c.rate_gain = 1000.0;
  const StabilityCheck check = CheckStability(c, kNoLag);
  ASSERT_FALSE(check.stable);
  EXPECT_EQ(check.loop, Loop::kRate);
  EXPECT_EQ(GainName(check.loop), "rate_gain");
  EXPECT_DOUBLE_EQ(check.gain, 1000.0);
  EXPECT_NEAR(check.bound, 2.0 / kControlDt, 1e-9);
  EXPECT_NEAR(check.spectral_radius, 1000.0 * kControlDt - 1.0, 1e-9);
}

TEST(Stability, WithoutMotorLagTheAttitudeLoopHasTheHeldCommandsPoles) {
  // The angular acceleration a = K_r (K_att (0 - theta) - w), held over the N = 5 physics steps
  // dt of a tick h = N dt, each turning by its new rate: theta gains dt (w + n dt a), n = 1..N,
  //   theta' = theta + h w + h^2 (N + 1) / (2 N) a,   w' = w + h a.
  // The roots of the 2x2 map's characteristic polynomial z^2 - trace z + det, by hand.
  ControllerSpec c = PaperGains();
  for (const double ka : {6.0, 20.0, 40.0}) {
    c.attitude_gain = ka;
    const double kr = c.rate_gain, h = kControlDt, q = h * h * 6.0 / 10.0;
    const double a = 1.0 - q * kr * ka, b = h - q * kr;
    const double cc = -h * kr * ka, d = 1.0 - h * kr;
    const std::complex<double> trace = a + d, det = a * d - b * cc;
    const std::complex<double> root = std::sqrt(trace * trace - 4.0 * det);
    const double expected =
        std::max(std::abs(0.5 * (trace + root)), std::abs(0.5 * (trace - root)));
    EXPECT_NEAR(SpectralRadius(c, Loop::kAttitude, kNoLag), expected, 1e-12) << "K_att " << ka;
  }
}

TEST(Stability, ThePaperGainsAreStableAndEachBoundIsWhereTheRadiusCrossesOne) {
  const ControllerSpec paper = PaperGains();
  EXPECT_TRUE(CheckStability(paper, kPaperTiming).stable);
  struct Case {
    Loop loop;
    double ControllerSpec::*gain;
  };
  for (const Case& k : {Case{Loop::kRate, &ControllerSpec::rate_gain},
                        Case{Loop::kAttitude, &ControllerSpec::attitude_gain},
                        Case{Loop::kVelocity, &ControllerSpec::velocity_gain},
                        Case{Loop::kVelocityIntegral, &ControllerSpec::velocity_integral_gain},
                        Case{Loop::kPosition, &ControllerSpec::position_gain}}) {
    ControllerSpec c = paper;
    c.*k.gain = 1e4;
    const StabilityCheck check = CheckStability(c, kPaperTiming);
    ASSERT_FALSE(check.stable) << GainName(k.loop);
    EXPECT_EQ(check.loop, k.loop);
    EXPECT_GT(check.spectral_radius, 1.0);
    // The paper's gain sits below its bound, and the radius is 1 at the bound.
    EXPECT_GT(check.bound, paper.*k.gain) << GainName(k.loop);
    c.*k.gain = check.bound * (1.0 - 1e-6);
    EXPECT_LT(SpectralRadius(c, k.loop, kPaperTiming), 1.0) << GainName(k.loop);
    c.*k.gain = check.bound * (1.0 + 1e-6);
    EXPECT_GT(SpectralRadius(c, k.loop, kPaperTiming), 1.0) << GainName(k.loop);
  }
}

/// The largest attitude error in two windows of control ticks, of the controller and rotors
/// flying a rigid body integrated by hand at the physics rate from a hover tilted by 1e-6 rad: a
/// disturbance small enough to stay linear.
struct Envelope {
  double early = 0.0, late = 0.0;
};
Envelope FlyFromATiltedHover(const ControllerSpec& c, int early_tick, int late_tick, int window) {
  const QuadrotorSpec airframe = Airframe();
  const FlightController controller(c, airframe, kGravity, kControlDt);
  RotorSet rotors(airframe, kPhysicsDt);
  const double hover = controller.HoverRotorSpeed();
  rotors.SetSpeeds({hover, hover, hover, hover});
  BodyState s;
  s.p_W = {0.0, 0.0, 100.0};
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(1e-6, Eigen::Vector3d::UnitX()));
  FlightTarget target;
  target.position_W = s.p_W;
  ControllerState memory;
  Envelope envelope;
  const int steps_per_tick = static_cast<int>(std::lround(kControlDt / kPhysicsDt));
  for (int tick = 0; tick < late_tick + window; ++tick) {
    rotors.Command(controller.Update(target, s, memory));
    if (tick >= early_tick && tick < early_tick + window)
      envelope.early = std::max(envelope.early, memory.attitude_error_rad);
    if (tick >= late_tick) envelope.late = std::max(envelope.late, memory.attitude_error_rad);
    for (int k = 0; k < steps_per_tick; ++k) {
      // Semi-implicit Euler, as Bullet steps a body.
      const Wrench w = rotors.Step(s);
      s.v_W += (w.force_W / airframe.mass_kg - Eigen::Vector3d(0.0, 0.0, kGravity)) * kPhysicsDt;
      s.p_W += s.v_W * kPhysicsDt;
      const Eigen::Vector3d& J = airframe.inertia_kgm2;
      const Eigen::Vector3d torque_B = s.q_WB.conjugate() * w.torque_W;
      s.w_B += (torque_B - s.w_B.cross(J.cwiseProduct(s.w_B))).cwiseQuotient(J) * kPhysicsDt;
      const Eigen::Vector3d turn = s.w_B * kPhysicsDt;
      if (turn.norm() > 0.0)
        s.q_WB = (s.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())))
                     .normalized();
    }
  }
  return envelope;
}

TEST(Stability, TheControllerFlyingARigidBodyGrowsAsTheRadiusSays) {
  // Gains on either side of the bounds. Where the check finds the cascade unstable, the flown
  // disturbance grows per control tick by its spectral radius: the model is the simulation's own
  // step, linearised, and over 200 ticks the fastest-growing mode leaves the others behind.
  // Where it is stable, the disturbance dies away.
  struct Case {
    const char* what;
    double ControllerSpec::*gain;
    double value;
  };
  for (const Case& k : {Case{"paper", &ControllerSpec::rate_gain, 18.0},
                        Case{"rate 100", &ControllerSpec::rate_gain, 100.0},
                        Case{"rate 110", &ControllerSpec::rate_gain, 110.0},
                        Case{"rate 120", &ControllerSpec::rate_gain, 120.0},
                        Case{"attitude 22", &ControllerSpec::attitude_gain, 22.0},
                        Case{"attitude 24", &ControllerSpec::attitude_gain, 24.0}}) {
    ControllerSpec c = PaperGains();
    c.*k.gain = k.value;
    const double radius = SpectralRadius(c, Loop::kPosition, kPaperTiming);
    const int early = 100, late = 300, window = 48;
    const Envelope e = FlyFromATiltedHover(c, early, late, window);
    const double measured = std::pow(e.late / e.early, 1.0 / (late - early));
    EXPECT_EQ(CheckStability(c, kPaperTiming).stable, radius < 1.0) << k.what;
    if (radius > 1.0) {
      EXPECT_NEAR(measured, radius, 1e-3) << k.what;
    } else {
      EXPECT_LT(measured, 1.0) << k.what;
    }
  }
  // The cases span both sides.
  ControllerSpec c = PaperGains();
  c.rate_gain = 100.0;
  EXPECT_TRUE(CheckStability(c, kPaperTiming).stable);
  c.rate_gain = 110.0;
  EXPECT_FALSE(CheckStability(c, kPaperTiming).stable);
}

}  // namespace
}  // namespace uavsim::vehicles
