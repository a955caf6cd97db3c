// Energy beyond the paper in whole flights (docs/model.md sections 6 and 8): an ECM battery's
// emergency landing at its reserve, CC-CV charging on a real panel, and uploads that take time.
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {
namespace {

// One UAV hovering at its waypoint with no charging, started at `soc`.
Scenario Hovering(const std::string& model, double soc) {
  return LoadPaperScenario({{"towers.positions_m", "[[600, 600]]"},
                            {"fleet.waypoints_m", "[[[300, 300]], [[300, 300]]]"},
                            {"fleet.initial_soc", std::to_string(soc)},
                            {"battery.model", "\"" + model + "\""},
                            {"scheduler.policy", "none"}});
}

TEST(Emergency, AnEcmUavAtItsReserveLandsWhereItIsAndStaysAlive) {
  // From 8 % a hover of 128.9 W reaches the 5 % reserve in about 70 s; the 91 m descent then
  // takes about half a minute, 4 kJ of the 16 kJ left.
  const Scenario s = Hovering("ecm", 0.08);
  Simulation sim(s);
  const UavState& u = sim.uavs()[0];
  double emergency_at = -1.0, grounded_at = -1.0;
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  while (sim.time_s() < 400.0) {
    sim.Step();
    if (emergency_at < 0.0 && u.mode == FlightMode::kEmergency) {
      emergency_at = sim.time_s();
      from = u.body.p_W.head<2>();
      // It turned back at the reserve: at 5 % of the stored energy, or just below.
      EXPECT_LE(u.battery.state_of_charge(), s.charging.reserve_fraction);
      EXPECT_GT(u.battery.state_of_charge(), s.charging.reserve_fraction - 1e-4);
      EXPECT_GT(u.battery.voltage_v, s.battery.cutoff_v);
    }
    if (grounded_at < 0.0 && u.mode == FlightMode::kGrounded) grounded_at = sim.time_s();
    ASSERT_NE(u.mode, FlightMode::kDead) << "t = " << sim.time_s();
  }
  ASSERT_GT(emergency_at, 40.0);
  ASSERT_GT(grounded_at, emergency_at + 15.0);  // 91 m at up to 5 m/s, the last 3 m at 1 m/s
  EXPECT_LT(grounded_at, emergency_at + 60.0);
  // Down where it was, resting on the ground, its motors stopped and energy left.
  EXPECT_LT((u.body.p_W.head<2>() - from).norm(), 0.5);
  EXPECT_NEAR(u.body.p_W.z(), 0.5 * s.airframe.collision_box_m.z(), 0.02);
  EXPECT_EQ(u.power_w, 0.0);
  EXPECT_EQ(u.battery.current_a, 0.0);
  EXPECT_GT(u.battery.energy_j, 0.02 * u.battery.capacity_j);
  EXPECT_EQ(sim.emergency_landings(), 1);
  EXPECT_EQ(sim.uavs_alive(), 1);
  EXPECT_FALSE(sim.Snapshot(0).uavs[0].alive);  // out of service: never scheduled again
}

TEST(Endurance, TheRealisticPresetHoversForTheAirframesRatedHalfHour) {
  // The realistic preset's drivetrain (0.8, 8 W) and ECM pack in still air: 128.92 / 0.8 + 8 =
  // 169.15 W at the terminals sags the pack to its 13.2 V cut-off after 1,653 s (the circuit's
  // equations stepped by hand at 1/240 s), 27.6 minutes: within 10 % of the Phantom 4 Pro's rated
  // 30 minutes (docs/model.md section 6, "Drivetrain").
  const Scenario s = LoadBuiltinScenario("realistic", {{"towers.positions_m", "[[600, 600]]"},
                                                       {"fleet.waypoints_m", "[[[300, 300]], [[300, 300]], [[300, 300]]]"},
                                                       {"weather.wind_mps", "[0, 0, 0]"},
                                                       {"weather.turbulence", "none"},
                                                       {"weather.gust_mps", "0"},
                                                       {"scheduler.policy", "none"}});
  Simulation sim(s);
  while (sim.time_s() < 1800.0 && sim.uavs()[0].mode != FlightMode::kEmergency) sim.Step();
  const UavState& u = sim.uavs()[0];
  ASSERT_EQ(u.mode, FlightMode::kEmergency);
  EXPECT_NEAR(sim.time_s(), 1653.4, 2.0);  // the hover's power wavers by milliwatts
  EXPECT_LT(u.battery.voltage_v, 13.2);
  EXPECT_NEAR(sim.time_s() / 1800.0, 1.0, 0.10);
  EXPECT_NEAR(u.power_w, 169.15, 0.01);
}

TEST(Emergency, TheIdealStoreFliesOnToEmptyAndFalls) {
  // The paper's battery has no reserve landing: from 1 % it hovers to 0 J and falls.
  const Scenario s = Hovering("ideal", 0.01);
  Simulation sim(s);
  sim.RunUntil(60.0);
  EXPECT_EQ(sim.uavs()[0].mode, FlightMode::kDead);
  EXPECT_EQ(sim.emergency_landings(), 0);
}

TEST(Emergency, TheCutOffVoltageUnderLoadAlsoLands) {
  // From 50 % (OCV 15.21 V) the hover's 8.8 A sags the terminals by R0 I = 0.38 V at once and
  // by the RC pair's I R1 (1 - e^(-t / 131 s)) more, while the OCV falls with the charge: 14.6 V
  // after 67.06 s (the circuit's equations stepped by hand at 1/240 s at a steady 128.92 W), long
  // before the 5 % reserve.
  Scenario s = Hovering("ecm", 0.5);
  s.battery.cutoff_v = 14.6;
  Simulation sim(s);
  while (sim.time_s() < 1500.0 && sim.uavs()[0].mode != FlightMode::kEmergency) sim.Step();
  const UavState& u = sim.uavs()[0];
  ASSERT_EQ(u.mode, FlightMode::kEmergency);
  EXPECT_LT(u.battery.voltage_v, 14.6);
  EXPECT_GT(u.battery.voltage_v, 14.6 - 1e-3);  // the first step below it
  EXPECT_NEAR(sim.time_s(), 67.06, 0.5);  // the hover's power wavers by milliwatts
  EXPECT_GT(u.battery.state_of_charge(), 0.4);
}

// The paper scenario with `extra` overrides.
Scenario Paper(std::vector<ScenarioOverride> extra) { return LoadPaperScenario(extra); }

TEST(Charging, CcCvHoldsTheKneeAndEndsAtTheCutOffCurrent) {
  // One UAV from 95 % on a panel of 121.5 W: the 5.87 A limit binds, then 16.4 V holds while the
  // current tapers, and charging ends ("landed") when it falls below 0.29 A.
  const Scenario s = LoadPaperScenario({{"towers.positions_m", "[[600, 600]]"},
                                        {"fleet.waypoints_m", "[[[400, 600]], [[400, 600]]]"},
                                        {"fleet.epoch_s", "1200"},
                                        {"fleet.initial_soc", "0.95"},
                                        {"battery.model", "\"ecm\""},
                                        {"charging.profile", "\"cccv\""},
                                        {"charging.departure", "\"when_full\""},
                                        {"scheduler.policy", "comp1"}});
  Simulation sim(s);
  const UavState& u = sim.uavs()[0];
  bool cc = false, cv = false, landed = false;
  double last_current = 0.0;
  while (sim.time_s() < 1200.0 && !landed) {
    sim.Step();
    // The landing step itself still drew the flight's current.
    if (u.mode == FlightMode::kCharging && u.battery.current_a < 0.0) {
      const double charging_a = -u.battery.current_a;
      if (std::abs(charging_a - 5.87) < 1e-9) {
        EXPECT_FALSE(cv) << "back to CC after the knee at t = " << sim.time_s();
        cc = true;
      } else {
        EXPECT_NEAR(u.battery.voltage_v, 16.4, 1e-9) << "t = " << sim.time_s();
        if (cv) {
          EXPECT_LE(charging_a, last_current + 1e-12);  // the taper only falls
        }
        cv = true;
        last_current = charging_a;
      }
    }
    if (cv && u.mode == FlightMode::kLanded) landed = true;
  }
  EXPECT_TRUE(cc);
  EXPECT_TRUE(cv);
  ASSERT_TRUE(landed);
  EXPECT_LT(last_current, 0.29 + 0.01);
  EXPECT_GT(last_current, 0.29);
  EXPECT_GT(u.battery.soc, 0.97);  // CV at 4.1 V a cell fills Chen's cell nearly to its 4.103 V
}

TEST(Charging, TheCouplingScalesThePowerByTheLandingOffset) {
  // The same trip with a half-power offset: the power received is 121.5 W times 1 / (1 + (d /
  // d_half)^2) for the landing's offset d.
  auto trip = [](std::vector<ScenarioOverride> extra) {
    std::vector<ScenarioOverride> o = {{"towers.positions_m", "[[600, 600]]"},
                                       {"fleet.waypoints_m", "[[[400, 600]], [[400, 600]]]"},
                                       {"fleet.initial_soc", "0.5"},
                                       {"scheduler.policy", "comp1"}};
    o.insert(o.end(), extra.begin(), extra.end());
    return LoadPaperScenario(o);
  };
  const Scenario s = trip({{"charging.half_power_offset_m", "0.05"}});
  Simulation sim(s);
  const UavState& u = sim.uavs()[0];
  while (u.mode != FlightMode::kCharging && sim.time_s() < 600.0) sim.Step();
  ASSERT_EQ(u.mode, FlightMode::kCharging);
  const double offset = (u.body.p_W - s.towers[0].PanelTop(0)).head<2>().norm();
  const double e0 = u.battery.energy_j;
  for (int k = 0; k < 240 * 10; ++k) sim.Step();
  const double expected_w = 121.5 / (1.0 + (offset / 0.05) * (offset / 0.05));
  EXPECT_NEAR((u.battery.energy_j - e0) / 10.0, expected_w, 1e-6 * 121.5);
  EXPECT_DOUBLE_EQ(u.trip.coupling, 1.0 / (1.0 + (offset / 0.05) * (offset / 0.05)));
}

TEST(Uploads, ALandedUavUploadsForBytesOverTheRate) {
  // 0.5 Mbit/s: a 4-frame content of 150,528 B frames takes 9.6 s. Each content reaches the
  // tower when its bytes and those before it on board are sent, within a physics step.
  const double mbps = 0.5, dt = 1.0 / 240.0;
  const Scenario s = Paper({{"towers.upload_mbps", std::to_string(mbps)}});
  Simulation sim(s);
  std::map<int, double> landed_at;                 // by UAV, the last landing
  std::map<int, std::vector<int>> board_at_landing;  // what it carried then
  int checked = 0;
  std::vector<TripPhase> phase(sim.uavs().size(), TripPhase::kNone);
  while (sim.time_s() < 1200.0) {
    sim.Step();
    for (const UavState& u : sim.uavs()) {
      if (u.trip.phase == TripPhase::kOnPanel && phase[u.id] != TripPhase::kOnPanel) {
        landed_at[u.id] = sim.time_s();
        board_at_landing[u.id] = u.buffer;
      }
      phase[u.id] = u.trip.phase;
    }
  }
  for (const auto& [uav, board] : board_at_landing) {
    double bytes = 0.0;
    for (int id : board) {
      const world::Content& c = sim.contents()[id];
      bytes += c.frames * s.content.bytes_per_frame;
      if (c.tower < 0) continue;  // still on board when it took off
      EXPECT_NEAR(c.delivered_t_s - landed_at[uav], bytes * 8.0 / (mbps * 1e6), dt) << "content " << id;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5);
  // What reached the towers is what the contents say.
  int frames = 0;
  for (const world::Content& c : sim.contents()) frames += c.tower >= 0 ? c.frames : 0;
  int tower_frames = 0;
  for (const TowerState& t : sim.towers()) tower_frames += t.frames;
  EXPECT_EQ(frames, tower_frames);
}

TEST(Uploads, ATakeOffBeforeTheUploadEndsKeepsTheRestOnBoard) {
  // 2 kbit/s: one frame takes 602 s, longer than any stay on a panel in the first epoch.
  const Scenario s = Paper({{"towers.upload_mbps", "0.002"}});
  Simulation sim(s);
  sim.RunUntil(600.0);
  int kept = 0;
  for (const UavState& u : sim.uavs()) {
    if (u.charging_sessions == 0) continue;
    int frames = 0;
    for (int id : u.buffer) {
      EXPECT_EQ(sim.contents()[id].tower, -1);
      frames += sim.contents()[id].frames;
    }
    EXPECT_EQ(u.buffer_frames, frames);
    kept += !u.buffer.empty();
  }
  EXPECT_GT(kept, 0);
  for (const TowerState& t : sim.towers()) EXPECT_EQ(t.frames, 0);
}

}  // namespace
}  // namespace uavsim::engine
