// The separation rule on pairs whose conflict is known in closed form.
#include "uavsim/engine/separation.h"

#include <gtest/gtest.h>

namespace uavsim::engine {
namespace {

SeparationInput Flying(Eigen::Vector3d p, Eigen::Vector3d v, bool yields = true) {
  return {p, v, true, yields};
}

TEST(Separation, HeadOnPairSteersApartSymmetrically) {
  // 100 m apart closing at 40 m/s on one layer: closest approach in 2.5 s, miss distance 0.
  Separation sep;
  const auto& steer = sep.Steer({Flying({0, 0, 100}, {20, 0, 0}), Flying({100, 0, 100}, {-20, 0, 0})});
  EXPECT_EQ(sep.conflicts(), 1);
  // Perpendicular to the motion, opposite, equal: 1.5 * 5 m / 2.5 s = 3 m/s between them.
  EXPECT_NEAR(steer[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(steer[1].x(), 0.0, 1e-12);
  EXPECT_NEAR(steer[0].y(), -steer[1].y(), 1e-12);
  EXPECT_NEAR(std::abs(steer[0].y() - steer[1].y()), 3.0, 1e-9);
}

TEST(Separation, MissDistanceSetsTheDirectionAndSize) {
  // Crossing with a 2 m miss along +y at t = 2 s: steering along the miss, (5 - 2) * 1.5 / 2.
  Separation sep;
  const auto& steer = sep.Steer({Flying({0, 2, 100}, {10, 0, 0}), Flying({20, 0, 100}, {0, 0, 0})});
  ASSERT_EQ(sep.conflicts(), 1);
  EXPECT_NEAR(steer[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(steer[0].y(), 0.5 * 2.25, 1e-12);
  EXPECT_NEAR(steer[1].y(), -0.5 * 2.25, 1e-12);
}

TEST(Separation, NeighbouringLayersAndFarUavsAreLeftAlone) {
  Separation sep;
  // 2 m apart vertically (one layer spacing), on a collision course horizontally.
  const auto& layered = sep.Steer({Flying({0, 0, 100}, {20, 0, 0}), Flying({100, 0, 102}, {-20, 0, 0})});
  EXPECT_EQ(sep.conflicts(), 0);
  EXPECT_TRUE(layered[0].isZero() && layered[1].isZero());
  // Same layer, parallel 6 m apart: never within the 5 m radius.
  sep.Steer({Flying({0, 0, 100}, {20, 0, 0}), Flying({0, 6, 100}, {20, 0, 0})});
  EXPECT_EQ(sep.conflicts(), 0);
  // Head on but 400 m apart: the closest approach is 10 s away, beyond the 5 s horizon.
  sep.Steer({Flying({0, 0, 100}, {20, 0, 0}), Flying({400, 0, 100}, {-20, 0, 0})});
  EXPECT_EQ(sep.conflicts(), 0);
}

TEST(Separation, ADescentOntoAHoveringUavIsForeseenWithinTheHorizon) {
  Separation sep;
  // A UAV hovering 1 m beside the column of one descending at 5 m/s: within half a layer of its
  // height during [(h - 1) / 5, (h + 1) / 5] s, which starts inside the 5 s horizon for h = 20 m,
  // beyond it for h = 40 m, and not at all once the descent has passed below.
  const SeparationInput hover = Flying({0, 0, 50}, {0, 0, 0});
  sep.Steer({hover, Flying({1, 0, 70}, {0, 0, -5}, false)});
  EXPECT_EQ(sep.conflicts(), 1);
  sep.Steer({hover, Flying({1, 0, 90}, {0, 0, -5}, false)});
  EXPECT_EQ(sep.conflicts(), 0);
  sep.Steer({hover, Flying({1, 0, 48}, {0, 0, -5}, false)});
  EXPECT_EQ(sep.conflicts(), 0);
  // The hovering one steers away from the column, at 1.5 * (5 - 1) m / 3.8 s.
  const auto& steer = sep.Steer({hover, Flying({1, 0, 70}, {0, 0, -5}, false)});
  EXPECT_NEAR(steer[0].x(), -1.5 * 4.0 / 3.8, 1e-12);
}

TEST(Separation, AUavThatKeepsItsCourseLeavesTheWholeManoeuvreToTheOther) {
  Separation sep;
  const auto& steer = sep.Steer({Flying({0, 2, 100}, {10, 0, 0}), Flying({20, 0, 100}, {0, 0, 0}, false)});
  EXPECT_TRUE(steer[1].isZero());
  EXPECT_NEAR(steer[0].y(), 2.25, 1e-12);
  sep.Steer({Flying({0, 2, 100}, {10, 0, 0}, false), Flying({20, 0, 100}, {0, 0, 0}, false)});
  EXPECT_EQ(sep.conflicts(), 0);  // neither can give way
}

TEST(Separation, FindsPairsAcrossCellBordersAndSkipsUavsOnTheGround) {
  // The cells are 255 m wide (50 m/s x 5 s + 5 m): a pair straddling the border at x = 255 m,
  // and a landed UAV right next to one of them.
  Separation sep;
  SeparationInput landed = Flying({254, 1, 100}, {0, 0, 0});
  landed.flying = false;
  const auto& steer = sep.Steer({Flying({254, 0, 100}, {0, 0, 0}), Flying({256, 0, 100}, {0, 0, 0}), landed});
  EXPECT_EQ(sep.conflicts(), 1);
  EXPECT_LT(steer[0].x(), 0.0);
  EXPECT_GT(steer[1].x(), 0.0);
  EXPECT_TRUE(steer[2].isZero());
}

TEST(Separation, SteeringIsCappedAtTheLargestAvoidanceSpeed) {
  // Eight UAVs stacked within a metre all push the first one the same way.
  Separation sep;
  std::vector<SeparationInput> uavs{Flying({0, 0, 100}, {0, 0, 0})};
  for (int k = 1; k <= 8; ++k) uavs.push_back(Flying({0.1 * k, 0, 100}, {0, 0, 0}));
  const auto& steer = sep.Steer(uavs);
  EXPECT_NEAR(steer[0].norm(), SeparationSpec{}.max_avoid_mps, 1e-12);
}

TEST(Separation, WatchedPairsAreResolvedWithTheirCurrentMotionBetweenSearches) {
  // Head on with a 7 m lateral offset: outside the 5 m radius, inside the watch radius of
  // 5 m + 50 m/s x 3 ticks / 48 Hz = 8.125 m, so the search keeps the pair.
  Separation sep;
  sep.Steer({Flying({0, 0, 100}, {20, 0, 0}), Flying({100, 7, 100}, {-20, 0, 0})});
  EXPECT_EQ(sep.conflicts(), 0);
  EXPECT_EQ(sep.watched(), 1);
  // One tick later the second UAV has drifted to a 2 m offset: the pair is resolved from its
  // motion now, exactly as a fresh search would.
  const std::vector<SeparationInput> now{Flying({0, 0, 100}, {20, 0, 0}), Flying({100, 2, 100}, {-20, 0, 0})};
  const std::vector<Eigen::Vector2d> between = sep.Steer(now);
  EXPECT_EQ(sep.conflicts(), 1);
  Separation fresh;
  const auto& expected = fresh.Steer(now);
  EXPECT_EQ(between[0], expected[0]);
  EXPECT_EQ(between[1], expected[1]);
}

TEST(Separation, APairOutsideTheWatchZoneWaitsForTheNextSearch) {
  // 20 m apart sideways and flying parallel: not watched. Teleported head on, the pair is seen
  // at the fifth call, the next search, and not before.
  Separation sep;
  sep.Steer({Flying({0, 0, 100}, {20, 0, 0}), Flying({0, 20, 100}, {20, 0, 0})});
  EXPECT_EQ(sep.watched(), 0);
  const std::vector<SeparationInput> head_on{Flying({0, 0, 100}, {20, 0, 0}), Flying({100, 0, 100}, {-20, 0, 0})};
  for (int call = 1; call < SeparationSpec{}.search_every; ++call) {
    EXPECT_TRUE(sep.Steer(head_on)[0].isZero()) << "call " << call;
  }
  EXPECT_FALSE(sep.Steer(head_on)[0].isZero());
  EXPECT_EQ(sep.conflicts(), 1);
}

}  // namespace
}  // namespace uavsim::engine
