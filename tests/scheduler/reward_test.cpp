// Both rewards of docs/scheduler.md section 4 on hand cases, including the no-data case and
// sigma_0.
#include "uavsim/scheduler/reward.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "scheduler_fixtures.h"

namespace uavsim::scheduler {
namespace {

// Two towers, three UAVs of 1000 J capacity (the last dead); the prediction is given directly.
State ThreeUavState() {
  State s = testing::PaperConstants();
  for (int i = 0; i < 2; ++i) s.towers.push_back(testing::PaperTower(i, {0, 0, 30}, 1, 0.0));
  for (int j = 0; j < 3; ++j) {
    UavSnapshot u = testing::PaperUav(j, {0, 0, 100}, {0, 0, 100}, 500, 0.0);
    u.capacity_j = 1000;
    s.uavs.push_back(u);
  }
  s.uavs[2].alive = false;
  return s;
}

Prediction Predicted(std::vector<double> towers, std::vector<double> buffers) {
  Prediction p;
  p.energy_j = {500, 1000, 0};
  p.tower_frames = std::move(towers);
  p.buffer_frames = std::move(buffers);
  return p;  // where the UAVs end (xyz) is not part of the reward
}

// Hand arithmetic on short decimals: equal up to a few ulp.
constexpr double kTol = 1e-14;

TEST(JainIndex, EqualIsOneConcentratedIsOneOverN) {
  EXPECT_DOUBLE_EQ(JainIndex(std::vector<double>{3, 3, 3, 3}), 1.0);
  EXPECT_DOUBLE_EQ(JainIndex(std::vector<double>{5, 0, 0, 0}), 0.25);
  EXPECT_DOUBLE_EQ(JainIndex(std::vector<double>{0, 0}), 1.0);  // no data: 1 by definition
}

TEST(JainIndex, IsOneOverOnePlusTheSquaredCoefficientOfVariationWithThePopulationVariance) {
  // (1, 2, 3, 4): 10^2 / (4 x 30) = 5/6 = 1 / (1 + 1.25 / 6.25), the population variance 1.25
  // about the mean 2.5. With the sample variance 5/3 it would be 6.25 / (6.25 + 5/3) = 15/19.
  EXPECT_DOUBLE_EQ(JainIndex(std::vector<double>{1, 2, 3, 4}), 5.0 / 6.0);
  // Two towers, (10, 30): 40^2 / (2 x 1000) = 0.8 (sample variance: 400 / 600 = 2/3).
  EXPECT_DOUBLE_EQ(JainIndex(std::vector<double>{10, 30}), 0.8);
}

TEST(Reward, NormalizedHandCase) {
  // d' = (10, 30), b' = (0, 10, 0): S = 40, T = 50, J = 40^2 / (2 (100 + 900)) = 0.8,
  // R_data = 0.8 x 40 / 50 = 0.64. R_power = (0.5 + 1 + 0) / 3 = 0.5 (the dead UAV counts 0).
  const RewardTerms r =
      Reward(ThreeUavState(), Predicted({10, 30}, {0, 10, 0}), 0.5, RewardKind::kNormalized);
  EXPECT_NEAR(r.r_data, 0.64, kTol);
  EXPECT_NEAR(r.r_power, 0.5, kTol);
  EXPECT_NEAR(r.reward, 0.5 * 0.64 + 0.5 * 0.5, kTol);
}

TEST(Reward, NormalizedWithoutDataIsZeroData) {
  // No frames anywhere: J = 1 and the ratio 0, so R_data = 0 and R = (1 - eps) R_power.
  const RewardTerms none =
      Reward(ThreeUavState(), Predicted({0, 0}, {0, 0, 0}), 0.25, RewardKind::kNormalized);
  EXPECT_EQ(none.r_data, 0.0);
  EXPECT_NEAR(none.reward, 0.75 * 0.5, kTol);
  // Frames only on the UAVs: the towers' share is still 0.
  const RewardTerms stored =
      Reward(ThreeUavState(), Predicted({0, 0}, {12, 0, 0}), 0.25, RewardKind::kNormalized);
  EXPECT_EQ(stored.r_data, 0.0);
}

TEST(Reward, PaperHandCase) {
  // sigma(10, 30) = 10 (population), R_data = 40 / (10 + 1) = 40 / 11; R_power = 0.5 + 1 + 0.
  const RewardTerms r =
      Reward(ThreeUavState(), Predicted({10, 30}, {0, 10, 0}), 0.25, RewardKind::kPaper);
  EXPECT_NEAR(r.r_data, 40.0 / 11.0, kTol);
  EXPECT_NEAR(r.r_power, 1.5, kTol);
  EXPECT_NEAR(r.reward, 0.25 * 40.0 / 11.0 + 0.75 * 1.5, kTol);
}

TEST(Reward, PaperEqualTowersDivideBySigmaZero) {
  // sigma = 0: the printed form would divide by zero; with sigma_0 = 1 frame R_data = 40 / 1.
  const RewardTerms r =
      Reward(ThreeUavState(), Predicted({20, 20}, {0, 0, 0}), 1.0, RewardKind::kPaper);
  EXPECT_DOUBLE_EQ(r.r_data, 40.0);
  EXPECT_DOUBLE_EQ(r.reward, 40.0);
}

TEST(Reward, RejectsEpsilonOutsideTheUnitInterval) {
  EXPECT_THROW(Reward(ThreeUavState(), Predicted({1, 1}, {0, 0, 0}), 1.5, RewardKind::kPaper),
               std::invalid_argument);
  EXPECT_THROW(Reward(ThreeUavState(), Predicted({1}, {0, 0, 0}), 0.5, RewardKind::kPaper),
               std::invalid_argument);  // the prediction is not of this state's size
}

TEST(RewardNames, NameEachRewardOnceAndReadBack) {
  EXPECT_EQ(RewardNames(), (std::vector<std::string>{"normalized", "paper"}));
  for (const std::string& name : RewardNames()) EXPECT_EQ(RewardName(RewardFromName(name)), name);
  try {
    RewardFromName("fair");
    ADD_FAILURE() << "no error for an unknown reward";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "reward 'fair' is not allowed; allowed: normalized, paper");
  }
}

}  // namespace
}  // namespace uavsim::scheduler
