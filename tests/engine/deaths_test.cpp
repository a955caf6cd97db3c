// Every death explained (docs/model.md section 7, "Deaths"): each way a UAV can die, caused
// for real or injected through the test hook, and what the records say of it.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/files.h"
#include "support/simulation_hook.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {
namespace {

constexpr double kDt = 1.0 / 240.0;

Scenario FlightOnly(std::vector<ScenarioOverride> overrides = {}) {
  overrides.push_back({"scheduler.policy", "none"});
  return LoadPaperScenario(overrides);
}

/// Steps until UAV `uav` is dead or `t_s` is reached.
void RunUntilDead(Simulation& sim, int uav, double t_s) {
  while (sim.time_s() < t_s && sim.uavs()[uav].mode != FlightMode::kDead) sim.Step();
}

TEST(Deaths, AnEmptyBatteryFallsToTheGroundAtTheSpeedOfAHandIntegratedFall) {
  // 5 mAh: empty after about 2.4 s of hover, then a fall of some 95 m with the motors spinning
  // down and the drag of docs/model.md section 3.
  const Scenario s =
      FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"}, {"battery.capacity_mah", "5"}});
  Simulation sim(s);
  while (sim.uavs()[0].mode != FlightMode::kFalling) sim.Step();
  // The fall by hand: semi-implicit Euler as Bullet steps it, the rotor speed lagging to 0 and the
  // vertical drag -(c1 v + c2 |v| v), until the hull's bottom reaches the ground.
  const UavState& start = sim.uavs()[0];
  const vehicles::QuadrotorSpec& a = s.airframe;
  double rotor = std::sqrt(start.thrust_n / (4.0 * a.thrust_coeff));
  double z = start.body.p_W.z(), v = start.body.v_W.z(), speed_before = 0.0;
  const double lag = 1.0 - std::exp(-kDt / a.motor_time_constant_s);
  while (z > 0.5 * a.collision_box_m.z()) {
    speed_before = std::abs(v);
    rotor -= rotor * lag;
    const double thrust = 4.0 * a.thrust_coeff * rotor * rotor;
    const double drag = -(a.drag_linear.z() * v + a.drag_quadratic.z() * std::abs(v) * v);
    v += ((thrust + drag) / a.mass_kg - s.simulation.gravity_mps2) * kDt;
    z += v * kDt;
  }
  RunUntilDead(sim, 0, 60.0);
  const UavState& u = sim.uavs()[0];
  ASSERT_EQ(u.mode, FlightMode::kDead);
  EXPECT_EQ(u.death_cause, DeathCause::kBattery);
  EXPECT_EQ(u.struck, "ground");
  // Bullet reports the touch within a step or two of the hull reaching the ground (its contact
  // margin): g dt = 0.04 m/s a step, against about 30 m/s.
  EXPECT_NEAR(u.impact_speed_mps, speed_before, 0.005 * speed_before);
  EXPECT_GT(speed_before, 20.0);  // near the terminal 26 m/s: a real fall
  EXPECT_EQ(sim.deaths(DeathCause::kBattery), 1);
  EXPECT_EQ(DeathsText(sim), "1 battery");
}

TEST(Deaths, AFallOntoATowerIsACollisionThatNamesTheTower) {
  // Hover over tower 2's first panel with an empty battery: the fall ends on the panel.
  const Scenario paper = FlightOnly();
  const Eigen::Vector3d panel = paper.towers[2].PanelTop(0);
  std::ostringstream waypoint;
  waypoint << "[[[" << panel.x() << ", " << panel.y() << "]]]";
  const Scenario s =
      FlightOnly({{"fleet.waypoints_m", waypoint.str()}, {"battery.capacity_mah", "5"}});
  Simulation sim(s);
  RunUntilDead(sim, 0, 60.0);
  const UavState& u = sim.uavs()[0];
  ASSERT_EQ(u.mode, FlightMode::kDead);
  EXPECT_EQ(u.death_cause, DeathCause::kCollision);
  EXPECT_EQ(u.struck, "tower 2");
  EXPECT_NEAR(u.body.p_W.z(), panel.z(), 1.0);  // it came down on the panel, not the ground
  EXPECT_GT(u.impact_speed_mps, 10.0);
}

TEST(Deaths, AUavDrivenIntoTheGroundUnderPowerIsAGroundImpact) {
  // A push of four times its weight down, every step, beyond the rotors' 40 N: the motors still
  // run when it strikes.
  const Scenario s = FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"}});
  Simulation sim(s);
  const double weight = s.airframe.mass_kg * s.simulation.gravity_mps2;
  while (sim.time_s() < 60.0 && sim.uavs()[0].mode != FlightMode::kDead) {
    SimulationTestHook::Push(sim, 0, {0.0, 0.0, -4.0 * weight});
    sim.Step();
  }
  const UavState& u = sim.uavs()[0];
  ASSERT_EQ(u.mode, FlightMode::kDead);
  EXPECT_EQ(u.death_cause, DeathCause::kGroundImpact);
  EXPECT_EQ(u.struck, "ground");
  EXPECT_GT(u.impact_speed_mps, 10.0);
  EXPECT_GT(u.battery.energy_j, 0.0);
}

TEST(Deaths, ANonFiniteStateIsANumericalFaultAndTheOthersFlyOn) {
  const Scenario s = FlightOnly();
  Simulation sim(s);
  sim.RunUntil(5.0);
  SimulationTestHook::SpoilNextStep(sim, 3);
  sim.Step();
  ASSERT_EQ(sim.numerical_faults().size(), 1u);
  EXPECT_EQ(sim.numerical_faults()[0].uav, 3);
  EXPECT_EQ(sim.numerical_faults()[0].what, "non-finite state");
  EXPECT_DOUBLE_EQ(sim.numerical_faults()[0].t_s, 5.0 + kDt);
  sim.RunUntil(2.0 * s.plan.epoch_s - 1.0);  // every other UAV flies on to its next waypoint
  for (const UavState& u : sim.uavs()) {
    if (u.id == 3) {
      EXPECT_EQ(u.mode, FlightMode::kDead);
      EXPECT_EQ(u.death_cause, DeathCause::kNumericalFault);
      EXPECT_DOUBLE_EQ(u.death_time_s, 5.0 + kDt);
      EXPECT_TRUE(u.struck.empty());
      continue;
    }
    EXPECT_EQ(u.mode, FlightMode::kSurvey) << "UAV " << u.id;
    EXPECT_LT((u.body.p_W - s.plan.Waypoint(1, u.id)).norm(), 0.1) << "UAV " << u.id;
  }
  EXPECT_EQ(sim.numerical_faults().size(), 1u);
  EXPECT_EQ(DeathsText(sim), "1 numerical_fault");
}

TEST(Deaths, ADivergingLoopIsUnstableControlBeforeItCrashes) {
  // The gains of the issue that found it, which loading refuses (docs/model.md section 4,
  // "Stability"), flown from the struct. Epochs of 5 s send the UAVs on legs: leaving its
  // perfect hover is what disturbs a loop.
  Scenario s = FlightOnly({{"fleet.epoch_s", "5"}});
  s.controller.rate_gain = 1000.0;
  s.controller.attitude_gain = 500.0;
  Simulation sim(s);
  int diverged = 0;
  while (sim.time_s() < 30.0) {
    sim.Step();
    for (const UavState& u : sim.uavs()) {
      // Caught in the air, before any touches the ground.
      ASSERT_NE(u.death_cause, DeathCause::kGroundImpact) << "UAV " << u.id;
    }
  }
  for (const UavState& u : sim.uavs()) {
    if (u.mode != FlightMode::kDead) continue;
    ++diverged;
    EXPECT_EQ(u.death_cause, DeathCause::kUnstableControl) << "UAV " << u.id;
    EXPECT_GT(u.body.p_W.z(), 1.0) << "UAV " << u.id;
    // Out of control: far beyond the 35 degrees a command ever asks.
    EXPECT_GT(u.control.attitude_error_rad, M_PI / 2.0) << "UAV " << u.id;
  }
  EXPECT_GE(diverged, 4);
  EXPECT_EQ(sim.deaths(DeathCause::kUnstableControl), diverged);
  EXPECT_TRUE(sim.numerical_faults().empty());

  // The paper's gains fly the same 30 s with every loop settled.
  Simulation paper(FlightOnly({{"fleet.epoch_s", "5"}}));
  paper.RunUntil(30.0);
  EXPECT_EQ(paper.uavs_alive(), s.uav_count());
}

TEST(Deaths, TheSummaryGivesEachDeadUavItsCauseAndTheRunTheCountByCause) {
  const Scenario s = FlightOnly({{"fleet.epoch_s", "20"}});
  Simulation sim(s);
  sim.RunUntil(2.0);
  SimulationTestHook::SpoilNextStep(sim, 1);
  sim.RunUntil(4.0);
  const nlohmann::json summary = nlohmann::json::parse(SummaryJson(sim, 1.0));
  EXPECT_EQ(summary["deaths_by_cause"]["numerical_fault"], 1);
  EXPECT_EQ(summary["deaths_by_cause"]["battery"], 0);
  EXPECT_EQ(summary["deaths_by_cause"].size(), 5u);
  const nlohmann::json& dead = summary["uavs"][1];
  EXPECT_EQ(dead["death_cause"], "numerical_fault");
  EXPECT_DOUBLE_EQ(dead["death_time_s"].get<double>(), 2.0 + kDt);
  EXPECT_TRUE(dead["struck"].is_null());
  const nlohmann::json& alive = summary["uavs"][0];
  EXPECT_TRUE(alive["death_cause"].is_null());
  EXPECT_TRUE(alive["death_time_s"].is_null());
}

}  // namespace
}  // namespace uavsim::engine
