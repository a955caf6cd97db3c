// The surveyed area: a square map cut into square regions (paper §II-A, §IV-A: 1250 m, 10 x 10).
#pragma once

#include <Eigen/Core>

namespace uavsim::world {

struct GridMap {
  double size_m = 0.0;       ///< side of the square map [m]
  int regions_per_side = 0;  ///< the map has regions_per_side^2 = L regions

  double region_size_m() const { return size_m / regions_per_side; }
  int region_count() const { return regions_per_side * regions_per_side; }
  bool Contains(const Eigen::Vector2d& xy) const {
    return xy.x() >= 0.0 && xy.y() >= 0.0 && xy.x() <= size_m && xy.y() <= size_m;
  }
  /// Region index (row-major from the origin corner, x fastest) of a point on the map, or -1 off it.
  int RegionAt(const Eigen::Vector2d& xy) const;
  /// Centre of region `index` [m].
  Eigen::Vector2d RegionCentre(int index) const;
};

}  // namespace uavsim::world
