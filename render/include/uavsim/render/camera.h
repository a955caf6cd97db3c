// Cameras: intrinsics (CameraSpec), pose (CameraPose) and the matrices the renderer draws with.
// Frames: world W is x east, y north, z up [m]; camera C is x right, y down, z along the optical
// axis (the computer-vision convention), so a point with z_C > 0 is in front of the camera.
// Pixel coordinates: u right, v down, from the top-left corner of the image; pixel (i, j) covers
// [i, i + 1) x [j, j + 1) and its centre is (i + 0.5, j + 0.5).
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>
#include <optional>

#include "uavsim/sensors/camera.h"

namespace uavsim::render {

/// Intrinsics and mounting of a camera; constant through a run.
struct CameraSpec {
  int width = 224;                                          ///< [pixels]
  int height = 224;                                         ///< [pixels]
  double vertical_fov_rad = 84.0 * std::numbers::pi / 180;  ///< Phantom 4 Pro's 84 deg
  double near_m = 0.5;    ///< near clip plane; clears the UAV's own airframe
  double far_m = 4000.0;  ///< far clip plane; a 1250 m map seen across its diagonal
  /// Gimbal pitch from the horizontal, negative down: -pi/2 is nadir.
  double gimbal_pitch_rad = -std::numbers::pi / 2;
  /// Gimbal yaw from the body's heading, positive to the left.
  double gimbal_yaw_rad = 0.0;
  /// Smoke's level of detail: a plume's puffs closer together than this on screen [pixels] are
  /// drawn in runs, each as one puff. 2 merges none in a dataset frame from survey altitude.
  double smoke_merge_px = 2.0;
  /// The ground's level of detail: its macro texture (shades varying over tens of metres) is
  /// sampled every 16 m, or when true every 31 m from coarser mipmap levels, for a quarter of the
  /// ground's triangles. For views from a kilometre off, such as the video's overview.
  bool coarse_ground = false;

  double aspect() const { return static_cast<double>(width) / height; }
  /// The focal length in pixels (square pixels: fx = fy).
  double focal_px() const { return 0.5 * height / std::tan(0.5 * vertical_fov_rad); }
};

/// Where a camera is and how it is turned: p_WC, and q_WC taking C vectors to W.
struct CameraPose {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();
};

/// What `camera` films with: its resolution, field of view and gimbal, the rest as CameraSpec's
/// defaults.
CameraSpec SpecOf(const sensors::Camera& camera);

/// A stabilised gimbal camera at the UAV's body origin: it follows the body's heading (the
/// horizontal direction of its x axis) turned by `gimbal_yaw_rad` (positive to the left), ignores
/// the body's roll and pitch, and tilts by `gimbal_pitch_rad`. At nadir the top of the image
/// points along the heading so turned.
CameraPose GimbalCameraPose(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                            double gimbal_pitch_rad, double gimbal_yaw_rad = 0.0);

/// A camera at `eye_W` looking at `target_W`, the top of the image towards `up_W` (overview
/// cameras). `up_W` must not be parallel to the line of sight.
CameraPose LookAtCameraPose(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                            const Eigen::Vector3d& up_W = Eigen::Vector3d::UnitZ());

/// OpenGL view matrix: world to GL eye coordinates (x right, y up, looking down -z).
Eigen::Matrix4d ViewMatrix(const CameraPose& pose);
/// OpenGL perspective projection for the spec's vertical FoV, aspect and clip planes.
Eigen::Matrix4d ProjectionMatrix(const CameraSpec& spec);

/// Pixel coordinates of world point `p_W` as the renderer draws it (same matrices), or nullopt
/// when the point is behind the camera or outside the near/far range. Points outside the image
/// give coordinates outside [0, width] x [0, height].
std::optional<Eigen::Vector2d> ProjectToPixel(const CameraSpec& spec, const CameraPose& pose,
                                              const Eigen::Vector3d& p_W);

}  // namespace uavsim::render
