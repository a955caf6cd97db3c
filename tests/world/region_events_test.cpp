// Region events: seeded i.i.d. initial states and the Markov chain between epochs.
#include "uavsim/world/region_events.h"

#include <cmath>

#include <gtest/gtest.h>

#include "uavsim/world/grid_map.h"

namespace uavsim::world {
namespace {

RegionEventSpec Spec() {
  RegionEventSpec s;
  s.initial = {0.6, 0.25, 0.15};
  s.transition = {{{0.85, 0.10, 0.05}, {0.40, 0.45, 0.15}, {0.30, 0.20, 0.50}}};
  return s;
}

std::array<int, 3> Counts(const std::vector<RegionState>& states) {
  std::array<int, 3> n{};
  for (RegionState s : states) ++n[static_cast<int>(s)];
  return n;
}

TEST(RegionEvents, InitialStatesFollowTheInitialDistribution) {
  constexpr int kRegions = 40000;
  const RegionEvents events(Spec(), kRegions, 11);
  const std::array<int, 3> n = Counts(events.states());
  for (int s = 0; s < 3; ++s) {
    const double p = Spec().initial[s];
    const double sigma = std::sqrt(kRegions * p * (1 - p));
    // Binomial counts: 5 sigma is exceeded by chance about once in 1.7 million runs.
    EXPECT_NEAR(n[s], kRegions * p, 5 * sigma) << RegionStateName(static_cast<RegionState>(s));
  }
}

TEST(RegionEvents, OneEpochMovesEachRegionByItsRowOfTheChain) {
  constexpr int kRegions = 40000;
  RegionEvents events(Spec(), kRegions, 12);
  const std::vector<RegionState> before = events.states();
  events.Advance();
  // Transition counts from each state, against its own row: the rows differ by far more than
  // 5 sigma, so a region moved by another state's row (or by a column) fails.
  std::array<std::array<int, 3>, 3> moved{};
  std::array<int, 3> from{};
  for (int r = 0; r < kRegions; ++r) {
    const int s = static_cast<int>(before[r]);
    ++from[s];
    ++moved[s][static_cast<int>(events.state(r))];
  }
  for (int f = 0; f < 3; ++f) {
    // 24,000, 10,000 and 6,000 expected.
    ASSERT_GT(from[f], 5000) << RegionStateName(static_cast<RegionState>(f));
    for (int s = 0; s < 3; ++s) {
      const double p = Spec().transition[f][s];
      const double sigma = std::sqrt(from[f] * p * (1 - p));
      EXPECT_NEAR(moved[f][s], from[f] * p, 5 * sigma) << "from " << f << " to " << s;  // as above
    }
  }
}

TEST(RegionEvents, SameSeedSameHistoryOtherSeedAnother) {
  RegionEvents a(Spec(), 100, 3), b(Spec(), 100, 3), c(Spec(), 100, 4);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(a.states(), b.states());
    a.Advance();
    b.Advance();
    c.Advance();
  }
  EXPECT_NE(a.states(), c.states());  // 100 regions agreeing by chance: probability ~1e-20
}

TEST(RegionEvents, ForecastIsThePowerOfTheChain) {
  const RegionEvents events(Spec(), 50, 5);
  // One region in each state: a step ahead the forecast is that state's row of the chain.
  for (int now = 0; now < 3; ++now) {
    int region = 0;
    while (region < 50 && static_cast<int>(events.state(region)) != now) ++region;
    ASSERT_LT(region, 50) << "no region in state " << now;
    const StateDistribution zero = events.Forecast(region, 0);
    const StateDistribution one = events.Forecast(region, 1);
    for (int s = 0; s < 3; ++s) {
      EXPECT_EQ(zero[s], s == now ? 1.0 : 0.0);
      EXPECT_EQ(one[s], Spec().transition[now][s]);  // 1 x p + 0 x q: exact
    }
    if (now != static_cast<int>(RegionState::kFire)) continue;
    // Two steps from fire, (0.3, 0.2, 0.5) P by hand: 0.255 + 0.08 + 0.15 = 0.485, 0.03 + 0.09 +
    // 0.1 = 0.22, 0.015 + 0.03 + 0.25 = 0.295.
    const StateDistribution two = events.Forecast(region, 2);
    EXPECT_NEAR(two[0], 0.485, 1e-15);
    EXPECT_NEAR(two[1], 0.22, 1e-15);
    EXPECT_NEAR(two[2], 0.295, 1e-15);
  }
  // Far ahead the forecast forgets the present: pi = pi P solved by hand is (98, 24, 17) / 139
  // (smoke: 0.55 pi_1 = 0.1 pi_0 + 0.2 pi_2; fire: 0.5 pi_2 = 0.05 pi_0 + 0.15 pi_1). P's other
  // eigenvalues, 0.51 and 0.29, leave no trace of the start after 200 steps.
  const StateDistribution far = events.Forecast(0, 200);
  EXPECT_NEAR(far[0], 98.0 / 139.0, 1e-12);
  EXPECT_NEAR(far[1], 24.0 / 139.0, 1e-12);
  EXPECT_NEAR(far[2], 17.0 / 139.0, 1e-12);
}

TEST(GridMap, RegionsAreRowMajorAndEdgesBelongToTheLastRow) {
  const GridMap map{1250.0, 10};
  EXPECT_EQ(map.RegionAt({0.0, 0.0}), 0);
  EXPECT_EQ(map.RegionAt({130.0, 0.0}), 1);
  EXPECT_EQ(map.RegionAt({0.0, 130.0}), 10);
  EXPECT_EQ(map.RegionAt({1250.0, 1250.0}), 99);
  EXPECT_EQ(map.RegionAt({-1.0, 5.0}), -1);
  EXPECT_EQ(map.RegionCentre(11), Eigen::Vector2d(187.5, 187.5));
}

}  // namespace
}  // namespace uavsim::world
