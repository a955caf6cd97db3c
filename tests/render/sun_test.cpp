// The sun by the hour: where it stands and how bright and warm its light is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "uavsim/render/scene.h"

namespace uavsim::render {
namespace {

constexpr double kPi = std::numbers::pi;

// Closed forms evaluated in double: 1e-12 leaves room for a few roundings only.
TEST(Sun, RisesInTheEastCulminatesInTheSouthSetsInTheWest) {
  EXPECT_NEAR(SunAt(12.0).elevation_rad, 65.0 * kPi / 180, 1e-12);
  EXPECT_LT(SunAt(12.0).direction_W.y(), 0.0);  // south
  EXPECT_NEAR(SunAt(12.0).direction_W.x(), 0.0, 1e-12);
  EXPECT_GT(SunAt(8.0).direction_W.x(), 0.0);   // morning: east
  EXPECT_LT(SunAt(16.0).direction_W.x(), 0.0);  // afternoon: west
  EXPECT_LT(SunAt(0.0).elevation_rad, 0.0);
}

TEST(Sun, NightIsDarkAndLowSunIsWarm) {
  const SunLight noon = SunAt(12.0), dusk = SunAt(17.5), night = SunAt(23.0);
  EXPECT_FLOAT_EQ(noon.daylight, 1.0f);
  EXPECT_FLOAT_EQ(night.daylight, 0.0f);
  // Moonlight is set at a seventh of the noon sun: dark, yet a night frame is not black. A
  // hundredth either way: the key light's ratio is 0.138, the ambient's 0.148.
  EXPECT_NEAR(night.colour.sum() / noon.colour.sum(), 1.0f / 7, 0.01f);
  EXPECT_NEAR(night.ambient.sum() / noon.ambient.sum(), 1.0f / 7, 0.01f);
  // Warm: blue falls off against red near the horizon.
  EXPECT_LT(dusk.colour.z() / dusk.colour.x(), noon.colour.z() / noon.colour.x());
  EXPECT_NEAR(SunAt(36.0).elevation_rad, SunAt(12.0).elevation_rad, 1e-12);  // wraps at 24 h
}

TEST(Sun, LightOnTheGroundChangesContinuouslyThroughTwilight) {
  // What lights level ground: sky light plus the key light on it.
  const auto on_ground = [](double hour) {
    const SunLight s = SunAt(hour);
    return Eigen::Vector3f(s.ambient +
                           s.colour * static_cast<float>(std::max(s.direction_W.z(), 0.0)));
  };
  const float noon = on_ground(12.0).norm();
  // Night to day across the window: 04:00 has the moon's light, 08:00 most of the sun's.
  EXPECT_LT(on_ground(4.0).norm(), 0.2f * noon);
  EXPECT_GT(on_ground(8.0).norm(), 0.5f * noon);
  for (double h = 4.0; h < 8.0; h += 0.01) {
    // 36 s of the day changes it by under 2% of noon's (its steepest change, at sunrise, is
    // about 1% per step).
    EXPECT_LT((on_ground(h) - on_ground(h + 0.01)).norm(), 0.02f * noon) << h;
  }
}

}  // namespace
}  // namespace uavsim::render
