#include "scheduler_fixtures.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "uavsim/engine/scenario_schema.h"

namespace uavsim::scheduler::testing {
namespace {

constexpr double kCapacityJ = 367'697.0;  // 5,870 mAh x 3.6 x 17.4 V (docs/model.md section 6)
constexpr double kPanelHeightM = 30.1;    // mast top 30 m + 0.1 m panel (docs/model.md)
constexpr double kCruiseAltitudeM = 100.0;

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1p-53;
}

int UniformInt(std::mt19937_64& rng, int lo, int hi) {
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}

// `[[x, y], ...]` of the paper scenario as 3D points at height z.
std::vector<Eigen::Vector3d> Points(const toml::array& rows, double z) {
  std::vector<Eigen::Vector3d> points;
  for (const toml::node& row : rows) {
    const toml::array& xy = *row.as_array();
    points.emplace_back(xy[0].value<double>().value(), xy[1].value<double>().value(), z);
  }
  return points;
}

}  // namespace

State PaperConstants() {
  State s;
  s.epoch_s = 600.0;
  s.cruise_speed_mps = 20.0;
  s.reserve_fraction = 0.05;
  s.power.hover_w = 128.92;
  s.power.cruise_w = 168.56;
  return s;
}

TowerSnapshot PaperTower(int id, const Eigen::Vector3d& xyz, int panels, double frames) {
  TowerSnapshot t;
  t.id = id;
  t.panel_xyz = xyz;
  t.panels = panels;
  t.data_frames = frames;
  t.tx_power_w = 150.0;
  t.eta_t = 0.9;
  return t;
}

UavSnapshot PaperUav(int id, const Eigen::Vector3d& xyz, const Eigen::Vector3d& next,
                     double energy_j, double buffer_frames) {
  UavSnapshot u;
  u.id = id;
  u.xyz = xyz;
  u.next_waypoint_xyz = next;
  u.energy_j = energy_j;
  u.capacity_j = kCapacityJ;
  u.eta_u = 0.9;
  u.buffer_frames = buffer_frames;
  u.alive = true;
  return u;
}

State RandomSmallState(std::mt19937_64& rng, int max_uavs, int max_towers) {
  constexpr double kMapM = 2000.0;
  State s = PaperConstants();
  s.epoch_s = Uniform(rng, 150.0, 600.0);
  const int towers = UniformInt(rng, 1, max_towers);
  const int uavs = UniformInt(rng, std::max(1, max_uavs - 3), max_uavs);
  for (int i = 0; i < towers; ++i) {
    s.towers.push_back(PaperTower(i,
                                  {Uniform(rng, 0, kMapM), Uniform(rng, 0, kMapM), kPanelHeightM},
                                  UniformInt(rng, 1, 2), std::floor(Uniform(rng, 0, 300))));
  }
  for (int j = 0; j < uavs; ++j) {
    const Eigen::Vector3d xyz(Uniform(rng, 0, kMapM), Uniform(rng, 0, kMapM), kCruiseAltitudeM);
    const Eigen::Vector3d next(Uniform(rng, 0, kMapM), Uniform(rng, 0, kMapM), kCruiseAltitudeM);
    // Buffers: a quarter empty, a quarter fractional, the rest whole frames.
    const int kind = UniformInt(rng, 0, 3);
    const double buffer = kind == 0   ? 0.0
                          : kind == 1 ? Uniform(rng, 0, 60)
                                      : std::floor(Uniform(rng, 0, 61));
    UavSnapshot u = PaperUav(j, xyz, next, Uniform(rng, 0, kCapacityJ), buffer);
    u.alive = UniformInt(rng, 0, 6) != 0;
    s.uavs.push_back(u);
  }
  return s;
}

State RandomFleetState(std::uint64_t seed, int uavs, int towers, int panels, int later_epochs) {
  std::mt19937_64 rng(seed);
  const double side_m = 1250.0 * std::sqrt(towers / 5.0);
  const auto step_from = [&](const Eigen::Vector3d& from) {
    return Eigen::Vector3d(std::clamp(from.x() + Uniform(rng, -500, 500), 0.0, side_m),
                           std::clamp(from.y() + Uniform(rng, -500, 500), 0.0, side_m), from.z());
  };
  State s = PaperConstants();
  for (int i = 0; i < towers; ++i) {
    s.towers.push_back(PaperTower(i,
                                  {Uniform(rng, 0, side_m), Uniform(rng, 0, side_m), kPanelHeightM},
                                  panels, std::floor(Uniform(rng, 0, 300))));
  }
  for (int j = 0; j < uavs; ++j) {
    const Eigen::Vector3d xyz(Uniform(rng, 0, side_m), Uniform(rng, 0, side_m), kCruiseAltitudeM);
    UavSnapshot u = PaperUav(j, xyz, step_from(xyz), kCapacityJ * Uniform(rng, 0.3, 1.0),
                             std::floor(Uniform(rng, 0, 61)));
    for (int k = 0; k < later_epochs; ++k) {
      u.later_waypoints_xyz.push_back(
          step_from(k == 0 ? u.next_waypoint_xyz : u.later_waypoints_xyz.back()));
    }
    for (int k = 0; later_epochs > 0 && k <= later_epochs; ++k) {
      u.expected_frames_per_epoch.push_back(std::floor(Uniform(rng, 20, 41)));
    }
    s.uavs.push_back(u);
  }
  return s;
}

State PaperEpochOneState(std::uint64_t frames_seed) {
  const toml::table scenario = toml::parse(engine::PaperScenarioToml());
  State s = PaperConstants();
  for (const Eigen::Vector3d& xyz :
       Points(*scenario["towers"]["positions_m"].as_array(), kPanelHeightM)) {
    s.towers.push_back(PaperTower(static_cast<int>(s.towers.size()), xyz, 1, 0.0));
  }
  std::vector<std::vector<Eigen::Vector3d>> rows;  // rows[k][j]: epoch k + 1, UAV j
  for (const toml::node& row : *scenario["fleet"]["waypoints_m"].as_array()) {
    rows.push_back(Points(*row.as_array(), kCruiseAltitudeM));
  }
  std::mt19937_64 rng(frames_seed);
  for (std::size_t j = 0; j < rows.front().size(); ++j) {
    UavSnapshot u = PaperUav(static_cast<int>(j), rows[0][j], rows[0][j], kCapacityJ, 0.0);
    for (std::size_t k = 1; k < rows.size(); ++k) u.later_waypoints_xyz.push_back(rows[k][j]);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      u.expected_frames_per_epoch.push_back(Uniform(rng, 20.0, 40.0));
    }
    s.uavs.push_back(u);
  }
  return s;
}

}  // namespace uavsim::scheduler::testing
