// Shared altitude layers at scale: a dense generated fleet flies, charges and never collides.
#include <gtest/gtest.h>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {
namespace {

// 200 UAVs on the paper's 1.25 km map, all on ONE altitude layer, 20 towers of 5 panels, and the
// nearest-tower policy, which sends a UAV to every free panel each epoch: the densest traffic at
// the towers a fleet of this size can make. Without the separation rule this scenario has five
// UAV collisions in its 600 s (measured); scripts/mutants has a mutant that turns the rule off.
Scenario DenseScenario() {
  return LoadScenarioText(
      "[fleet]\ntrajectory = \"random\"\nuavs = 200\nepochs = 2\nepoch_s = 300.0\nlayers = 1\n"
      "[towers]\nlayout = \"grid\"\ncount = 20\npanels = 5\n"
      "[scheduler]\npolicy = \"nearest\"\n",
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

}  // namespace
}  // namespace uavsim::engine
