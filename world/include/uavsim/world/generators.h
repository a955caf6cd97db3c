// Generated scenarios (docs/model.md section 2, "Generated scenarios"): waypoint tables for large
// fleets and tower layouts over the area they cover, so a 1,000-UAV scenario needs no hand-written
// table. Pure functions: the same inputs give the same output, bit for bit, with every standard
// library (the draws come from world::Rng on stream kGeneratorStream, converted by explicit
// arithmetic).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "uavsim/world/grid_map.h"

namespace uavsim::world {

/// The Rng stream of the trajectory generators. Streams in use: 0 classifier training and the
/// benches, 1 region events and the learning curve's shuffle, 2 these generators.
inline constexpr std::uint64_t kGeneratorStream = 2;

enum class Trajectory { kTable, kRandom, kLawnmower, kSectors };
/// "table", "random", "lawnmower", "sectors" (the scenario's fleet.trajectory values), in enum order.
std::vector<std::string> TrajectoryNames();
/// Throws std::invalid_argument naming the allowed names.
Trajectory TrajectoryFromName(const std::string& name);

/// waypoints[k][j]: UAV j's (x, y) in 0-based epoch k [m], for a generated kind (kTable throws
/// std::invalid_argument: a table is read, not generated). Every point lies inside the map
/// [0, size]^2. Throws std::invalid_argument unless uavs >= 1, epochs >= 1 and the map has a
/// positive size and at least one region per side.
std::vector<std::vector<Eigen::Vector2d>> GenerateWaypoints(Trajectory kind, int uavs, int epochs,
                                                            const GridMap& map, std::uint64_t seed);

enum class TowerLayout { kPositions, kGrid, kHex };
/// "positions", "grid", "hex" (the scenario's towers.layout values), in enum order.
std::vector<std::string> TowerLayoutNames();
/// Throws std::invalid_argument naming the allowed names.
TowerLayout TowerLayoutFromName(const std::string& name);

/// `count` tower positions spread evenly over the rectangle [area_min, area_max] [m], for kGrid or
/// kHex (kPositions throws std::invalid_argument: positions are read, not laid out). Throws
/// std::invalid_argument unless count >= 1 and the area is finite with max > min on both axes.
std::vector<Eigen::Vector2d> LayOutTowers(TowerLayout layout, int count, const Eigen::Vector2d& area_min,
                                          const Eigen::Vector2d& area_max);

/// The bounding box (min corner, max corner) of every point of a waypoint table: the area the
/// trajectories cover. Throws std::invalid_argument for a table without points.
std::pair<Eigen::Vector2d, Eigen::Vector2d> CoveredArea(const std::vector<std::vector<Eigen::Vector2d>>& waypoints);

}  // namespace uavsim::world
