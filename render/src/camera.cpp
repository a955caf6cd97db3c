#include "uavsim/render/camera.h"

#include <cmath>

namespace uavsim::render {
namespace {

/// The camera frame from its optical axis and image-right direction (both unit, orthogonal).
CameraPose PoseFromAxes(const Eigen::Vector3d& p_WC, const Eigen::Vector3d& forward_W,
                        const Eigen::Vector3d& right_W) {
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = right_W;
  R_WC.col(1) = forward_W.cross(right_W);  // image down: z x x = y in a right-handed frame
  R_WC.col(2) = forward_W;
  CameraPose pose;
  pose.p_WC = p_WC;
  pose.q_WC = Eigen::Quaterniond(R_WC).normalized();
  return pose;
}

}  // namespace

CameraSpec SpecOf(const sensors::Camera& camera) {
  CameraSpec spec;
  spec.width = camera.width;
  spec.height = camera.height;
  spec.vertical_fov_rad = camera.vertical_fov_rad;
  spec.gimbal_pitch_rad = camera.pitch_rad;
  spec.gimbal_yaw_rad = camera.yaw_rad;
  return spec;
}

CameraPose GimbalCameraPose(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                            double gimbal_pitch_rad, double gimbal_yaw_rad) {
  const Eigen::Vector3d x_B = q_WB * Eigen::Vector3d::UnitX();
  // Heading: the body x axis on the horizontal. A body pointing straight up or down (never in
  // flight) has none; east is taken then.
  double yaw_rad = std::hypot(x_B.x(), x_B.y()) > 1e-9 ? std::atan2(x_B.y(), x_B.x()) : 0.0;
  // Only a turned gimbal adds its yaw: adding 0 would turn a heading of -0 into +0, a sign that
  // reaches the camera's quaternion.
  if (gimbal_yaw_rad != 0.0) yaw_rad += gimbal_yaw_rad;
  const Eigen::Vector3d heading(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d forward =
      std::cos(gimbal_pitch_rad) * heading + std::sin(gimbal_pitch_rad) * Eigen::Vector3d::UnitZ();
  // Image right is the heading turned clockwise on the horizontal, whatever the pitch.
  const Eigen::Vector3d right(heading.y(), -heading.x(), 0.0);
  return PoseFromAxes(p_WB, forward, right);
}

CameraPose LookAtCameraPose(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                            const Eigen::Vector3d& up_W) {
  const Eigen::Vector3d forward = (target_W - eye_W).normalized();
  const Eigen::Vector3d right = forward.cross(up_W).normalized();
  return PoseFromAxes(eye_W, forward, right);
}

Eigen::Matrix4d ViewMatrix(const CameraPose& pose) {
  // GL eye E: x right = x_C, y up = -y_C, z backward = -z_C.
  const Eigen::Matrix3d R_CE = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Matrix3d R_EW = (pose.q_WC.toRotationMatrix() * R_CE).transpose();
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.topLeftCorner<3, 3>() = R_EW;
  view.topRightCorner<3, 1>() = -R_EW * pose.p_WC;
  return view;
}

Eigen::Matrix4d ProjectionMatrix(const CameraSpec& spec) {
  const double f = 1.0 / std::tan(0.5 * spec.vertical_fov_rad);
  const double n = spec.near_m, far = spec.far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / spec.aspect();
  p(1, 1) = f;
  p(2, 2) = (far + n) / (n - far);
  p(2, 3) = 2.0 * far * n / (n - far);
  p(3, 2) = -1.0;
  return p;
}

std::optional<Eigen::Vector2d> ProjectToPixel(const CameraSpec& spec, const CameraPose& pose,
                                              const Eigen::Vector3d& p_W) {
  const Eigen::Vector4d clip = ProjectionMatrix(spec) * ViewMatrix(pose) * p_W.homogeneous();
  // w_clip is the distance in front of the camera; the near and far planes bound z_clip.
  if (clip.w() < spec.near_m || clip.w() > spec.far_m) return std::nullopt;
  const double x_ndc = clip.x() / clip.w(), y_ndc = clip.y() / clip.w();
  // The GL viewport maps NDC [-1, 1] onto [0, width]; rows are read back top first.
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * spec.width, 0.5 * (1.0 - y_ndc) * spec.height);
}

}  // namespace uavsim::render
