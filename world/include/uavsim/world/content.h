// Content (docs/model.md section 8, "Content"): what a UAV's camera captured of one region at one
// time. It records what the renderer needs to make its frames later: the time, the region and its
// state, the pose.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "uavsim/world/region_events.h"

namespace uavsim::world {

struct ContentSpec {
  double period_s = 0.0;                      ///< a new content every period while over a region
  std::array<int, kRegionStateCount> frames{}; ///< frames per content, by region state
  double bytes_per_frame = 0.0;               ///< recorded size of one frame [bytes]
};

struct Content {
  int id = 0;
  int uav = 0;
  int region = 0;
  RegionState state = RegionState::kDefault;
  double t_s = 0.0;  ///< capture time [s]
  int frames = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< UAV position at capture [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< UAV attitude at capture
  int tower = -1;              ///< tower that received it, -1 while on the UAV
  double delivered_t_s = -1.0; ///< upload time, -1 while on the UAV
};

}  // namespace uavsim::world
