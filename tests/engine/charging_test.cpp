// Charging trips flown for real: a matched UAV flies to its tower, lands on the panel, uploads,
// charges at P_tx eta_T eta_U up to capacity, takes off and rejoins its trajectory; region events
// and content; whole-run determinism and the paper's policies against each other.
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "support/files.h"

namespace uavsim::engine {
namespace {

using testing::ReadFile;

// One UAV 200 m from a single tower, charged to half; comp1 (energy only) sends it to charge.
Scenario OneUavOneTower(double epoch_s, double initial_soc, const std::string& departure = "in_time") {
  return LoadPaperScenario({{"towers.positions_m", "[[600, 600]]"},
                            {"fleet.waypoints_m", "[[[400, 600]], [[400, 600]]]"},
                            {"fleet.epoch_s", std::to_string(epoch_s)},
                            {"fleet.initial_soc", std::to_string(initial_soc)},
                            {"charging.departure", "\"" + departure + "\""},
                            {"scheduler.policy", "comp1"}});
}

// Steps `sim` until its UAV leaves its panel, and returns that time (-1 if not before `until_s`).
double TakeOffTime(Simulation& sim, double until_s) {
  bool on_panel = sim.uavs()[0].trip.phase == TripPhase::kOnPanel;
  while (sim.time_s() < until_s) {
    sim.Step();
    const bool now = sim.uavs()[0].trip.phase == TripPhase::kOnPanel;
    if (on_panel && !now) return sim.time_s();
    on_panel = now;
  }
  return -1.0;
}

TEST(Charging, TheTripLandsChargesAtTheExpectedRateAndRejoins) {
  const Scenario s = OneUavOneTower(600.0, 0.5);
  Simulation sim(s);
  const double rate_w = 150.0 * 0.9 * 0.9;  // P_tx eta_T eta_U (docs/model.md section 8, charging trips): 121.5 W
  const Eigen::Vector3d panel = s.towers[0].PanelTop(0);
  bool landed = false, charged = false;
  double e_first = 0, t_first = 0, e_last = 0, t_last = 0;
  while (sim.time_s() < 600.0) {
    sim.Step();
    const UavState& u = sim.uavs()[0];
    if (u.mode == FlightMode::kCharging) {
      if (!charged) {
        charged = true;
        e_first = u.battery.energy_j;
        t_first = sim.time_s();
        // On the panel: the hull rests on its top face, at rest.
        EXPECT_NEAR(u.body.p_W.z(), panel.z() + 0.5 * s.airframe.collision_box_m.z(), 0.02);
        EXPECT_LT((u.body.p_W.head<2>() - panel.head<2>()).norm(), 0.5);
      }
      e_last = u.battery.energy_j;
      t_last = sim.time_s();
      landed = true;
    }
  }
  ASSERT_TRUE(landed);
  EXPECT_EQ(sim.decisions().front().decision.matching.size(), 1u);
  // While on the panel the battery gains exactly the charging power (no avionics load here).
  EXPECT_NEAR((e_last - e_first) / (t_last - t_first), rate_w, 1e-6 * rate_w);
  const UavState& u = sim.uavs()[0];
  EXPECT_EQ(u.charging_sessions, 1);
  EXPECT_GT(u.charged_j, 0.5 * rate_w * 600.0);  // it charged for most of the epoch
  // Back on its trajectory by the end of the epoch.
  EXPECT_EQ(u.mode, FlightMode::kSurvey);
  EXPECT_LT((u.body.p_W - s.plan.Waypoint(0, 0)).norm(), 2.0);
  EXPECT_EQ(sim.towers()[0].panel_uav[0], -1);  // panel released
}

TEST(Charging, ChargingStopsAtCapacity) {
  // 0.9 of 367,697 J misses 36,770 J: full after about 300 s of a 1,000 s epoch.
  const Scenario s = OneUavOneTower(1000.0, 0.9);
  Simulation sim(s);
  const double rate_w = 150.0 * 0.9 * 0.9;  // P_tx eta_T eta_U: 121.5 W
  double charging_from_s = -1.0, charging_from_j = 0.0, full_at_s = -1.0;
  while (sim.time_s() < 1000.0) {
    sim.Step();
    const UavState& u = sim.uavs()[0];
    EXPECT_LE(u.battery.energy_j, u.battery.capacity_j);
    if (u.mode == FlightMode::kCharging && charging_from_s < 0.0) {
      charging_from_s = sim.time_s();
      charging_from_j = u.battery.energy_j;
    }
    if (u.mode == FlightMode::kLanded) {
      if (full_at_s < 0.0) full_at_s = sim.time_s();
      EXPECT_EQ(u.battery.energy_j, u.battery.capacity_j);  // capped exactly
    }
  }
  ASSERT_GT(charging_from_s, 0.0);
  ASSERT_GT(full_at_s, charging_from_s);
  // Full when the missing energy has come in at 121.5 W: within a tick of (E - e) / rate.
  EXPECT_NEAR(full_at_s - charging_from_s, (s.battery.capacity_j() - charging_from_j) / rate_w,
              s.simulation.physics_dt_s());
}

TEST(Charging, InTimeLeavesForTheWaypointAndWhenFullStaysUntilTheEpochEnds) {
  // Half charged, 367,697 J x 0.5 is missing: no fill within a 600 s epoch at 121.5 W.
  Simulation in_time(OneUavOneTower(600.0, 0.5, "in_time"));
  const double in_time_s = TakeOffTime(in_time, 600.0);
  // The return to the waypoint 200 m away takes about 30 s with its climb and 15 s margin.
  EXPECT_GT(in_time_s, 500.0);
  EXPECT_LT(in_time_s, 590.0);
  // With when_full the UAV is on its panel at the boundary, matched to the same tower again, and
  // keeps its panel through the second epoch: one landing, charging all the while.
  Simulation when_full(OneUavOneTower(600.0, 0.5, "when_full"));
  EXPECT_LT(TakeOffTime(when_full, 1200.0), 0.0);
  const UavState& u = when_full.uavs()[0];
  EXPECT_EQ(u.trip.phase, TripPhase::kOnPanel);
  EXPECT_EQ(u.charging_sessions, 1);
  EXPECT_EQ(when_full.decisions().size(), 2u);
  EXPECT_EQ(when_full.decisions().back().decision.matching.size(), 1u);
  EXPECT_EQ(when_full.towers()[0].panel_uav[0], 0);
  EXPECT_GT(u.charged_j, in_time.uavs()[0].charged_j + 121.5 * 600.0 * 0.99);
}

TEST(Charging, WhenFullLeavesOnceTheBatteryIsFull) {
  // 0.9 of the capacity: full after about 300 s of a 1,000 s epoch, then off within a control tick.
  const Scenario s = OneUavOneTower(1000.0, 0.9, "when_full");
  Simulation sim(s);
  double full_at_s = -1.0;
  while (sim.time_s() < 1000.0 && full_at_s < 0.0) {
    sim.Step();
    if (sim.uavs()[0].mode == FlightMode::kLanded) full_at_s = sim.time_s();
  }
  ASSERT_GT(full_at_s, 0.0);
  const double left_s = TakeOffTime(sim, 1000.0);
  EXPECT_GT(left_s, full_at_s);
  EXPECT_LE(left_s - full_at_s, s.simulation.control_dt_s() + s.simulation.physics_dt_s());
  sim.RunUntil(1000.0);
  EXPECT_EQ(sim.uavs()[0].mode, FlightMode::kSurvey);  // back over its waypoint
}

TEST(Charging, LandingUploadsEveryContentOnBoard) {
  const Scenario s = OneUavOneTower(600.0, 0.5);
  Simulation sim(s);
  sim.RunUntil(1200.0);
  const TowerState& tower = sim.towers()[0];
  int frames_delivered = 0, contents_delivered = 0;
  for (const world::Content& c : sim.contents()) {
    if (c.tower == 0) {
      frames_delivered += c.frames;
      ++contents_delivered;
      EXPECT_GE(c.delivered_t_s, c.t_s);
    }
  }
  EXPECT_GT(contents_delivered, 0);
  EXPECT_EQ(tower.frames, frames_delivered);
  EXPECT_EQ(tower.contents, contents_delivered);
  // Everything captured is either delivered or still on board.
  EXPECT_EQ(static_cast<int>(sim.contents().size()), contents_delivered + static_cast<int>(sim.uavs()[0].buffer.size()));
}

TEST(Charging, ALateTripEndsAtTheEpochBoundaryAndNoPanelIsShared) {
  // Epochs of 60 s with the tower 420 m away: the prediction (straight lines at 20 m/s) calls the
  // trip feasible, but the real flight with its accelerations, descent and climb cannot finish
  // it in time, so trips are still under way when the next decision comes.
  std::string rows;  // ten epochs over the same two waypoints
  for (int k = 0; k < 10; ++k) rows += std::string(k ? ", " : "") + "[[200, 560], [200, 640]]";
  const Scenario s = LoadPaperScenario({{"towers.positions_m", "[[600, 600]]"},
                                        {"fleet.waypoints_m", "[" + rows + "]"},
                                        {"fleet.epoch_s", "60"},
                                        {"fleet.initial_soc", "0.5"},
                                        {"scheduler.policy", "nearest"}});
  Simulation sim(s);
  while (sim.time_s() < 600.0) {
    sim.Step();
    int on_panel = 0;
    for (const UavState& u : sim.uavs()) on_panel += u.trip.phase == TripPhase::kOnPanel;
    ASSERT_LE(on_panel, 1) << "t = " << sim.time_s();
  }
  int trips = 0;
  for (const DecisionRecord& d : sim.decisions()) trips += static_cast<int>(d.decision.matching.size());
  EXPECT_GE(trips, 5);  // the tower was in demand every epoch
  EXPECT_TRUE(sim.uav_collisions().empty());
  EXPECT_EQ(sim.uavs_alive(), 2);
}

TEST(Content, AHoveringUavCapturesOnArrivalAndEveryPeriod) {
  const Scenario s = LoadPaperScenario({{"fleet.waypoints_m", "[[[610, 610]]]"},
                                        {"towers.positions_m", "[]"},
                                        {"scheduler.policy", "none"}});
  Simulation sim(s);
  sim.RunUntil(599.0);
  // t = 0, 60, ..., 540 s: ten contents of region (4, 4), all on board.
  ASSERT_EQ(sim.contents().size(), 10u);
  for (size_t k = 0; k < sim.contents().size(); ++k) {
    const world::Content& c = sim.contents()[k];
    EXPECT_NEAR(c.t_s, 60.0 * k, s.simulation.control_dt_s());
    EXPECT_EQ(c.region, 44);
    EXPECT_EQ(c.frames, s.content.frames[static_cast<int>(c.state)]);
    EXPECT_EQ(c.tower, -1);
  }
}

/// The summary of a whole paper-scenario run of `policy`.
nlohmann::json PaperRun(const std::string& policy) {
  const testing::ScratchDir dir("paper_" + policy);
  RunToFolder(LoadPaperScenario({{"scheduler.policy", policy}}), {dir.path()});
  return nlohmann::json::parse(ReadFile(dir / "summary.json"));
}

TEST(PaperRuns, Comp1KeepsMoreEnergyAndComp2DeliversFairerData) {
  const nlohmann::json comp1 = PaperRun("comp1");
  const nlohmann::json comp2 = PaperRun("comp2");
  EXPECT_GT(comp1["mean_soc"].get<double>(), comp2["mean_soc"].get<double>());
  EXPECT_GT(comp2["jain_index"].get<double>(), comp1["jain_index"].get<double>());
  EXPECT_EQ(comp1["uav_collisions"].get<int>(), 0);
  EXPECT_EQ(comp2["uav_collisions"].get<int>(), 0);
}

TEST(PaperRuns, ProposedKeepsTheFleetAliveWhereNoChargingLosesIt) {
  const nlohmann::json proposed = PaperRun("proposed");
  const nlohmann::json none = PaperRun("none");
  EXPECT_EQ(none["uavs_alive"].get<int>(), 0);
  EXPECT_EQ(proposed["uavs_alive"].get<int>(), 10);
  EXPECT_TRUE(proposed["first_death_s"].is_null());
  EXPECT_EQ(proposed["uav_collisions"].get<int>(), 0);
  EXPECT_TRUE(proposed["numerical_faults"].empty());
  EXPECT_GT(proposed["frames_delivered"].get<int>(), 0);
}

TEST(PaperRuns, AWholeRunIsByteIdenticalForTheSameSeed) {
  const testing::ScratchDir dir("whole_run_determinism");
  const auto a = dir / "a";
  const auto b = dir / "b";
  const Scenario s = LoadPaperScenario({{"scheduler.policy", "comp3"}, {"scenario.seed", "9"}});
  RunToFolder(s, {a, 1800.0, true});
  RunToFolder(s, {b, 1800.0, true});
  for (const char* file : {"telemetry.csv", "towers.csv", "events.csv", "contents.csv", "scenario.toml",
                           "states/epoch_3.json"}) {
    const std::string text = ReadFile(a / file);
    EXPECT_FALSE(text.empty()) << file;
    EXPECT_EQ(text, ReadFile(b / file)) << file;
  }
  // decisions.csv too, but for its last column: each decision's wall time.
  const auto without_wall_time = [](const std::string& csv) {
    std::string kept;
    std::istringstream in(csv);
    for (std::string row; std::getline(in, row);) kept += row.substr(0, row.rfind(',')) + "\n";
    return kept;
  };
  const std::string decisions = ReadFile(a / "decisions.csv");
  const std::string header = decisions.substr(0, decisions.find('\n'));
  EXPECT_TRUE(header.ends_with(",decide_wall_s")) << header;
  EXPECT_EQ(without_wall_time(decisions), without_wall_time(ReadFile(b / "decisions.csv")));
}

}  // namespace
}  // namespace uavsim::engine
