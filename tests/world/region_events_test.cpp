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
  // Transition counts from the fire state, against its row.
  std::array<int, 3> from_fire{};
  int fires = 0;
  for (int r = 0; r < kRegions; ++r) {
    if (before[r] != RegionState::kFire) continue;
    ++fires;
    ++from_fire[static_cast<int>(events.state(r))];
  }
  ASSERT_GT(fires, 5000);
  for (int s = 0; s < 3; ++s) {
    const double p = Spec().transition[2][s];
    EXPECT_NEAR(from_fire[s], fires * p, 5 * std::sqrt(fires * p * (1 - p)));  // as above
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
  const RegionEvents events(Spec(), 1, 5);
  const int now = static_cast<int>(events.state(0));
  const StateDistribution one = events.Forecast(0, 1);
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(one[s], Spec().transition[now][s], 1e-15);
  // Far ahead the forecast forgets the present: it converges to the stationary distribution pi,
  // which satisfies pi = pi P.
  const StateDistribution far = events.Forecast(0, 200);
  for (int to = 0; to < 3; ++to) {
    double next = 0;
    for (int from = 0; from < 3; ++from) next += far[from] * Spec().transition[from][to];
    EXPECT_NEAR(next, far[to], 1e-12);
  }
  EXPECT_NEAR(far[0] + far[1] + far[2], 1.0, 1e-12);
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
