// Shared altitude layers at scale: a dense generated fleet flies, charges and never collides.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {
namespace {

// 200 UAVs on the paper's 1.25 km map, all on ONE altitude layer, 20 towers of 5 panels, and the
// nearest-tower policy, which sends a UAV to every free panel each epoch: the densest traffic at
// the towers a fleet of this size can make. Without the separation rule this scenario has five
// UAV collisions in its 600 s (measured); scripts/mutants has a mutant that turns the rule off.
Scenario DenseScenario(const std::string& fleet = "epochs = 2\nepoch_s = 300.0\nlayers = 1\n",
                       const std::string& policy = "nearest", const std::string& more = "") {
  return LoadScenarioText("[fleet]\ntrajectory = \"random\"\nuavs = 200\n" + fleet +
                              "[towers]\nlayout = \"grid\"\ncount = 20\npanels = 5\n"
                              "[scheduler]\npolicy = \"" + policy + "\"\n" + more,
                          "dense.toml");
}

TEST(SharedLayers, ADenseFleetOnOneLayerFliesChargesAndNeverCollides) {
  Simulation sim(DenseScenario());
  sim.RunUntil(600.0);
  EXPECT_TRUE(sim.uav_collisions().empty()) << sim.uav_collisions().size() << " collisions, the first at t = "
                                           << sim.uav_collisions().front().t_s << " s";
  EXPECT_TRUE(sim.numerical_faults().empty());
  EXPECT_EQ(sim.uavs_alive(), 200);
  // The rule was at work, and the towers saw their traffic: two epochs of 100 panels.
  EXPECT_GT(sim.separation_conflicts(), 1000);
  int landings = 0;
  for (const UavState& u : sim.uavs()) landings += u.charging_sessions;
  EXPECT_EQ(landings, 200);
}

// The same fleet on three layers, half charged, staying on its panels to the epoch's end, under
// random matchings (comp3): at each of the three boundaries the decision keeps some UAVs where they
// are, sends others elsewhere (they lift straight up off their panels first) and lands new ones
// beside them, while the panels empty one by one.
TEST(SharedLayers, PanelsFullAtEveryEpochBoundaryAreLeftAndTakenWithoutACollision) {
  Simulation sim(DenseScenario("epochs = 4\nepoch_s = 150.0\nlayers = 3\ninitial_soc = 0.5\n", "comp3",
                               "[charging]\ndeparture = \"when_full\"\n"));
  int kept = 0;
  std::vector<bool> lifted(sim.uavs().size(), false);
  std::vector<bool> on_panel_before(sim.uavs().size(), false);
  std::vector<bool> lifting_before(sim.uavs().size(), false);
  std::vector<Eigen::Vector2d> lift_from(sim.uavs().size(), Eigen::Vector2d::Zero());
  double max_sway_m = 0.0;
  while (sim.time_s() < 600.0) {
    // The step that starts at an epoch boundary makes the decision.
    const long tick = std::lround(sim.time_s() * sim.scenario().simulation.physics_hz);
    const bool boundary_next = tick > 0 && tick % (150 * sim.scenario().simulation.physics_hz) == 0;
    sim.Step();
    for (const UavState& u : sim.uavs()) {
      const bool lifting = u.trip.phase == TripPhase::kLifting;
      if (lifting && !lifting_before[u.id]) lift_from[u.id] = u.body.p_W.head<2>();
      if (lifting) {
        lifted[u.id] = true;
        // Straight up: within the position loop's sway of where the lift began.
        max_sway_m = std::max(max_sway_m, (u.body.p_W.head<2>() - lift_from[u.id]).norm());
      }
      lifting_before[u.id] = lifting;
      if (boundary_next && on_panel_before[u.id] && u.trip.phase == TripPhase::kOnPanel) ++kept;
      on_panel_before[u.id] = u.trip.phase == TripPhase::kOnPanel;
    }
  }
  EXPECT_TRUE(sim.uav_collisions().empty()) << sim.uav_collisions().size() << " collisions, the first at t = "
                                           << sim.uav_collisions().front().t_s << " s";
  EXPECT_TRUE(sim.numerical_faults().empty());
  EXPECT_EQ(sim.uavs_alive(), 200);
  EXPECT_GT(kept, 0);
  EXPECT_GT(std::count(lifted.begin(), lifted.end(), true), 0);
  EXPECT_LT(max_sway_m, 0.5);
}

}  // namespace
}  // namespace uavsim::engine
