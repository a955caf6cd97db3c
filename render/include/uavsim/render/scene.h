// The scene as plain data. SceneSpec is what stays put while a set of region states holds (ground,
// props, fires, smoke, towers); SceneSnapshot is what changes from frame to frame (time, UAV poses,
// light and haze). No Bullet, no GL: the engine fills these from its own state.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "uavsim/world/grid_map.h"
#include "uavsim/world/region_events.h"

namespace uavsim::render {

/// How one region looks: its ground and its state.
struct RegionLook {
  std::string ground_material;  ///< a `ground_*` material of the ground tile asset
  world::RegionState state = world::RegionState::kDefault;
};

/// A static mesh instance: a model of the asset library placed on the map.
struct PropPlacement {
  std::string asset;                                     ///< model name (models/<asset>.obj)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< model origin in W [m]
  double yaw_rad = 0.0;                                  ///< about W's z axis
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();       ///< along the model's axes
};

/// One flame of a fire: an animated emissive sprite standing on the ground.
struct Flame {
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero();  ///< foot of the flame in W [m]
  double height_m = 2.0;
  double width_m = 1.0;
  double phase = 0.0;  ///< animation offset in [0, 1), so neighbours flicker apart
};

/// A fire: a scorched patch of ground with burning embers on it, a glow around it and flames.
struct FireSpec {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();  ///< on the ground [m]
  double radius_m = 5.0;  ///< of the burning patch; the scorched ground reaches 1.3 times as far
  double glow = 1.0;      ///< brightness of the glow and embers, 0 for a cold scorched patch
  std::vector<Flame> flames;
};

/// A smoke plume: alpha-blended puffs rising from a source, widening and drifting downwind.
struct SmokePlume {
  Eigen::Vector3d source_m = Eigen::Vector3d::Zero();  ///< [m]
  double height_m = 40.0;                              ///< rise of the plume top [m]
  double base_radius_m = 4.0;                          ///< puff radius at the source [m]
  double top_radius_m = 20.0;                          ///< puff radius at the top [m]
  Eigen::Vector2d drift_m = Eigen::Vector2d::Zero();   ///< horizontal offset of the top [m]
  int texture = 0;  ///< puff texture: index into EffectTextures::smoke
  Eigen::Vector3f tint = Eigen::Vector3f::Ones();  ///< multiplies the texture's colour
  double opacity = 0.6;                            ///< multiplies the texture's alpha, in [0, 1]
  int puffs = 16;                                  ///< sprites along the plume
  double rise_mps = 1.5;                           ///< how fast puffs climb [m/s]
  double fade_in = 0.08;  ///< fraction of the rise over which a puff fades in
  double phase = 0.0;     ///< animation offset in [0, 1)
};

/// A tower drawn from the tower asset, stretched to its height.
struct TowerPlacement {
  Eigen::Vector2d base_xy_m = Eigen::Vector2d::Zero();  ///< foot of the mast [m]
  double height_m = 30.0;                               ///< top of the tower [m]
};

/// Textures of fire and smoke: PNG paths under the assets folder, RGBA, all of one size (others
/// are resampled to the first flame frame's).
struct EffectTextures {
  std::vector<std::string> flame_frames;  ///< one looping animation
  std::string ember;                      ///< burning ground under a fire
  std::string glow;                       ///< light on the ground around a fire, added
  std::vector<std::string> smoke;         ///< puffs
};

/// Everything on the map that holds still for a set of region states.
struct SceneSpec {
  world::GridMap map;
  std::vector<RegionLook> regions;  ///< indexed like world::GridMap (row-major, x fastest)
  std::vector<PropPlacement> props;
  std::vector<FireSpec> fires;
  std::vector<SmokePlume> smoke;
  std::vector<TowerPlacement> towers;
  std::string ground_asset = "ground_tile";  ///< one ground tile, scaled to each region
  std::string tower_asset = "tower";         ///< its height is stretched to each tower's
  std::string uav_asset = "quadrotor";       ///< origin at the centre of mass
  /// Needed when there are fires or smoke.
  EffectTextures effects;
  /// A texture that modulates the ground over each region (2 x its colour), to break up the
  /// repeats of the ground textures; a PNG path under the assets folder, or empty for none.
  std::string ground_macro;
};

/// A UAV's pose as the physics reports it.
struct UavPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< centre of mass [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< body to world
};

/// Light and haze.
struct Atmosphere {
  double hour = 12.0;                  ///< local solar time in [0, 24) [h]
  double haze_density_per_m = 0.0015;  ///< exponential fog: a fraction 1 - exp(-density d) is haze
  Eigen::Vector3f haze_rgb = Eigen::Vector3f(0.74f, 0.78f, 0.84f);  ///< haze colour by day
};

/// What changes between frames.
struct SceneSnapshot {
  double t_s = 0.0;  ///< simulated time, drives flames and smoke [s]
  std::vector<UavPose> uavs;
  Atmosphere atmosphere;
};

/// Sun (or, at night, moon) light and sky at one hour.
struct SunLight {
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();     ///< unit vector towards the light
  double elevation_rad = 0.0;                                 ///< of the sun; negative at night
  Eigen::Vector3f colour = Eigen::Vector3f::Ones();           ///< direct light, linear RGB
  Eigen::Vector3f ambient = Eigen::Vector3f::Constant(0.3f);  ///< sky light, linear RGB
  Eigen::Vector3f sky = Eigen::Vector3f(0.55f, 0.7f, 0.9f);   ///< background colour
  float daylight = 1.0f;  ///< 0 at night, 1 by day; scales the haze colour
};

/// A sun that rises in the east at 06:00, culminates in the south at 12:00 at 65 deg and sets in
/// the west at 18:00, warmer near the horizon; a dim blue moonlight at night.
SunLight SunAt(double hour);

}  // namespace uavsim::render
