#include "uavsim/bench/physics_bench.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "statistics.h"
#include "temp_folder.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/records/run_folder.h"

namespace uavsim::bench {
namespace {

using Clock = std::chrono::steady_clock;

/// The scenario `bench physics --uavs M` flies (see RunPhysicsBench).
engine::Scenario BenchScenario(int uavs, bool realistic) {
  // The rates and the policy are pinned rather than taken from the paper scenario's defaults, so
  // the figure stays comparable if those change.
  std::vector<engine::ScenarioOverride> keys = {{"simulation.physics_hz", "240", "bench physics"},
                                                {"simulation.control_hz", "48", "bench physics"},
                                                {"scheduler.policy", "proposed", "bench physics"}};
  if (uavs != kPaperBenchUavs) {
    // The paper's density: 10 UAVs and one tower per 1,250 m x 1,250 m, regions of 125 m.
    constexpr double kPaperMapM = 1250.0;
    constexpr double kRegionM = 125.0;
    const double side_m = kPaperMapM * std::sqrt(uavs / static_cast<double>(kPaperBenchUavs));
    const long regions = std::max(1L, std::lround(side_m / kRegionM));
    const auto add = [&](const char* key, const std::string& value) { keys.push_back({key, value, "bench physics"}); };
    add("fleet.uavs", std::to_string(uavs));
    add("fleet.trajectory", "\"random\"");
    add("towers.layout", "\"grid\"");
    add("towers.count", std::to_string(std::max(1, uavs / 10)));
    add("towers.panels", "5");
    add("map.size_m", std::to_string(side_m));
    add("map.regions_per_side", std::to_string(regions));
  }
  return realistic ? engine::LoadBuiltinScenario("realistic", keys) : engine::LoadPaperScenario(keys);
}

/// The baseline: the same number of bodies with the UAVs' mass, inertia and hull, a force that
/// holds each against gravity, stepped the same way (one explicit fixed step per call).
double TimeRawBullet(const engine::Scenario& s, long steps) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  const double g = s.simulation.gravity_mps2;
  world.setGravity(btVector3(0, 0, -g));
  const auto& a = s.airframe;
  btBoxShape hull(btVector3(0.5 * a.collision_box_m.x(), 0.5 * a.collision_box_m.y(),
                            0.5 * a.collision_box_m.z()));
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  for (int j = 0; j < s.uav_count(); ++j) {
    btRigidBody::btRigidBodyConstructionInfo info(
        a.mass_kg, nullptr, &hull,
        btVector3(a.inertia_kgm2.x(), a.inertia_kgm2.y(), a.inertia_kgm2.z()));
    const Eigen::Vector3d p = s.plan.Waypoint(0, j);
    info.m_startWorldTransform.setOrigin(btVector3(p.x(), p.y(), p.z()));
    bodies.push_back(std::make_unique<btRigidBody>(info));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
  }
  const double dt = s.simulation.physics_dt_s();
  const btVector3 lift(0.0, 0.0, a.mass_kg * g);
  const btVector3 torque(0.0, 0.0, 1e-4);
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) {
    for (auto& b : bodies) {
      b->applyCentralForce(lift);
      b->applyTorque(torque);
    }
    world.stepSimulation(dt, 0, dt);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  for (auto& b : bodies) world.removeRigidBody(b.get());
  return wall;
}

/// What one run did, from its summary.json and decisions.csv (one row per UAV and decision).
struct RunCounts {
  int decisions = 0;
  int charging_sessions = 0;
  int contents_delivered = 0;
};

RunCounts ReadRunCounts(const std::filesystem::path& run_dir) {
  std::ifstream summary_file(run_dir / records::kSummaryJson);
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  RunCounts c;
  for (const nlohmann::json& u : summary.at("uavs"))
    c.charging_sessions += u.at("charging_sessions").get<int>();
  c.contents_delivered = summary.at("contents_delivered").get<int>();
  std::ifstream decisions(run_dir / "decisions.csv");
  long rows = -1;  // the header
  for (std::string line; std::getline(decisions, line);) ++rows;
  c.decisions = static_cast<int>(rows / static_cast<long>(summary.at("uavs").size()));
  return c;
}

/// Wall time [s] of `uavsim run --no-render --no-report` for `simulated_s` into `out_dir`.
double TimeRun(const engine::Scenario& s, double simulated_s,
               const std::filesystem::path& out_dir) {
  engine::RunOptions options;
  options.out_dir = out_dir;
  options.duration_s = simulated_s;
  const auto start = Clock::now();
  engine::RunToFolder(s, options);
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

double DefaultPhysicsBenchSeconds(int uavs) { return uavs == kPaperBenchUavs ? 1800.0 : 620.0; }

int DefaultPhysicsBenchRepeats(int uavs) { return uavs == kPaperBenchUavs ? 5 : 3; }

PhysicsBenchResult RunPhysicsBench(int uavs, double simulated_s, int repeats, bool realistic) {
  const engine::Scenario s = BenchScenario(uavs, realistic);
  PhysicsBenchResult r;
  r.uavs = s.uav_count();
  r.towers = static_cast<int>(s.towers.size());
  for (const world::TowerSpec& t : s.towers) r.panels += t.panels;
  r.map_size_m = s.map.size_m;
  r.simulated_s = simulated_s;
  r.steps = static_cast<long>(
      std::floor(simulated_s * s.simulation.physics_hz + 1e-9));  // as RunToFolder
  r.repeats = repeats;
  const TempFolder runs("physics");
  std::vector<double> sim_rtf, raw_rtf;
  for (int i = 0; i < repeats; ++i) {
    raw_rtf.push_back(simulated_s / TimeRawBullet(s, r.steps));
    // Each run replaces the last one's files.
    sim_rtf.push_back(simulated_s / TimeRun(s, simulated_s, runs.path()));
  }
  const RunCounts counts = ReadRunCounts(runs.path());
  r.decisions = counts.decisions;
  r.charging_sessions = counts.charging_sessions;
  r.contents_delivered = counts.contents_delivered;
  r.sim_rtf = Median(sim_rtf);
  r.raw_bullet_rtf = Median(raw_rtf);
  r.ratio = r.sim_rtf / r.raw_bullet_rtf;
  return r;
}

}  // namespace uavsim::bench
