#include <algorithm>
#include <cmath>

#include "uavsim/world/flight_plan.h"
#include "uavsim/world/grid_map.h"
#include "uavsim/world/tower.h"

namespace uavsim::world {

int GridMap::RegionAt(const Eigen::Vector2d& xy) const {
  if (!Contains(xy)) return -1;
  const double cell = region_size_m();
  // Points on the far edges belong to the last row/column.
  const int ix = std::min(static_cast<int>(xy.x() / cell), regions_per_side - 1);
  const int iy = std::min(static_cast<int>(xy.y() / cell), regions_per_side - 1);
  return iy * regions_per_side + ix;
}

Eigen::Vector2d GridMap::RegionCentre(int index) const {
  const double cell = region_size_m();
  return {(index % regions_per_side + 0.5) * cell, (index / regions_per_side + 0.5) * cell};
}

Eigen::Vector3d TowerSpec::PanelTop(int k) const {
  const double offset = (k - 0.5 * (panels - 1)) * panel_size_m;
  return {base_xy_m.x() + offset, base_xy_m.y(), height_m + kPanelThicknessM};
}

int FlightPlan::EpochAt(double t_s) const {
  const int k = static_cast<int>(std::floor(t_s / epoch_s));
  return std::clamp(k, 0, epochs() - 1);
}

Eigen::Vector3d FlightPlan::Waypoint(int epoch, int uav) const {
  const Eigen::Vector2d& xy = waypoints_xy[epoch][uav];
  return {xy.x(), xy.y(), altitude_m[uav]};
}

}  // namespace uavsim::world
