#include "uavsim/bench/physics_bench.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "statistics.h"

namespace uavsim::bench {
namespace {

using Clock = std::chrono::steady_clock;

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
        a.mass_kg, nullptr, &hull, btVector3(a.inertia_kgm2.x(), a.inertia_kgm2.y(), a.inertia_kgm2.z()));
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

double TimeSimulator(const engine::Scenario& s, double simulated_s) {
  const auto start = Clock::now();
  engine::Simulation sim(s);
  sim.RunUntil(simulated_s);
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

PhysicsBenchResult RunPhysicsBench(double simulated_s, int repeats) {
  const engine::Scenario s = engine::LoadPaperScenario(
      {{"simulation.physics_hz", "240"}, {"simulation.control_hz", "48"}, {"scheduler.policy", "none"}});
  PhysicsBenchResult r;
  r.simulated_s = simulated_s;
  r.steps = static_cast<long>(simulated_s * s.simulation.physics_hz);
  r.repeats = repeats;
  std::vector<double> sim_rtf, raw_rtf;
  for (int i = 0; i < repeats; ++i) {
    raw_rtf.push_back(simulated_s / TimeRawBullet(s, r.steps));
    sim_rtf.push_back(simulated_s / TimeSimulator(s, simulated_s));
  }
  r.sim_rtf = Median(sim_rtf);
  r.raw_bullet_rtf = Median(raw_rtf);
  r.ratio = r.sim_rtf / r.raw_bullet_rtf;
  return r;
}

}  // namespace uavsim::bench
