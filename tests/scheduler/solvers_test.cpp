// The exact solver against enumeration, the top-k search, and the large-fleet heuristic's gap.
#include "uavsim/scheduler/solvers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <tuple>
#include <utility>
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

// Two one-panel towers and three UAVs, all at one point, so every leg is 0 m: a scheduled UAV
// charges the whole epoch, an idle one hovers it. u = 100 s, P_0 = P_v = 3 W (300 J an epoch),
// 4 W x 1 x 1 into the battery (400 J an epoch), capacity 1000 J, reserve 25 % (250 J). The towers
// hold 10 and 30 frames; UAV 0 carries 20 frames at 500 J, UAV 1 none at 800 J, UAV 2 none at
// 200 J, below the reserve.
State HandState() {
  State s = testing::PaperConstants();
  s.epoch_s = 100.0;
  s.reserve_fraction = 0.25;
  s.power.hover_w = s.power.cruise_w = 3.0;
  for (const auto& [id, frames] : {std::pair{0, 10.0}, std::pair{1, 30.0}}) {
    TowerSnapshot t = testing::PaperTower(id, {0, 0, 30}, 1, frames);
    t.tx_power_w = 4.0;
    t.eta_t = 1.0;
    s.towers.push_back(t);
  }
  for (const auto& [id, energy, buffer] :
       {std::tuple{0, 500.0, 20.0}, std::tuple{1, 800.0, 0.0}, std::tuple{2, 200.0, 0.0}}) {
    UavSnapshot u = testing::PaperUav(id, {0, 0, 30}, {0, 0, 30}, energy, buffer);
    u.capacity_j = 1000.0;
    u.eta_u = 1.0;
    s.uavs.push_back(u);
  }
  return s;
}

TEST(Solvers, FindTheHandOptimumOfBothRewards) {
  // Charged, UAV 0 ends at 900 J (idle: 200), UAV 1 at 1000 J (idle: 500); UAV 2 would gain the
  // most (0 -> 600 J) but arrives below the reserve, so it may not be matched: without the reserve
  // check every solver would give it tower 1 instead of UAV 1 (R_power 2.0 instead of 1.9).
  // Paper reward: UAV 0's frames at tower 0 balance the towers, d' = (30, 30), sigma 0, R_data =
  // 60 / (0 + 1) = 60; with UAV 1 at tower 1, R_power = 0.9 + 1.0 + 0 = 1.9, R = 0.5 (60 + 1.9) =
  // 30.95. The runner-up, UAV 0 alone, gives 0.5 (60 + 0.9 + 0.5) = 30.7; the empty matching 0.5
  // (40 / 11 + 0.7) = 2.17. Normalized: J = 1 and all 60 frames at the towers, R_data = 1,
  // R_power = 1.9 / 3, R = 0.5 + 0.95 / 3.
  const State s = HandState();
  const std::vector<Assignment> optimum = {{0, 0}, {1, 1}};
  for (RewardKind kind : {RewardKind::kPaper, RewardKind::kNormalized}) {
    const bool paper = kind == RewardKind::kPaper;
    const double r_data = paper ? 60.0 : 1.0;
    const double r_power = paper ? 1.9 : 1.9 / 3.0;
    const double reward = 0.5 * r_data + 0.5 * r_power;
    for (const Decision& d :
         {SolveExact(s, 0.5, kind), SolveBruteForce(s, 0.5, kind), SolveLargeFleet(s, 0.5, kind)}) {
      SCOPED_TRACE(paper ? "paper" : "normalized");
      EXPECT_EQ(d.matching, optimum);
      EXPECT_NEAR(d.r_data, r_data, Tolerance(r_data));
      EXPECT_NEAR(d.r_power, r_power, Tolerance(r_power));
      EXPECT_NEAR(d.reward, reward, Tolerance(reward));
    }
  }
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
  // benchmark measures the gap at 20 x 10. With the paper reward, sigma_0 = 1 frame rewards an
  // exact balance of the towers so sharply that the local search can miss such needles
  // (docs/scheduler.md section 7): on these 30 states it is within 1 % of the optimum on 27, and
  // 21.6 % short on the worst. The band below holds that with some room; an empty matching is
  // 35 % or more short on every state, so a heuristic that schedules nobody fails it.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  double worst_paper = 0.0;
  int paper_within_one_percent = 0;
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
      // Charging pays here (6 to 14 UAVs in every optimum), so the heuristic must charge too.
      ASSERT_FALSE(exact.matching.empty()) << "state " << k;
      EXPECT_FALSE(large.matching.empty()) << "state " << k;
      const double gap = (exact.reward - large.reward) / exact.reward;
      if (kind == RewardKind::kNormalized) {
        worst = std::max(worst, gap);
      } else {
        worst_paper = std::max(worst_paper, gap);
        paper_within_one_percent += gap <= 0.01;
      }
    }
  }
  EXPECT_LE(worst, 0.01);
  EXPECT_LE(worst_paper, 0.25);
  EXPECT_GE(paper_within_one_percent, 25);
  RecordProperty("worst_gap", std::to_string(worst));
  RecordProperty("worst_gap_paper", std::to_string(worst_paper));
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
  // Charging is worth far more than hovering here and every tower is within reach of many UAVs, so
  // a free panel would leave the local search an improving "add" move: every panel is used.
  EXPECT_EQ(static_cast<int>(d.matching.size()), panels);
}

}  // namespace
}  // namespace uavsim::scheduler
