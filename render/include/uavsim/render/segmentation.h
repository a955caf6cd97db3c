// Segmentation classes: what a pixel of a segmentation image shows. A material's class comes from
// its name's prefix (`fire_*`, `building_*`, ...), the convention the assets follow.
#pragma once

#include <cstdint>
#include <string_view>

namespace uavsim::render {

/// The value of a segmentation pixel.
enum class SegClass : std::uint8_t {
  kBackground = 0,  ///< ground, sky and anything unlabelled
  kFire = 1,
  kSmoke = 2,
  kBuilding = 3,
  kTree = 4,
  kRoad = 5,
  kVehicle = 6,
  kTower = 7,  ///< towers and their charging panels
  kUav = 8,
  kMarker = 9,  ///< calibration markers (tests)
};
inline constexpr int kSegClassCount = 10;

std::string_view SegClassName(SegClass c);

/// The class of a material from its name: `fire_*` is kFire, `smoke_*` kSmoke, `building_*`
/// kBuilding, `tree_*` kTree, `road_*` kRoad, `vehicle_*` kVehicle, `tower_*` and `panel_*` kTower,
/// `uav_*` kUav, `marker` (or `marker_*`) kMarker; anything else (`ground_*` included) kBackground.
SegClass SegClassOfMaterial(std::string_view material_name);

}  // namespace uavsim::render
