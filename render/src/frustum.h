// The view frustum as six planes, for culling bounding spheres and boxes.
#pragma once

#include <Eigen/Core>
#include <array>

namespace uavsim::render {

/// Planes n . p + d >= 0 inside, from a view-projection matrix (Gribb and Hartmann), normalised
/// so that n . p + d is a distance in metres.
struct Frustum {
  std::array<Eigen::Vector4f, 6> planes;

  explicit Frustum(const Eigen::Matrix4d& view_proj) {
    const Eigen::Vector4d w = view_proj.row(3).transpose();
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector4d r = view_proj.row(axis).transpose();
      const Eigen::Vector4d lower = w + r, upper = w - r;  // -w <= clip <= w
      planes[2 * axis] = (lower / lower.head<3>().norm()).cast<float>();
      planes[2 * axis + 1] = (upper / upper.head<3>().norm()).cast<float>();
    }
  }

  bool SphereVisible(const Eigen::Vector3f& centre, float radius) const {
    for (const Eigen::Vector4f& p : planes) {
      if (p.head<3>().dot(centre) + p.w() < -radius) return false;
    }
    return true;
  }

  bool BoxVisible(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const {
    for (const Eigen::Vector4f& p : planes) {
      // The box corner farthest along the plane's normal.
      const Eigen::Vector3f far((p.x() > 0 ? hi : lo).x(), (p.y() > 0 ? hi : lo).y(),
                                (p.z() > 0 ? hi : lo).z());
      if (p.head<3>().dot(far) + p.w() < 0) return false;
    }
    return true;
  }
};

}  // namespace uavsim::render
