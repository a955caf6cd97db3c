// The scene builder: the same inputs give the same scene; props stay with the layout seed while
// fires and smoke follow the event seed and the region states.
#include "uavsim/render/scene_builder.h"

#include <gtest/gtest.h>

#include "render/tiny_assets.h"

namespace uavsim::render {
namespace {

using world::RegionState;

SceneLayout ThreeByThree(std::uint64_t layout_seed, std::uint64_t event_seed) {
  SceneLayout layout;
  layout.map = {375.0, 3};
  layout.states = {RegionState::kDefault, RegionState::kFire,    RegionState::kSmoke,
                   RegionState::kSmoke,   RegionState::kDefault, RegionState::kFire,
                   RegionState::kFire,    RegionState::kDefault, RegionState::kDefault};
  layout.towers = {{{187.5, 187.5}, 30.0}};
  layout.layout_seed = layout_seed;
  layout.event_seed = event_seed;
  return layout;
}

bool SameProps(const SceneSpec& a, const SceneSpec& b) {
  if (a.props.size() != b.props.size()) return false;
  for (std::size_t i = 0; i < a.props.size(); ++i) {
    if (a.props[i].asset != b.props[i].asset || a.props[i].position_m != b.props[i].position_m ||
        a.props[i].yaw_rad != b.props[i].yaw_rad || a.props[i].scale != b.props[i].scale) {
      return false;
    }
  }
  return true;
}

bool SameEvents(const SceneSpec& a, const SceneSpec& b) {
  if (a.fires.size() != b.fires.size() || a.smoke.size() != b.smoke.size()) return false;
  for (std::size_t i = 0; i < a.fires.size(); ++i) {
    if (a.fires[i].centre_m != b.fires[i].centre_m ||
        a.fires[i].flames.size() != b.fires[i].flames.size()) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.smoke.size(); ++i) {
    if (a.smoke[i].source_m != b.smoke[i].source_m || a.smoke[i].drift_m != b.smoke[i].drift_m)
      return false;
  }
  return true;
}

TEST(SceneBuilder, SortsTheModelsByWhatTheyShow) {
  const testing::TinyAssets assets("builder_catalog");
  AssetLibrary library(assets.dir());
  const SceneBuilder builder(library);
  const PropCatalog& c = builder.catalog();
  EXPECT_EQ(c.houses, std::vector<std::string>{"building_box"});
  EXPECT_EQ(c.trees, std::vector<std::string>{"tree_box"});
  EXPECT_EQ(c.vehicles, std::vector<std::string>{"vehicle_box"});
  EXPECT_EQ(c.ground_materials, (std::vector<std::string>{"ground_dirt", "ground_grass"}));
  EXPECT_EQ(c.effects.flame_frames,
            (std::vector<std::string>{"textures/flame_0.png", "textures/flame_1.png"}));
  EXPECT_EQ(c.effects.ember, "textures/ember.png");
  EXPECT_EQ(c.effects.glow, "textures/glow.png");
  EXPECT_EQ(c.effects.smoke, std::vector<std::string>{"textures/smoke.png"});
}

TEST(SceneBuilder, SameInputsSameScene) {
  const testing::TinyAssets assets("builder_same");
  AssetLibrary library(assets.dir());
  const SceneBuilder builder(library);
  const SceneSpec a = builder.Build(ThreeByThree(5, 9)), b = builder.Build(ThreeByThree(5, 9));
  // Props, fires (three fire regions) and smoke to compare, a ground for every region.
  EXPECT_FALSE(a.props.empty());
  EXPECT_FALSE(a.fires.empty());
  EXPECT_FALSE(a.smoke.empty());
  EXPECT_TRUE(SameProps(a, b));
  EXPECT_TRUE(SameEvents(a, b));
  ASSERT_EQ(a.regions.size(), 9u);
  ASSERT_EQ(b.regions.size(), 9u);
  for (int r = 0; r < 9; ++r) EXPECT_EQ(a.regions[r].ground_material, b.regions[r].ground_material);
}

TEST(SceneBuilder, TheTownStaysWhenOnlyTheEventsChange) {
  const testing::TinyAssets assets("builder_events");
  AssetLibrary library(assets.dir());
  const SceneBuilder builder(library);
  const SceneSpec a = builder.Build(ThreeByThree(5, 9)), b = builder.Build(ThreeByThree(5, 10));
  EXPECT_TRUE(SameProps(a, b));
  EXPECT_FALSE(SameEvents(a, b));
  const SceneSpec c = builder.Build(ThreeByThree(6, 9));
  EXPECT_FALSE(SameProps(a, c));
}

TEST(SceneBuilder, FiresBurnInFireRegionsAndSmokeRisesOnlyWhereThereIsFireOrSmoke) {
  const testing::TinyAssets assets("builder_states");
  AssetLibrary library(assets.dir());
  const SceneLayout layout = ThreeByThree(1, 2);
  const SceneSpec spec = SceneBuilder(library).Build(layout);
  std::vector<int> flaming(9, 0), smoky(9, 0);
  for (const FireSpec& f : spec.fires) {
    const int r = layout.map.RegionAt(f.centre_m.head<2>());
    ASSERT_GE(r, 0);
    if (!f.flames.empty()) ++flaming[r];
    for (const Flame& flame : f.flames) {
      // Flames stand on the burning patch.
      EXPECT_LE((flame.base_m - f.centre_m).norm(), f.radius_m + 1e-9);
    }
  }
  for (const SmokePlume& p : spec.smoke) {
    const int r = layout.map.RegionAt(p.source_m.head<2>());
    ASSERT_GE(r, 0);
    ++smoky[r];
  }
  for (int r = 0; r < 9; ++r) {
    const RegionState s = layout.states[r];
    EXPECT_EQ(flaming[r] > 0, s == RegionState::kFire) << r;
    if (s == RegionState::kSmoke) {
      EXPECT_GT(smoky[r], 0) << r;
    }
    if (s == RegionState::kDefault) {
      EXPECT_EQ(smoky[r], 0) << r;
    }
  }
}

TEST(SceneBuilder, TheSmokeDriftsDownwindOfTheRunsWind) {
  // A 6 m/s wind from the south-west: every plume leans north-east, by 6 / 3 = 2 m a metre of rise
  // (a fire's plume 0.3 more, to clear its flames; a low trail of smoke along the ground 4 to 8),
  // whatever the epoch's seed; without the wind the epoch draws its own heading.
  const testing::TinyAssets assets("builder_wind");
  AssetLibrary library(assets.dir());
  const SceneBuilder builder(library);
  const Eigen::Vector2d downwind = Eigen::Vector2d(1, 1).normalized();
  for (std::uint64_t event_seed : {2, 3}) {
    SceneLayout layout = ThreeByThree(1, event_seed);
    layout.wind_xy_mps = 6.0 * downwind;
    const SceneSpec spec = builder.Build(layout);
    ASSERT_FALSE(spec.smoke.empty());
    for (const SmokePlume& p : spec.smoke) {
      EXPECT_NEAR(p.drift_m.normalized().dot(downwind), 1.0, 1e-12);
      const double lean = p.drift_m.norm() / p.height_m;
      EXPECT_TRUE(std::abs(lean - 2.0) < 1e-9 || std::abs(lean - 2.3) < 1e-9 || (lean >= 4.0 && lean <= 8.0)) << lean;
    }
    const SceneSpec calm = builder.Build(ThreeByThree(1, event_seed));
    EXPECT_LT(calm.smoke.front().drift_m.normalized().dot(downwind), 0.999);
  }
}

TEST(SceneBuilder, NothingIsBuiltOnATowersFoot) {
  const testing::TinyAssets assets("builder_tower");
  AssetLibrary library(assets.dir());
  const SceneLayout layout = ThreeByThree(3, 4);
  const SceneSpec spec = SceneBuilder(library).Build(layout);
  ASSERT_GT(spec.props.size(), 10u);  // a town around the tower, kept off its foot
  for (const PropPlacement& p : spec.props) {
    // A house's footprint reaches 6.4 m from its origin; the clearance is 20 m.
    EXPECT_GT((p.position_m.head<2>() - layout.towers[0].base_xy_m).norm(), 20.0) << p.asset;
  }
}

TEST(SceneBuilder, StatesThatDoNotMatchTheMapAreRefused) {
  const testing::TinyAssets assets("builder_refuse");
  AssetLibrary library(assets.dir());
  SceneLayout layout = ThreeByThree(1, 1);
  layout.states.pop_back();
  EXPECT_THROW(SceneBuilder(library).Build(layout), std::invalid_argument);
}

}  // namespace
}  // namespace uavsim::render
