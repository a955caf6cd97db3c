#include "uavsim/render/segmentation.h"

#include <array>
#include <utility>

namespace uavsim::render {

std::string_view SegClassName(SegClass c) {
  static constexpr std::array<std::string_view, kSegClassCount> kNames = {
      "background", "fire",    "smoke", "building", "tree",
      "road",       "vehicle", "tower", "uav",      "marker"};
  return kNames[static_cast<int>(c)];
}

SegClass SegClassOfMaterial(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, SegClass>, 10> kPrefixes = {{
      {"fire_", SegClass::kFire},
      {"smoke_", SegClass::kSmoke},
      {"building_", SegClass::kBuilding},
      {"tree_", SegClass::kTree},
      {"road_", SegClass::kRoad},
      {"vehicle_", SegClass::kVehicle},
      {"tower_", SegClass::kTower},
      {"panel_", SegClass::kTower},
      {"uav_", SegClass::kUav},
      {"marker_", SegClass::kMarker},
  }};
  if (name == "marker") return SegClass::kMarker;
  for (const auto& [prefix, c] : kPrefixes) {
    if (name.starts_with(prefix)) return c;
  }
  return SegClass::kBackground;
}

}  // namespace uavsim::render
