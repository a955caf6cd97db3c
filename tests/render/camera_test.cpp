// Camera geometry against closed forms: where a nadir or tilted camera looks, and where a world
// point lands in the image.
#include "uavsim/render/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace uavsim::render {
namespace {

constexpr double kPi = std::numbers::pi;
// Pure double arithmetic on both sides: agreement to 1e-9 pixels or metres.
constexpr double kExact = 1e-9;

Eigen::Quaterniond Yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

TEST(Camera, NadirLooksStraightDownWithTheHeadingUpTheImage) {
  const CameraPose pose = GimbalCameraPose({10, 20, 100}, Yaw(0.3), -kPi / 2);
  EXPECT_LT((pose.q_WC * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), kExact);
  // Image up (-y_C) is the heading.
  EXPECT_LT(
      (pose.q_WC * -Eigen::Vector3d::UnitY() - Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0))
          .norm(),
      kExact);
}

TEST(Camera, AYawedGimbalLooksToTheLeftOfTheHeading) {
  // Heading east, gimbal level and turned a quarter to the left: it looks north, image right east.
  const CameraPose left = GimbalCameraPose({0, 0, 50}, Yaw(0.0), 0.0, kPi / 2);
  EXPECT_LT((left.q_WC * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 1, 0)).norm(), kExact);
  EXPECT_LT((left.q_WC * Eigen::Vector3d::UnitX() - Eigen::Vector3d(1, 0, 0)).norm(), kExact);
  // Turned a quarter to the right of a heading north: east.
  const CameraPose right = GimbalCameraPose({0, 0, 50}, Yaw(kPi / 2), 0.0, -kPi / 2);
  EXPECT_LT((right.q_WC * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(1, 0, 0)).norm(), kExact);
}

TEST(Camera, GimbalIgnoresRollAndPitchOfTheBody) {
  const Eigen::Quaterniond tilted =
      Yaw(1.0) * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitX()));
  const CameraPose a = GimbalCameraPose({0, 0, 50}, tilted, -0.6);
  const CameraPose b = GimbalCameraPose({0, 0, 50}, Yaw(1.0), -0.6);
  EXPECT_LT(a.q_WC.angularDistance(b.q_WC), 1e-9);
}

TEST(Camera, PointBelowANadirCameraIsTheImageCentre) {
  const CameraSpec spec;
  const CameraPose pose = GimbalCameraPose({300, 400, 100}, Yaw(0.7), spec.gimbal_pitch_rad);
  const auto px = ProjectToPixel(spec, pose, {300, 400, 0});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 112.0, kExact);
  EXPECT_NEAR(px->y(), 112.0, kExact);
}

TEST(Camera, PointAtHalfTheFieldOfViewIsOnTheImageEdge) {
  const CameraSpec spec;  // 84 deg vertical, square: the same horizontally
  const CameraPose pose = GimbalCameraPose({0, 0, 100}, Yaw(0.0), spec.gimbal_pitch_rad);
  const double r = 100.0 * std::tan(0.5 * spec.vertical_fov_rad);
  // Heading east: east is the top edge, north the left edge (image right is south).
  const auto top = ProjectToPixel(spec, pose, {r, 0, 0});
  const auto left = ProjectToPixel(spec, pose, {0, r, 0});
  ASSERT_TRUE(top && left);
  EXPECT_NEAR(top->x(), 112.0, 1e-6);
  EXPECT_NEAR(top->y(), 0.0, 1e-6);
  EXPECT_NEAR(left->x(), 0.0, 1e-6);
  EXPECT_NEAR(left->y(), 112.0, 1e-6);
}

TEST(Camera, PointsBehindOrBeyondTheClipPlanesDoNotProject) {
  const CameraSpec spec;
  const CameraPose pose = GimbalCameraPose({0, 0, 100}, Yaw(0.0), spec.gimbal_pitch_rad);
  EXPECT_FALSE(ProjectToPixel(spec, pose, {0, 0, 200}).has_value());
  EXPECT_FALSE(ProjectToPixel(spec, pose, {0, 0, 100 - spec.far_m - 1}).has_value());
}

TEST(Camera, LookAtAimsTheOpticalAxisAtTheTarget) {
  const CameraSpec spec{640, 360};
  const CameraPose pose = LookAtCameraPose({-100, -50, 80}, {200, 300, 0});
  const auto px = ProjectToPixel(spec, pose, {200, 300, 0});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 320.0, 1e-6);
  EXPECT_NEAR(px->y(), 180.0, 1e-6);
  // Image up points to the sky side.
  EXPECT_GT((pose.q_WC * -Eigen::Vector3d::UnitY()).z(), 0.0);
}

}  // namespace
}  // namespace uavsim::render
