// Generated scenarios through the loader: fleet.trajectory, fleet.uavs / epochs, towers.layout,
// the altitude-layer bound, the built-in city scenario and their messages for bad input.
#include <algorithm>
#include <functional>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "support/scenario_errors.h"

#include "uavsim/engine/scenario.h"

namespace uavsim::engine {
namespace {

using testing::ErrorOf;
using testing::ExpectMentions;

const char* kSmallRandom =
    "[fleet]\ntrajectory = \"random\"\nuavs = 40\nepochs = 3\n"
    "[towers]\nlayout = \"grid\"\ncount = 4\npanels = 2\n";

TEST(CityScenario, IsTheIssuesCity) {
  const Scenario city = LoadBuiltinScenario("city");
  EXPECT_EQ(city.name, "city");
  EXPECT_EQ(city.uav_count(), 1000);
  EXPECT_EQ(city.plan.epochs(), 10);
  EXPECT_EQ(city.plan.duration_s(), 6000.0);
  ASSERT_EQ(city.towers.size(), 100u);
  for (const auto& t : city.towers) EXPECT_EQ(t.panels, 5);
  EXPECT_EQ(city.map.size_m, 12500.0);
  EXPECT_EQ(city.map.regions_per_side, 100);
  EXPECT_EQ(city.charging.departure, scheduler::Departure::kWhenFull);  // long legs: charge to the epoch's end
  EXPECT_EQ(LoadPaperScenario().charging.departure, scheduler::Departure::kInTime);
  // 21 shared layers, 40 m from the lowest to the highest, around the paper's 100 m.
  EXPECT_EQ(city.airspace.layers, 21);
  EXPECT_TRUE(city.airspace.shared_layers);
  const auto [lo, hi] = std::minmax_element(city.plan.altitude_m.begin(), city.plan.altitude_m.end());
  EXPECT_DOUBLE_EQ(*lo, 80.0);
  EXPECT_DOUBLE_EQ(*hi, 120.0);
  EXPECT_EQ(std::set<double>(city.plan.altitude_m.begin(), city.plan.altitude_m.end()).size(), 21u);
  // The towers: a 10 x 10 grid over the area 10,000 uniform waypoints cover, within metres of the
  // whole map (its edges are missed by about 12.5 km / 10,000 on average), so 1,250 m apart at
  // 625 + 1,250 k m; 5 m allows edge gaps up to 50 m.
  std::set<std::pair<int, int>> lattice;
  for (const auto& t : city.towers) {
    const Eigen::Vector2d k = (t.base_xy_m.array() - 625.0) / 1250.0;
    const Eigen::Vector2d nearest = k.array().round();
    EXPECT_LT(((k - nearest) * 1250.0).norm(), 5.0) << t.base_xy_m.transpose();
    lattice.insert({static_cast<int>(nearest.x()), static_cast<int>(nearest.y())});
  }
  EXPECT_EQ(lattice.size(), 100u);
}

TEST(CityScenario, LoadsByNameAndTheNameIsChecked) {
  EXPECT_EQ(LoadScenarioArgument("city").uav_count(), 1000);
  EXPECT_EQ(LoadScenarioArgument("paper").resolved_toml, LoadPaperScenario().resolved_toml);
  EXPECT_EQ(LoadScenarioArgument("").resolved_toml, LoadPaperScenario().resolved_toml);
  ExpectMentions(ErrorOf([] { LoadBuiltinScenario("town"); }), {"'town'", "paper, city"});
  ExpectMentions(ErrorOf([] { LoadScenarioArgument("no_such_file.toml"); }), {"no_such_file.toml", "cannot open"});
}

TEST(GeneratedScenario, TheSeedFixesTheWaypoints) {
  const Scenario a = LoadScenarioText(kSmallRandom, "small.toml");
  const Scenario b = LoadScenarioText(kSmallRandom, "small.toml");
  const Scenario c = LoadScenarioText(kSmallRandom, "small.toml", {ParseOverride("scenario.seed=2")});
  EXPECT_EQ(a.plan.waypoints_xy, b.plan.waypoints_xy);
  EXPECT_NE(a.plan.waypoints_xy, c.plan.waypoints_xy);
  ASSERT_EQ(a.plan.epochs(), 3);
  ASSERT_EQ(a.uav_count(), 40);
  EXPECT_EQ(a.towers.size(), 4u);
}

TEST(GeneratedScenario, ResolvedTomlNamesTheGeneratorNotThePapersTables) {
  const Scenario s = LoadScenarioText("[fleet]\ntrajectory = \"sectors\"\n[towers]\nlayout = \"hex\"\n", "g.toml");
  // The defaults: the paper's 10 UAVs, 10 epochs and 5 towers.
  EXPECT_EQ(s.uav_count(), 10);
  EXPECT_EQ(s.plan.epochs(), 10);
  EXPECT_EQ(s.towers.size(), 5u);
  EXPECT_EQ(s.resolved_toml.find("waypoints_m"), std::string::npos);
  EXPECT_EQ(s.resolved_toml.find("positions_m"), std::string::npos);
  ExpectMentions(s.resolved_toml, {"uavs = 10", "epochs = 10", "count = 5", "trajectory = 'sectors'"});
  const Scenario again = LoadScenarioText(s.resolved_toml, "resolved.toml");
  EXPECT_EQ(again.resolved_toml, s.resolved_toml);
  EXPECT_EQ(again.plan.waypoints_xy, s.plan.waypoints_xy);
  for (std::size_t i = 0; i < s.towers.size(); ++i) EXPECT_EQ(again.towers[i].base_xy_m, s.towers[i].base_xy_m);
}

TEST(GeneratedScenario, TheLayerBoundHoldsAndThePaperKeepsALayerEach) {
  const Scenario s = LoadScenarioText(kSmallRandom, "small.toml");
  EXPECT_EQ(s.airspace.layers, 21);
  EXPECT_TRUE(s.airspace.shared_layers);
  // 21 layers 2 m apart around 100 m, taken in turn: UAV j flies layer j mod 21.
  std::set<double> layers;
  for (int k = 0; k < 21; ++k) layers.insert(80.0 + 2.0 * k);
  EXPECT_EQ(std::set<double>(s.plan.altitude_m.begin(), s.plan.altitude_m.begin() + 21), layers);
  for (int j = 0; j < s.uav_count(); ++j) EXPECT_DOUBLE_EQ(s.plan.altitude_m[j], s.plan.altitude_m[j % 21]);
  const Scenario few = LoadScenarioText(kSmallRandom, "small.toml", {ParseOverride("fleet.layers=5")});
  EXPECT_EQ(std::set<double>(few.plan.altitude_m.begin(), few.plan.altitude_m.end()),
            (std::set<double>{96.0, 98.0, 100.0, 102.0, 104.0}));
  const Scenario paper = LoadPaperScenario();
  EXPECT_EQ(paper.airspace.layers, 10);
  EXPECT_FALSE(paper.airspace.shared_layers);
}

TEST(GeneratedScenario, TablesGivenWithAGeneratorAreRejected) {
  ExpectMentions(ErrorOf([] {
                   LoadScenarioText("[fleet]\ntrajectory = \"random\"\nwaypoints_m = [[[1, 2]]]\n", "bad.toml");
                 }),
                 {"bad.toml:3", "fleet.waypoints_m", "only read with fleet.trajectory = 'table'", "'random'"});
  ExpectMentions(ErrorOf([] {
                   LoadScenarioText("[towers]\nlayout = \"grid\"\npositions_m = [[1, 2]]\n", "bad.toml");
                 }),
                 {"bad.toml:3", "towers.positions_m", "only read with towers.layout = 'positions'"});
}

TEST(GeneratedScenario, SizesThatDisagreeWithTheTablesAreRejected) {
  ExpectMentions(ErrorOf([] { LoadPaperScenario({ParseOverride("fleet.uavs=11")}); }),
                 {"--set fleet.uavs=11", "fleet.uavs' = 11", "disagrees with fleet.waypoints_m (10)"});
  ExpectMentions(ErrorOf([] { LoadPaperScenario({ParseOverride("towers.count=3")}); }),
                 {"towers.count' = 3", "disagrees with towers.positions_m (5)"});
  // Naming the table's own sizes is allowed.
  EXPECT_EQ(LoadPaperScenario({ParseOverride("fleet.uavs=10"), ParseOverride("fleet.epochs=10")}).uav_count(), 10);
}

TEST(GeneratedScenario, UnknownNamesAndSizesOutOfRangeNameWhatIsAllowed) {
  ExpectMentions(ErrorOf([] { LoadPaperScenario({ParseOverride("fleet.trajectory=spiral")}); }),
                 {"'spiral'", "table, random, lawnmower, sectors"});
  ExpectMentions(ErrorOf([] { LoadPaperScenario({ParseOverride("towers.layout=ring")}); }),
                 {"'ring'", "positions, grid, hex"});
  ExpectMentions(ErrorOf([] {
                   LoadPaperScenario({ParseOverride("fleet.trajectory=random"), ParseOverride("fleet.uavs=0")});
                 }),
                 {"fleet.uavs' = 0", "[1, 100000]"});
  ExpectMentions(ErrorOf([] { LoadPaperScenario({ParseOverride("scheduler.time_budget_s=0")}); }),
                 {"scheduler.time_budget_s", "(0, 3600]"});
}

}  // namespace
}  // namespace uavsim::engine
