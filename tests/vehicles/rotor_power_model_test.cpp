// The rotary-wing power model against the formula written out by hand and against the numbers
// DESIGN.md 3.3 states for each preset.
#include "uavsim/vehicles/rotor_power_model.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace uavsim::vehicles {
namespace {

constexpr double kBodyWeightN = 1.375 * 9.80665;  // W = m g of the simulated 1.375 kg body

// Independent evaluation of the paper's equation with the printed table, for cross-checking.
double HandPower(double v, double w, double v0) {
  const double a = 0.503, r = 0.4, omega = 300.0, rho = 1.225, s = 0.05, delta = 0.012, k = 0.1,
               d0 = 0.6, u_tip = 120.0;
  const double p_o = delta / 8.0 * rho * s * a * std::pow(omega, 3) * std::pow(r, 3);
  const double p_i = (1.0 + k) * std::pow(w, 1.5) / std::sqrt(2.0 * rho * a);
  return p_o * (1.0 + 3.0 * v * v / (u_tip * u_tip)) +
         p_i * std::sqrt(std::sqrt(1.0 + std::pow(v, 4) / (4.0 * std::pow(v0, 4))) - v * v / (2.0 * v0 * v0)) +
         0.5 * d0 * rho * s * a * v * v * v;
}

struct PresetCase {
  const char* preset;
  double weight_n;
  double v0;
  double hover_w;   // DESIGN.md 3.3, two decimals
  double cruise_w;  // at 20 m/s, two decimals
};

class PresetTest : public ::testing::TestWithParam<PresetCase> {};

TEST_P(PresetTest, MatchesTheFormulaAndTheDesignNumbers) {
  const PresetCase& c = GetParam();
  const RotorPowerModel model(RotorPowerPreset(c.preset), kBodyWeightN);
  const double v0 = c.v0 > 0 ? c.v0 : std::sqrt(c.weight_n / (2.0 * 1.225 * 0.503));
  // 1e-6 relative: the two evaluations differ only by rounding order (~1e-15).
  EXPECT_NEAR(model.Power(0.0), HandPower(0.0, c.weight_n, v0), 1e-6 * c.hover_w);
  EXPECT_NEAR(model.Power(20.0), HandPower(20.0, c.weight_n, v0), 1e-6 * c.cruise_w);
  // DESIGN.md prints two decimals: half a unit in the last place.
  EXPECT_NEAR(model.Power(0.0), c.hover_w, 0.005);
  EXPECT_NEAR(model.Power(20.0), c.cruise_w, 0.005);
  EXPECT_NEAR(model.weight_n(), c.weight_n, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllPresets, PresetTest,
                         ::testing::Values(PresetCase{"default", kBodyWeightN, 0.0, 128.92, 168.56},
                                           PresetCase{"paper-printed", kBodyWeightN, 4.03, 128.92, 170.33},
                                           PresetCase{"zeng2019", 20.0, 4.03, 168.48, 178.30}),
                         [](const auto& param_info) {
                           std::string name = param_info.param.preset;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(RotorPowerModel, DefaultDerivesInducedVelocityFromMomentumTheory) {
  const RotorPowerModel model(RotorPowerPreset("default"), kBodyWeightN);
  // v_0 = sqrt(W / (2 rho A)) = 3.31 m/s (DESIGN.md 3.3).
  EXPECT_NEAR(model.induced_velocity_mps(), std::sqrt(kBodyWeightN / (2.0 * 1.225 * 0.503)), 1e-12);
  EXPECT_NEAR(model.induced_velocity_mps(), 3.31, 0.005);
}

TEST(RotorPowerModel, MinimumPowerSpeedOfDefaultIs833) {
  const RotorPowerModel model(RotorPowerPreset("default"), kBodyWeightN);
  const double v_star = model.MinimumPowerSpeed();
  EXPECT_NEAR(v_star, 8.33, 0.005);  // DESIGN.md / the issue give two decimals
  // It is a minimum: a step either side costs more.
  EXPECT_LT(model.Power(v_star), model.Power(v_star - 0.05));
  EXPECT_LT(model.Power(v_star), model.Power(v_star + 0.05));
}

TEST(RotorPowerModel, ThrustCoupledEqualsPlainModelAtWeight) {
  const RotorPowerModel model(RotorPowerPreset("default"), kBodyWeightN);
  for (double v : {0.0, 5.0, 20.0}) {
    EXPECT_NEAR(model.PowerAtThrust(v, kBodyWeightN), model.Power(v), 1e-9);
  }
  // Twice the thrust costs more induced power: P_i scales as T^(3/2).
  EXPECT_GT(model.PowerAtThrust(0.0, 2.0 * kBodyWeightN), model.Power(0.0) + model.induced_power_w());
}

TEST(RotorPowerModel, RejectsInconsistentDerivedParameters) {
  RotorPowerParams p = RotorPowerPreset("default");
  p.rotor_radius_m = 0.5;  // A = 0.503 no longer equals pi R^2
  try {
    const RotorPowerModel model(p, kBodyWeightN);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rotor_disc_area_m2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pi R^2"), std::string::npos) << e.what();
  }
}

TEST(RotorPowerModel, UnknownPresetNamesTheAllowedOnes) {
  try {
    RotorPowerPreset("fast");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("paper-printed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsim::vehicles
