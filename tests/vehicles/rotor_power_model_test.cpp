// The rotary-wing power model against the formula written out by hand and against the numbers
// docs/model.md states for each preset.
#include "uavsim/vehicles/rotor_power_model.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "support/hand_power.h"

namespace uavsim::vehicles {
namespace {

using testing::HandInducedVelocity;
using testing::HandPower;

constexpr double kBodyWeightN = 1.375 * 9.80665;  // W = m g of the simulated 1.375 kg body

struct PresetCase {
  const char* preset;
  double weight_n;
  double v0;
  double hover_w;   // docs/model.md's presets table, two decimals
  double cruise_w;  // at 20 m/s, two decimals
};

class PresetTest : public ::testing::TestWithParam<PresetCase> {};

TEST_P(PresetTest, MatchesTheFormulaAndTheDocumentedNumbers) {
  const PresetCase& c = GetParam();
  const RotorPowerModel model(RotorPowerPreset(c.preset), kBodyWeightN);
  const double v0 = c.v0 > 0 ? c.v0 : HandInducedVelocity(c.weight_n);
  // 1e-12 relative: the two evaluations differ only by rounding order (~1e-15), and a constant
  // wrong in any of its digits shows.
  EXPECT_NEAR(model.Power(0.0), HandPower(0.0, c.weight_n, v0), 1e-12 * c.hover_w);
  EXPECT_NEAR(model.Power(20.0), HandPower(20.0, c.weight_n, v0), 1e-12 * c.cruise_w);
  // docs/model.md prints two decimals: half a unit in the last place.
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
  // v_0 = sqrt(W / (2 rho A)) = 3.308 m/s (docs/model.md).
  EXPECT_NEAR(model.induced_velocity_mps(), HandInducedVelocity(kBodyWeightN), 1e-12);
  EXPECT_NEAR(model.induced_velocity_mps(), 3.308, 0.0005);
}

TEST(RotorPowerModel, MinimumPowerSpeedOfDefaultIs833) {
  const RotorPowerModel model(RotorPowerPreset("default"), kBodyWeightN);
  const double v_star = model.MinimumPowerSpeed();
  EXPECT_NEAR(v_star, 8.333, 0.0005);  // docs/model.md gives three decimals
  // It is a minimum: a step either side costs more.
  EXPECT_LT(model.Power(v_star), model.Power(v_star - 0.05));
  EXPECT_LT(model.Power(v_star), model.Power(v_star + 0.05));
}

TEST(RotorPowerModel, ThrustCoupledEqualsPlainModelAtWeight) {
  const RotorPowerModel model(RotorPowerPreset("default"), kBodyWeightN);
  for (double v : {0.0, 5.0, 20.0}) {
    EXPECT_NEAR(model.PowerAtThrust(v, kBodyWeightN), model.Power(v), 1e-9);
  }
}

TEST(RotorPowerModel, ThrustCoupledInducedPowerGrowsAsThrustToTheThreeHalves) {
  const RotorPowerModel model(RotorPowerPreset("default"), kBodyWeightN);
  // docs/model.md: P_o = 79.856 W and P_i = 49.064 W at W = m g. In hover only the induced term
  // sees the thrust, so P(0, T) = P_o + P_i (T/W)^(3/2): 79.856 + 49.064 x 2^1.5 = 218.63 W at 2 W.
  // Half a unit in the last printed place of each term, scaled by 2^1.5.
  EXPECT_NEAR(model.PowerAtThrust(0.0, 2.0 * kBodyWeightN), 79.856 + 49.064 * std::pow(2.0, 1.5),
              0.0005 * (1.0 + std::pow(2.0, 1.5)));
  // In forward flight v_0 follows sqrt(T) (the derived rule): the paper's equation written out by
  // hand with W replaced by T, for thrusts a manoeuvre asks for and beyond.
  for (double ratio : {0.5, 0.9, 1.15, 1.5, 2.0}) {
    const double t = ratio * kBodyWeightN;
    for (double v : {0.0, 5.0, 20.0}) {
      const double hand = HandPower(v, t, HandInducedVelocity(t));
      EXPECT_NEAR(model.PowerAtThrust(v, t), hand, 1e-9 * hand) << "T = " << ratio << " W, V = " << v;
    }
  }
  // docs/model.md: at 20 m/s, T = 14.01 N costs 169.21 W instead of 168.56 W.
  EXPECT_NEAR(model.PowerAtThrust(20.0, 14.01), 169.21, 0.005);
}

TEST(RotorPowerModel, ThrustCoupledKeepsAPrintedInducedVelocity) {
  const RotorPowerModel model(RotorPowerPreset("paper-printed"), kBodyWeightN);
  for (double ratio : {0.8, 1.3}) {
    const double t = ratio * kBodyWeightN;
    const double hand = HandPower(20.0, t, 4.03);  // v_0 stays at the printed 4.03 m/s
    EXPECT_NEAR(model.PowerAtThrust(20.0, t), hand, 1e-9 * hand) << "T = " << ratio << " W";
  }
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
