// The exact solver against enumeration, the top-k search, and the large-fleet heuristic's gap.
#include "uavsim/scheduler/solvers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "scheduler_fixtures.h"

namespace uavsim::scheduler {
namespace {

// The exact solver may call a matching within 1e-14 of the optimum optimal (its pruning slack),
// and both sides sum the same terms in other orders (about 1e-16 relative): 1e-12 relative is
// well above both and far below any real difference between matchings.
constexpr double kRelTol = 1e-12;

double Tolerance(double reward) {
  return kRelTol * std::max(1.0, std::abs(reward));
}

// The matching is feasible and its reward terms are Reward(Predict(matching)).
void ExpectConsistent(const State& s, const Decision& d, double epsilon, RewardKind kind) {
  ASSERT_NO_THROW(CheckMatching(s, d.matching));
  const RewardTerms r = Reward(s, Predict(s, d.matching), epsilon, kind);
  EXPECT_EQ(d.reward, r.reward);
  EXPECT_EQ(d.r_data, r.r_data);
  EXPECT_EQ(d.r_power, r.r_power);
  EXPECT_TRUE(
      std::is_sorted(d.matching.begin(), d.matching.end(),
                     [](const Assignment& a, const Assignment& b) { return a.uav < b.uav; }));
}

TEST(SolveExact, MatchesBruteForceOnRandomSmallStates) {
  // 240 states up to 7 UAVs x 4 towers of 1-2 panels, each solved with both rewards and an
  // epsilon cycling through 0, 0.5, 1 and a random one: 480 comparisons.
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int nontrivial = 0;
  double matchings = 0.0;
  for (int k = 0; k < 240; ++k) {
    const State s = testing::RandomSmallState(rng, 7, 4);
    matchings += CountFeasibleMatchings(s);
    const double epsilon = k % 4 == 0 ? 0.0 : k % 4 == 1 ? 0.5 : k % 4 == 2 ? 1.0 : unit(rng);
    for (RewardKind kind : {RewardKind::kNormalized, RewardKind::kPaper}) {
      SCOPED_TRACE("state " + std::to_string(k) + ", epsilon " + std::to_string(epsilon) +
                   (kind == RewardKind::kPaper ? ", paper" : ", normalized"));
      const Decision brute = SolveBruteForce(s, epsilon, kind);
      const Decision exact = SolveExact(s, epsilon, kind);
      EXPECT_NEAR(exact.reward, brute.reward, Tolerance(brute.reward));
      ExpectConsistent(s, exact, epsilon, kind);
      ExpectConsistent(s, brute, epsilon, kind);
      nontrivial += brute.matching.size() >= 2;
    }
  }
  // The states must exercise the search, not just empty or single matchings: about 110,000
  // matchings in all (up to 26,000 in one state), optima of two or more assignments in most.
  EXPECT_GT(nontrivial, 200);
  EXPECT_GT(matchings, 100'000);
}

TEST(SolveExact, MatchesBruteForceAtThePaperSize) {
  // Paper-like 10 x 5 states, 63,591 matchings each: later epochs of the paper's fleet with
  // partly drained batteries, stored frames and towers holding data.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 4; ++k) {
    State s = testing::PaperEpochOneState(k);
    for (UavSnapshot& u : s.uavs) {
      u.energy_j = u.capacity_j * (0.2 + 0.8 * unit(rng));
      u.buffer_frames = std::floor(60 * unit(rng));
    }
    for (TowerSnapshot& t : s.towers) t.data_frames = std::floor(300 * unit(rng));
    for (RewardKind kind : {RewardKind::kNormalized, RewardKind::kPaper}) {
      const Decision brute = SolveBruteForce(s, 0.5, kind);
      const Decision exact = SolveExact(s, 0.5, kind);
      EXPECT_NEAR(exact.reward, brute.reward, Tolerance(brute.reward));
    }
  }
}

TEST(SolveExact, NoCandidatesGivesTheEmptyMatching) {
  State s = testing::PaperEpochOneState(1);
  for (UavSnapshot& u : s.uavs) u.alive = false;
  const Decision d = SolveExact(s, 0.5, RewardKind::kNormalized);
  EXPECT_TRUE(d.matching.empty());
  EXPECT_EQ(d.r_power, 0.0);
}

TEST(SolveExact, RejectsBadInput) {
  State s = testing::PaperEpochOneState(1);
  EXPECT_THROW(SolveExact(s, 1.5, RewardKind::kNormalized), std::invalid_argument);
  s.uavs[3].energy_j = -1;
  EXPECT_THROW(SolveExact(s, 0.5, RewardKind::kNormalized), StateError);
}

TEST(SolveTopMatchings, AreTheBestRewardsOfTheEnumeration) {
  std::mt19937_64 rng(99);
  for (int k = 0; k < 40; ++k) {
    const State s = testing::RandomSmallState(rng, 6, 3);
    const RewardKind kind = k % 2 == 0 ? RewardKind::kNormalized : RewardKind::kPaper;
    std::vector<double> all;
    ForEachFeasibleMatching(s, [&](const std::vector<Assignment>& matching) {
      all.push_back(Reward(s, Predict(s, matching), 0.5, kind).reward);
    });
    std::sort(all.begin(), all.end(), std::greater<>());
    const std::vector<Decision> top = SolveTopMatchings(s, 0.5, kind, 5);
    ASSERT_EQ(top.size(), std::min<std::size_t>(5, all.size()));
    for (std::size_t m = 0; m < top.size(); ++m) {
      EXPECT_NEAR(top[m].reward, all[m], Tolerance(all[m])) << "state " << k << ", rank " << m;
      ExpectConsistent(s, top[m], 0.5, kind);
    }
  }
}

TEST(SolveLargeFleet, WithinOnePercentOfTheOptimumWithTheNormalizedReward) {
  // Random 14 UAVs x 7 towers x 1-2 panels states (exact takes milliseconds there); the
  // benchmark measures the gap at 20 x 10. The paper reward is only checked not to beat the
  // optimum: its sigma_0 = 1 frame rewards an exact balance of the towers so sharply that the
  // local search misses such needles (worst gap 22 % on these states; docs/scheduler.md).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    State s = testing::PaperConstants();
    for (int i = 0; i < 7; ++i) {
      s.towers.push_back(testing::PaperTower(i, {1565 * unit(rng), 1565 * unit(rng), 30.1},
                                             1 + static_cast<int>(rng() % 2),
                                             std::floor(300 * unit(rng))));
    }
    for (int j = 0; j < 14; ++j) {
      const Eigen::Vector3d xyz(1565 * unit(rng), 1565 * unit(rng), 100);
      s.uavs.push_back(testing::PaperUav(j, xyz, xyz + Eigen::Vector3d(400, -300, 0) * unit(rng),
                                         367'697 * (0.3 + 0.7 * unit(rng)),
                                         std::floor(61 * unit(rng))));
    }
    for (RewardKind kind : {RewardKind::kNormalized, RewardKind::kPaper}) {
      const Decision exact = SolveExact(s, 0.5, kind);
      const Decision large = SolveLargeFleet(s, 0.5, kind);
      ExpectConsistent(s, large, 0.5, kind);
      EXPECT_LE(large.reward, exact.reward + Tolerance(exact.reward));
      if (kind == RewardKind::kNormalized) {
        worst = std::max(worst, (exact.reward - large.reward) / exact.reward);
      }
    }
  }
  EXPECT_LE(worst, 0.01);
  RecordProperty("worst_gap", std::to_string(worst));
}

TEST(SolveLargeFleet, ThousandUavsHundredTowersGiveAFeasibleMatching) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  State s = testing::PaperConstants();
  for (int i = 0; i < 100; ++i) {
    s.towers.push_back(testing::PaperTower(i, {5590 * unit(rng), 5590 * unit(rng), 30.1},
                                           1 + static_cast<int>(rng() % 2), 0.0));
  }
  int panels = 0;
  for (const TowerSnapshot& t : s.towers) panels += t.panels;
  for (int j = 0; j < 1000; ++j) {
    const Eigen::Vector3d xyz(5590 * unit(rng), 5590 * unit(rng), 100);
    s.uavs.push_back(testing::PaperUav(j, xyz, xyz, 367'697 * (0.3 + 0.7 * unit(rng)),
                                       std::floor(61 * unit(rng))));
  }
  const Decision d = SolveLargeFleet(s, 0.5, RewardKind::kNormalized);
  ExpectConsistent(s, d, 0.5, RewardKind::kNormalized);
  // Charging is worth far more than hovering here, so nearly every panel is used.
  EXPECT_GT(static_cast<int>(d.matching.size()), panels * 9 / 10);
}

}  // namespace
}  // namespace uavsim::scheduler
