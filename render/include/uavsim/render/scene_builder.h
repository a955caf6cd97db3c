// Lays out a SceneSpec from the map, the region states and seeds: each region's ground and props
// (houses, blocks, trees, roads, vehicles in variants, by land use), fires of varied size at
// random spots of fire regions (sometimes at the region's edge) with smoke above them, and smoke
// plumes in smoke regions. The same inputs give the same scene.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uavsim/render/asset_library.h"
#include "uavsim/render/scene.h"
#include "uavsim/world/grid_map.h"
#include "uavsim/world/region_events.h"

namespace uavsim::render {

/// The models a scene is made of, sorted by what they show (their main material class).
struct PropCatalog {
  std::vector<std::string> houses;  ///< buildings with a footprint under 14 m a side
  std::vector<std::string> blocks;  ///< larger buildings
  std::vector<std::string> trees;
  std::vector<std::string> bushes;     ///< plants under 3 m across
  std::vector<std::string> roads;      ///< straight segments, laid end to end along their long axis
  std::vector<std::string> crossings;  ///< squares laid where two roads cross
  std::vector<std::string> vehicles;   ///< facing +x
  std::vector<std::string> ground_materials;  ///< of the ground tile, `ground_burnt` excluded
  /// textures/flame_<k>.png for k = 0, 1, ..., and the textures of the `fire_ember`,
  /// `fire_glow` and `smoke_*` materials.
  EffectTextures effects;
  std::vector<std::string> smoke_materials;  ///< the material of each effects.smoke texture
  std::string ground_macro;                  ///< textures/ground_macro.png if there is one
};

/// What a scene is built from.
struct SceneLayout {
  world::GridMap map;
  std::vector<world::RegionState> states;  ///< one per region
  std::vector<TowerPlacement> towers;
  std::uint64_t layout_seed = 0;  ///< ground and props: the town stays when states change
  std::uint64_t event_seed = 0;   ///< where fires and smoke are, and the wind
  /// The run's mean wind, which the smoke drifts with; zero: each epoch's own breeze, drawn from
  /// the event seed (docs/rendering.md, "Fire and smoke").
  Eigen::Vector2d wind_xy_mps = Eigen::Vector2d::Zero();
};

class SceneBuilder {
 public:
  /// Loads every model of `assets` and sorts it into the catalogue by its main material class.
  /// The ground tile (`ground_asset`) must exist and have a `ground_*` material; a class of props
  /// with no model is left out of scenes. Texture paths are relative to the assets folder.
  explicit SceneBuilder(AssetLibrary& assets, const std::string& ground_asset = "ground_tile");

  const PropCatalog& catalog() const { return catalog_; }

  /// The scene for `layout`. Throws std::invalid_argument if the states do not match the map.
  SceneSpec Build(const SceneLayout& layout) const;

 private:
  /// The footprint of a model on the ground: half extents along its x and y from its origin [m].
  struct Footprint {
    double half_x_m = 0.0;
    double half_y_m = 0.0;
  };

  Footprint FootprintOf(const std::string& model) const;
  /// The road network over the map, and its segments' size (scene_builder.cpp).
  struct Roads;
  Roads LayOutRoads(const world::GridMap& map) const;
  /// Lays out one region's props (scene_builder.cpp).
  class Furnisher;
  /// One epoch's wind, and one region's fires and smoke (scene_builder.cpp).
  struct Wind;
  class RegionEffects;
  /// Fires and smoke where the states say, placed by the event seed.
  void AddFiresAndSmoke(const SceneLayout& layout, SceneSpec* scene) const;

  std::string ground_asset_;
  PropCatalog catalog_;
  std::vector<std::pair<std::string, Footprint>> footprints_;  ///< sorted by name
};

}  // namespace uavsim::render
