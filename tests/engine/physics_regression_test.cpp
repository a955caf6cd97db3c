// Physics regression tests: closed forms first (free fall, take-off, hover, energy over a leg),
// then invariants of whole flights (every waypoint reached, a battery-empty fall, determinism).
#include <cmath>

#include <gtest/gtest.h>

#include "uavsim/engine/physics_world.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "support/files.h"
#include "support/hand_power.h"

namespace uavsim::engine {
namespace {

using testing::ReadFile;

constexpr double kG = 9.80665;
constexpr double kDt = 1.0 / 240.0;
// The default preset's P(0) and P(20 m/s) as docs/model.md prints them, two decimals; half a unit
// in the last place is their tolerance.
constexpr double kHoverW = 128.92;
constexpr double kCruiseW = 168.56;
constexpr double kPrintedW = 0.005;

/// The paper scenario with `overrides` and no charging: the flight core alone.
Scenario FlightOnly(std::vector<ScenarioOverride> overrides = {}) {
  overrides.push_back({"scheduler.policy", "none"});
  return LoadPaperScenario(overrides);
}

/// One UAV with no air drag, for the closed forms.
Scenario DraglessSingleUav(const std::string& waypoints = "[[[600, 600]]]") {
  return FlightOnly({{"fleet.waypoints_m", waypoints},
                            {"vehicle.drag_linear", "[0, 0, 0]"},
                            {"vehicle.drag_quadratic", "[0, 0, 0]"}});
}

/// Semi-implicit Euler (Bullet's integrator) under constant acceleration a from rest:
/// v_n = n a dt, x_n = a dt^2 n (n + 1) / 2.
double DiscreteDisplacement(double a, int n) { return a * kDt * kDt * n * (n + 1) / 2.0; }

struct Body {
  PhysicsWorld world;
  vehicles::RotorSet rotors;
  int handle;
  explicit Body(const Scenario& s, const Eigen::Vector3d& p0)
      : world(s.simulation.gravity_mps2, kDt, s.map, s.towers), rotors(s.airframe, kDt) {
    vehicles::BodyState initial;
    initial.p_W = p0;
    handle = world.AddQuadrotor(s.airframe, initial);
  }
  void Step() {
    world.ApplyWrench(handle, rotors.Step(world.State(handle)));
    world.Step();
  }
};

TEST(ClosedForm, FreeFallWithMotorsStopped) {
  const Scenario s = DraglessSingleUav();
  Body body(s, {600, 600, 100});
  const int steps = 2 * 240;  // 2 s: 19.6 m of fall, still far above the ground
  for (int n = 1; n <= steps; ++n) {
    body.Step();
    const double z = body.world.State(body.handle).p_W.z();
    // Against the discrete closed form: only rounding separates them.
    ASSERT_NEAR(z, 100.0 - DiscreteDisplacement(kG, n), 1e-9) << "step " << n;
  }
  const double t = steps * kDt;
  const vehicles::BodyState end = body.world.State(body.handle);
  // Against the continuous one: semi-implicit Euler leads it by g dt t / 2 (0.041 m at 2 s).
  EXPECT_NEAR(end.p_W.z(), 100.0 - 0.5 * kG * t * t, 0.5 * kG * kDt * t + 1e-9);
  EXPECT_NEAR(end.v_W.z(), -kG * t, 1e-9);
  EXPECT_LT((end.p_W.head<2>() - Eigen::Vector2d(600, 600)).norm(), 1e-12);  // straight down
}

TEST(ClosedForm, TakeOffAtTwoGAcceleratesAtOneG) {
  const Scenario s = DraglessSingleUav();
  Body body(s, {600, 600, 50});
  // Rotor speed for a total thrust of 2 m g, set without lag so thrust is constant from t = 0.
  const double w = std::sqrt(2.0 * s.airframe.mass_kg * kG / (4.0 * s.airframe.thrust_coeff));
  body.rotors.SetSpeeds({w, w, w, w});
  const int steps = 240;
  for (int n = 1; n <= steps; ++n) {
    body.Step();
    ASSERT_NEAR(body.world.State(body.handle).p_W.z(), 50.0 + DiscreteDisplacement(kG, n), 1e-8)
        << "step " << n;  // thrust - weight = m g: net upward acceleration g
  }
  const vehicles::BodyState end = body.world.State(body.handle);
  EXPECT_NEAR(end.v_W.z(), kG * steps * kDt, 1e-8);
  EXPECT_LT(end.w_B.norm(), 1e-9);  // balanced rotors: no rotation at all
  EXPECT_NEAR(body.rotors.TotalThrust(), 2.0 * s.airframe.mass_kg * kG, 1e-9);
}

TEST(ClosedForm, HoverHoldsThrustAtWeightWithoutDrift) {
  const Scenario s = FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"}});
  Simulation sim(s);
  const Eigen::Vector3d start = sim.uavs()[0].body.p_W;
  double worst_drift = 0.0;
  double worst_thrust_error = 0.0;
  for (int second = 1; second <= 120; ++second) {
    sim.RunUntil(second);
    const UavState& u = sim.uavs()[0];
    worst_drift = std::max(worst_drift, (u.body.p_W - start).norm());
    worst_thrust_error = std::max(worst_thrust_error, std::abs(u.thrust_n - s.airframe.mass_kg * kG));
  }
  // At rest nothing disturbs the vehicle; what is left is rounding in the loop (measured: no drift
  // at all, the thrust within 3e-16 of m g). The bounds leave rounding room, not a bias's.
  EXPECT_LT(worst_drift, 1e-9);
  EXPECT_LT(worst_thrust_error, 1e-12 * s.airframe.mass_kg * kG);
  EXPECT_EQ(sim.uavs()[0].mode, FlightMode::kSurvey);
  // Hover drains P(0) exactly: 120 s of 128.92 W.
  const double used = s.battery.capacity_j() - sim.uavs()[0].battery.energy_j;
  EXPECT_NEAR(used, kHoverW * 120.0, kPrintedW * 120.0);
}

TEST(Wind, AHoveringUavInASteadyWindHoldsItsPositionAndDrawsThePowerOfItsAirspeed) {
  // A steady 20 m/s from the west: the UAV leans into it and stays over its waypoint, and its
  // rotors work at 20 m/s through the air: the paper's P(20) = 168.56 W, not hover's 128.92 W.
  const Scenario s = FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"}, {"weather.wind_mps", "[20, 0, 0]"}});
  Simulation sim(s);
  const Eigen::Vector3d start = sim.uavs()[0].body.p_W;
  sim.RunUntil(60.0);  // the velocity loop's integral takes up the drag the feed-forward misses
  double worst_drift = 0.0, worst_power_error = 0.0;
  for (int k = 0; k < 240 * 60; ++k) {
    sim.Step();
    const UavState& u = sim.uavs()[0];
    worst_drift = std::max(worst_drift, (u.body.p_W - start).norm());
    worst_power_error = std::max(worst_power_error, std::abs(u.power_w - kCruiseW));
  }
  // The integral's 2 m/s^2 bound leaves 0.76 of the drag's 2.76 m/s^2 to the proportional
  // terms: about 0.47 m downwind, worked out from the gains.
  EXPECT_LT(worst_drift, 0.6);
  EXPECT_GT(sim.uavs()[0].body.p_W.x(), start.x() + 0.3);  // downwind of the waypoint
  EXPECT_LT(worst_power_error, kPrintedW + 0.01);  // still: the ground speed is millimetres a second
  EXPECT_EQ(sim.uavs()[0].wind_W, Eigen::Vector3d(20, 0, 0));
}

TEST(Wind, AHeadwindBeyondTheAirframesReachIsReportedNotSilentlyStalled) {
  // 40 m/s from the east: the tilt limit holds the airspeed to 32.5 m/s, so the UAV is blown west
  // off its waypoint at about 7.5 m/s however it leans, and the run says so once it has made no
  // way for 30 s.
  const Scenario s = FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"}, {"weather.wind_mps", "[-40, 0, 0]"}});
  Simulation sim(s);
  sim.RunUntil(120.0);
  ASSERT_EQ(sim.headwind_stalls().size(), 1u);  // once, until it makes way again
  const HeadwindStall& h = sim.headwind_stalls().front();
  EXPECT_EQ(h.uav, 0);
  EXPECT_GE(h.t_s, 30.0);
  EXPECT_LT(h.t_s, 40.0);
  EXPECT_GT(h.distance_m, 150.0);
  EXPECT_EQ(h.wind_W, Eigen::Vector3d(-40, 0, 0));
  const UavState& u = sim.uavs()[0];
  EXPECT_EQ(u.mode, FlightMode::kSurvey);
  EXPECT_LT(u.body.p_W.x(), 600.0 - 500.0);  // 120 s of it
}

TEST(ClosedForm, TheDrivetrainDrawsRotorPowerOverItsEfficiencyPlusThePayload) {
  const Scenario s = FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"},
                                 {"vehicle.drivetrain_efficiency", "0.7"},
                                 {"vehicle.payload_w", "20"}});
  Simulation sim(s);
  sim.RunUntil(120.0);
  // Hover: 128.92 W of rotor power is 128.92 / 0.7 + 20 = 204.17 W from the battery, what
  // telemetry records, and the scheduler's epoch model is handed the same.
  const double battery_w = kHoverW / 0.7 + 20.0;
  EXPECT_NEAR(sim.uavs()[0].power_w, battery_w, kPrintedW / 0.7);
  const double used = s.battery.capacity_j() - sim.uavs()[0].battery.energy_j;
  EXPECT_NEAR(used, battery_w * 120.0, kPrintedW / 0.7 * 120.0);
  EXPECT_NEAR(sim.Snapshot(1).power.hover_w, battery_w, kPrintedW / 0.7);
  EXPECT_NEAR(sim.Snapshot(1).power.cruise_w, kCruiseW / 0.7 + 20.0, kPrintedW / 0.7);
}

TEST(ClosedForm, EnergyOverAConstantSpeedLegIsPowerTimesTime) {
  // A 4.8 km straight leg on a 5 km map: about 230 s at cruise speed.
  const Scenario s = FlightOnly({{"map.size_m", "5000"},
                                        {"towers.positions_m", "[]"},
                                        {"fleet.epoch_s", "300"},
                                        {"fleet.waypoints_m", "[[[100, 2500]], [[4900, 2500]]]"}});
  Simulation sim(s);
  const double t0 = 330.0, t1 = 500.0;  // well after the acceleration, well before braking
  sim.RunUntil(t0);
  const double e0 = sim.uavs()[0].battery.energy_j;
  double min_speed = 1e9, max_speed = 0.0;
  while (sim.time_s() < t1) {
    sim.Step();
    min_speed = std::min(min_speed, sim.uavs()[0].body.horizontal_speed());
    max_speed = std::max(max_speed, sim.uavs()[0].body.horizontal_speed());
  }
  const double used = e0 - sim.uavs()[0].battery.energy_j;
  const double expected = kCruiseW * (t1 - t0);
  // The speed stays within 0.01 m/s of 20 m/s (below; 0.0007 m/s measured), where dP/dV is about
  // 10 W per m/s: 0.1 W at most, 6e-4 of the power, and the printed P's two decimals (2.3e-5 of
  // the energy measured all told).
  EXPECT_NEAR(used, expected, 6e-4 * expected + kPrintedW * (t1 - t0));
  EXPECT_GT(min_speed, 19.99);  // it really was a constant-speed leg
  EXPECT_LT(max_speed, 20.01);
}

TEST(ClosedForm, ThrustCoupledPowerChargesForManoeuvres) {
  // The same 500 m leg, with W fixed at m g and with W the actual rotor thrust T of each tick.
  struct Energies {
    double hover = 0.0;       // drawn over the 60 s hover before the leg [J]
    double accel = 0.0;       // drawn over the 5 s acceleration at its start [J]
    double hand_accel = 0.0;  // the paper's equation by hand at each tick's speed and thrust [J]
  };
  auto energies = [](const char* coupled) {
    const Scenario s = FlightOnly({{"fleet.epoch_s", "60"},
                                   {"fleet.waypoints_m", "[[[100, 600]], [[600, 600]]]"},
                                   {"power.thrust_coupled", coupled}});
    Simulation sim(s);
    sim.RunUntil(60.0);
    Energies e;
    const double after_hover = sim.uavs()[0].battery.energy_j;
    e.hover = s.battery.capacity_j() - after_hover;
    for (int n = 0; n < 5 * 240; ++n) {
      sim.Step();
      const UavState& u = sim.uavs()[0];
      e.hand_accel += (testing::HandPower(u.body.horizontal_speed(), u.thrust_n,
                                          testing::HandInducedVelocity(u.thrust_n)) +
                       s.airframe.mass_kg * kG * std::max(u.body.v_W.z(), 0.0)) *
                      kDt;
    }
    e.accel = after_hover - sim.uavs()[0].battery.energy_j;
    return e;
  };
  const Energies plain = energies("false");
  const Energies coupled = energies("true");
  // In a still hover the thrust is m g, so both modes agree (measured: to the last bit).
  EXPECT_NEAR(coupled.hover, plain.hover, 1e-12 * plain.hover);
  // Tick by tick the coupled drain is P(V) with W = T and v_0 = sqrt(T / (2 rho A)), plus m g v_z
  // while climbing (docs/model.md): only rounding separates the two sums.
  EXPECT_NEAR(coupled.accel, coupled.hand_accel, 1e-9 * coupled.hand_accel);
  // Accelerating at 4 m/s^2 needs up to 15 % more thrust than m g; induced power grows as
  // T^(3/2), so the coupled mode pays 3.4 % more over the acceleration (measured). The band
  // leaves room for a retuned acceleration limit (+-40 % of the extra), not for a wrong law.
  EXPECT_GT(coupled.accel, 1.02 * plain.accel);
  EXPECT_LT(coupled.accel, 1.05 * plain.accel);
}

TEST(ClosedForm, AThrustCoupledClimbPaysTheWorkAgainstGravity) {
  // The first charging trip's climb from its panel back to the layer, at up to 5 m/s.
  const Scenario s = LoadPaperScenario({{"power.thrust_coupled", "true"}});
  Simulation sim(s);
  const double weight = s.airframe.mass_kg * kG;
  const std::size_t n = sim.uavs().size();
  int climber = -1;
  double z0 = 0.0, z1 = 0.0, beyond_level_j = 0.0, rise_m = 0.0;
  std::vector<double> energy(n), z(n);
  while (sim.time_s() < 1800.0) {
    for (std::size_t j = 0; j < n; ++j) {
      energy[j] = sim.uavs()[j].battery.energy_j;
      z[j] = sim.uavs()[j].body.p_W.z();
    }
    sim.Step();
    if (climber < 0) {
      for (std::size_t j = 0; j < n && climber < 0; ++j) {
        if (sim.uavs()[j].trip.phase == TripPhase::kClimbing) climber = static_cast<int>(j), z0 = z[j];
      }
      if (climber < 0) continue;
    }
    const UavState& u = sim.uavs()[climber];
    if (u.trip.phase != TripPhase::kClimbing) break;
    // What the battery gave beyond level flight at this tick's thrust (the paper's equation by hand).
    beyond_level_j += energy[climber] - u.battery.energy_j -
                      testing::HandPower(u.body.horizontal_speed(), u.thrust_n,
                                         testing::HandInducedVelocity(u.thrust_n)) * kDt;
    rise_m += std::max(u.body.v_W.z(), 0.0) * kDt;
    z1 = u.body.p_W.z();
  }
  ASSERT_GE(climber, 0) << "no UAV climbed off a panel in 1,800 s";
  // The climb rises from the panel to the approach point: tens of metres, not a hop.
  EXPECT_GT(z1 - z0, 20.0);
  // Beyond level flight the battery gave exactly m g v_z while climbing (rounding apart)...
  EXPECT_NEAR(beyond_level_j, weight * rise_m, 1e-9 * weight * rise_m);
  // ...which over a climb that never sinks is the work against gravity, m g (z1 - z0): Bullet's
  // semi-implicit step moves each tick by v dt of its new velocity, so the sum is the rise
  // itself (27.8 m here, equal to 1.3e-12 of it; 0.5 % leaves room for an overshoot's dip, and
  // still fails T v_z, 5.6 % more).
  EXPECT_NEAR(beyond_level_j, weight * (z1 - z0), 0.005 * weight * (z1 - z0));
}

TEST(Flight, EveryUavReachesEveryWaypointAndSettles) {
  // A battery large enough for 100 minutes, so every epoch is flown.
  const Scenario s = FlightOnly({{"battery.capacity_mah", "100000"}});
  Simulation sim(s);
  const int m = s.uav_count();
  std::vector<double> max_speed(m, 0.0);
  for (int k = 0; k < s.plan.epochs(); ++k) {
    std::vector<double> settled_at(m, -1.0);
    const double epoch_end = (k + 1) * s.plan.epoch_s;
    while (sim.time_s() < epoch_end - 1e-9) {
      sim.RunUntil(sim.time_s() + 1.0);
      for (const UavState& u : sim.uavs()) {
        max_speed[u.id] = std::max(max_speed[u.id], u.body.horizontal_speed());
        const double err = (u.body.p_W - s.plan.Waypoint(k, u.id)).norm();
        if (err < 2.0 && settled_at[u.id] < 0.0) settled_at[u.id] = sim.time_s();
        if (err >= 2.0) settled_at[u.id] = -1.0;  // left the 2 m ball again: not settled
      }
    }
    for (const UavState& u : sim.uavs()) {
      const double err = (u.body.p_W - s.plan.Waypoint(k, u.id)).norm();
      EXPECT_GE(settled_at[u.id], 0.0) << "UAV " << u.id << " epoch " << k + 1;
      EXPECT_LT(err, 0.05) << "UAV " << u.id << " epoch " << k + 1;  // settled at epoch end
      EXPECT_LT(u.body.v_W.norm(), 0.05) << "UAV " << u.id << " epoch " << k + 1;
    }
  }
  for (int j = 0; j < m; ++j) {
    // The velocity loop overshoots its 20 m/s command by under 1 %.
    EXPECT_LT(max_speed[j], 1.01 * s.cruise_speed_mps) << "UAV " << j;
  }
  EXPECT_EQ(sim.uavs_alive(), m);
  EXPECT_TRUE(sim.uav_collisions().empty());
  EXPECT_TRUE(sim.numerical_faults().empty());
}

TEST(Flight, EmptyBatteryStopsTheMotorsAndTheFallEndsDead) {
  // 5 mAh at 17.4 V = 313 J: empty after about 2.4 s of hover.
  const Scenario s = FlightOnly({{"fleet.waypoints_m", "[[[600, 600]]]"},
                                        {"battery.capacity_mah", "5"}});
  Simulation sim(s);
  double empty_at = -1.0;
  while (sim.time_s() < 30.0 && sim.uavs()[0].mode != FlightMode::kDead) {
    sim.Step();
    const UavState& u = sim.uavs()[0];
    if (u.mode == FlightMode::kFalling && empty_at < 0.0) {
      empty_at = sim.time_s();
    } else if (u.mode == FlightMode::kFalling) {  // after the tick that drew the last joule
      EXPECT_EQ(u.battery.energy_j, 0.0);
      EXPECT_EQ(u.power_w, 0.0);
    }
  }
  const UavState& u = sim.uavs()[0];
  // Within two ticks of E / P(0) = 313.2 J / 128.92 W = 2.43 s (the printed P(0)'s rounding moves
  // it by 1e-4 s).
  EXPECT_NEAR(empty_at, s.battery.capacity_j() / kHoverW, 2.0 * kDt);
  ASSERT_EQ(u.mode, FlightMode::kDead);
  EXPECT_GT(u.death_time_s, empty_at + 3.0);  // a 100 m fall takes several seconds
  EXPECT_LT(u.body.p_W.z(), s.airframe.collision_box_m.z());  // it lies on the ground
  EXPECT_EQ(sim.uavs_alive(), 0);
  EXPECT_DOUBLE_EQ(sim.first_death_s(), u.death_time_s);
  // Once dead it stays dead and still.
  const Eigen::Vector3d rest = u.body.p_W;
  sim.RunUntil(sim.time_s() + 5.0);
  EXPECT_EQ(sim.uavs()[0].mode, FlightMode::kDead);
  EXPECT_EQ(sim.uavs()[0].body.p_W, rest);
}

TEST(Determinism, SameScenarioAndSeedGiveByteIdenticalTelemetry) {
  // Short epochs so the two minutes include cruising, braking and hovering.
  const Scenario s = FlightOnly({{"fleet.epoch_s", "40"}, {"scenario.seed", "7"}});
  const testing::ScratchDir dir("determinism");
  RunOptions a{dir / "a", 120.0};
  RunOptions b{dir / "b", 120.0};
  RunToFolder(s, a);
  RunToFolder(s, b);
  const std::string ta = ReadFile(a.out_dir / "telemetry.csv");
  EXPECT_GT(ta.size(), 100000u);  // 121 s x 10 UAVs of rows: a real comparison
  EXPECT_EQ(ta, ReadFile(b.out_dir / "telemetry.csv"));
  EXPECT_EQ(ReadFile(a.out_dir / "scenario.toml"), ReadFile(b.out_dir / "scenario.toml"));
}

}  // namespace
}  // namespace uavsim::engine
