// The renderer's CPU stage without GL: culling against the view frustum, levels of detail by size
// on screen, the UAVs in view, the staged instances grouped by mesh, and the sprites of fire and
// smoke, smoke back to front and merged from afar. Sizes against closed forms of the pinhole
// camera (docs/rendering.md, "Two stages").
#include "frame_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "uavsim/render/camera.h"

namespace uavsim::render {
namespace {

constexpr int kPixels = 64;

/// A nadir camera at `p_W`, 64 x 64 with the dataset's 84 deg.
CameraView Nadir(const Eigen::Vector3d& p_W) {
  CameraView view;
  view.spec.width = view.spec.height = kPixels;
  view.pose = GimbalCameraPose(p_W, Eigen::Quaterniond::Identity(), -std::numbers::pi / 2);
  return view;
}

// Meshes: a ground tile with a coarse variant, a prop with coarse and tiny levels, and a UAV,
// each with a unit bounding sphere about its origin.
struct Scene {
  FramePlanner planner;
  int ground = 0, coarse_ground = 0, prop = 0, coarse = 0, tiny = 0, uav = 0;

  Scene() {
    const MeshInfo unit{.sphere_radius_m = 1.0f};
    MeshInfo ground_info = unit;
    ground_info.layer = Layer::kGround;
    ground = planner.AddMesh(ground_info);
    coarse_ground = planner.AddMesh(ground_info);
    planner.mesh(ground).coarse_ground = coarse_ground;
    prop = planner.AddMesh(unit);
    coarse = planner.AddMesh(unit);
    tiny = planner.AddMesh(unit);
    planner.mesh(prop).coarse = coarse;
    planner.mesh(prop).tiny = tiny;
    uav = planner.AddMesh(unit);
    planner.SetUavMesh(uav);
  }

  /// An instance of `mesh` at p_W whose bounding sphere has radius `radius_m`.
  Instance At(int mesh, const Eigen::Vector3d& p_W, double radius_m = 1.0) const {
    return planner.MakeInstance(mesh, p_W, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Constant(radius_m));
  }

  DrawList Plan(const CameraView& view, const SceneSnapshot& snapshot = {}) {
    DrawList list;
    planner.Reserve(planner.SetEffects(fires, plumes, 2), &list);
    planner.Plan(snapshot, view, &list);
    return list;
  }

  std::vector<FireSpec> fires;
  std::vector<SmokePlume> plumes;
};

// A 100 m map of 2 x 2 regions.
const world::GridMap kMap{100.0, 2};

TEST(FramePlanner, WhatTheCameraCannotSeeIsCulledRegionsFirst) {
  Scene s;
  // From 20 m up, 84 deg across: the ground within 20 tan 42 = 18 m of the point below.
  // (Ground tiles: they have one level of detail.)
  s.planner.SetInstances(kMap, {s.At(s.ground, {25, 25, 0}),     // below the camera
                                s.At(s.ground, {36, 25, 0}),     // 11 m off: in view
                                s.At(s.ground, {47, 25, 0}),     // 22 m off, its sphere 3 m beyond the edge
                                s.At(s.ground, {75, 75, 0}),     // another region, far out of view
                                s.At(s.ground, {25, 25, 30})});  // above the camera: behind it
  const DrawList list = s.Plan(Nadir({25, 25, 20}));
  EXPECT_EQ(list.visible[s.ground].size(), 2u);
  EXPECT_EQ(list.instances_drawn, 2);
  EXPECT_EQ(list.instances_culled, 3);
}

TEST(FramePlanner, EachInstanceIsDrawnAtTheLevelOfDetailOfItsSizeOnScreen) {
  Scene s;
  // Focal length 32 / tan 42 = 35.5 px: at 20 m a sphere of radius r spans 1.78 r pixels.
  s.planner.SetInstances(kMap, {s.At(s.prop, {25, 25, 0}, 5.0),     // 8.9 px: full
                                s.At(s.prop, {28, 25, 0}, 4.0),     // 7.1 px: coarse
                                s.At(s.prop, {22, 25, 0}, 2.0),     // 3.6 px: tiny
                                s.At(s.ground, {25, 28, 0}, 2.0)});  // ground: no such levels
  const DrawList list = s.Plan(Nadir({25, 25, 20}));
  EXPECT_EQ(list.visible[s.prop].size(), 1u);
  EXPECT_EQ(list.visible[s.coarse].size(), 1u);
  EXPECT_EQ(list.visible[s.tiny].size(), 1u);
  EXPECT_EQ(list.visible[s.ground].size(), 1u);

  CameraView coarse_ground = Nadir({25, 25, 20});
  coarse_ground.spec.coarse_ground = true;
  const DrawList far = s.Plan(coarse_ground);
  EXPECT_EQ(far.visible[s.ground].size(), 0u);
  EXPECT_EQ(far.visible[s.coarse_ground].size(), 1u);
}

TEST(FramePlanner, InstancesAreStagedGroupedByMeshWithTheUavsInViewButTheCamerasOwn) {
  Scene s;
  s.planner.SetInstances(kMap, {s.At(s.prop, {30, 25, 0}, 6.0), s.At(s.ground, {25, 25, 0}),
                                s.At(s.prop, {20, 25, 0}, 6.0)});
  SceneSnapshot snapshot;
  snapshot.uavs = {{{25, 25, 20}, Eigen::Quaterniond::Identity()},   // the carrier, hidden
                   {{27, 24, 15}, Eigen::Quaterniond::Identity()},   // below it: in view
                   {{90, 90, 15}, Eigen::Quaterniond::Identity()}};  // out of view
  CameraView view = Nadir({25, 25, 20});
  view.hidden_uav = 0;
  const DrawList list = s.Plan(view, snapshot);
  ASSERT_EQ(list.uavs.size(), 1u);
  EXPECT_FLOAT_EQ(list.uavs[0].data[0], 27.0f);
  EXPECT_EQ(list.instances_drawn, 4);
  EXPECT_EQ(list.instances_culled, 1);
  // One record a drawn instance, each mesh's from its offset: ground, then the props, then the UAV.
  ASSERT_EQ(list.instances.size(), 4u * kInstanceFloats);
  EXPECT_EQ(list.mesh_offsets[s.ground], 0u);
  EXPECT_EQ(list.mesh_offsets[s.prop], 1u);
  EXPECT_EQ(list.mesh_offsets[s.uav], 3u);
  EXPECT_FLOAT_EQ(list.instances[3 * kInstanceFloats], 27.0f);
  for (int k : {1, 2}) EXPECT_FLOAT_EQ(list.instances[k * kInstanceFloats + 8], 6.0f);  // a prop's scale

  s.planner.SetUavMesh(-1);
  EXPECT_THROW(s.Plan(view, snapshot), std::invalid_argument);
}

TEST(FramePlanner, AFireInViewIsItsEmbersGlowAndFlamesAndNothingOutOfView) {
  Scene s;
  s.planner.SetInstances(kMap, {});
  s.planner.SetEffectLayers({.flames = 8, .ember = 8, .glow = 9, .first_smoke = 10});
  FireSpec fire;
  fire.centre_m = {25, 25, 0};
  fire.radius_m = 2.0;
  fire.glow = 0.5;
  fire.flames = {{{25, 25, 0}, 2.0, 1.0, 0.0}, {{26, 25, 0}, 3.0, 1.0, 0.5}};
  s.fires = {fire};
  const DrawList list = s.Plan(Nadir({25, 25, 50}));
  EXPECT_EQ(list.embers, 1);
  EXPECT_EQ(list.glows, 1);
  EXPECT_EQ(list.flames, 2);
  ASSERT_EQ(list.sprites.size(), 4u * kSpriteFloats);
  EXPECT_FLOAT_EQ(list.sprites[6], 8.0f);                  // the ember's texture layer
  EXPECT_FLOAT_EQ(list.sprites[kSpriteFloats + 6], 9.0f);  // the glow's
  EXPECT_FLOAT_EQ(list.sprites[3], 1.15f * 2.0f);          // the ember's half size
  // Seen from straight above, a flame faces the camera: it stands along the image's up.
  EXPECT_LT((list.flame_up - list.cam_up).norm(), 1e-9);

  s.fires[0].glow = 0.0;  // a cold patch: flames only
  const DrawList cold = s.Plan(Nadir({25, 25, 50}));
  EXPECT_EQ(cold.embers + cold.glows, 0);
  EXPECT_EQ(cold.flames, 2);

  const DrawList away = s.Plan(Nadir({300, 300, 50}));
  EXPECT_EQ(away.sprite_count(), 0);
  EXPECT_TRUE(away.sprites.empty());
}

TEST(FramePlanner, SmokeIsDrawnBackToFrontAndMergedWhereItsPuffsCrowdOnScreen) {
  Scene s;
  s.planner.SetInstances(kMap, {});
  SmokePlume plume;
  plume.source_m = {50, 50, 0};
  plume.puffs = 24;
  s.plumes = {plume};
  // From the side, 20 m off, level with the plume's middle: its 24 puffs over 40 m lie
  // 40 / 24 * 35.5 / 20 = 3 pixels apart on screen, more than the 2 pixels that merge.
  CameraView side;
  side.spec.width = side.spec.height = kPixels;
  side.pose = LookAtCameraPose({50, 30, 20}, {50, 50, 20});
  SceneSnapshot snapshot;
  snapshot.t_s = 7.0;
  const DrawList near = s.Plan(side, snapshot);
  // The faintest, fading in at the source and out at the top, are left out.
  ASSERT_GE(near.puffs.size(), 8u);
  EXPECT_LT(near.puffs.size(), 24u);
  for (std::size_t k = 1; k < near.puffs.size(); ++k) EXPECT_GE(near.puffs[k - 1].depth_m, near.puffs[k].depth_m);
  for (const Puff& p : near.puffs) EXPECT_FLOAT_EQ(p.data[11], 1.0f);  // none merged
  EXPECT_EQ(near.sprites.size(), near.puffs.size() * kSpriteFloats);

  // Merging below 24 pixels draws runs of 24 / 3 = 8 puffs as one each (fewer where the plume
  // wraps round from its top to its source).
  side.spec.smoke_merge_px = 24.0;
  const DrawList merged = s.Plan(side, snapshot);
  EXPECT_LT(merged.puffs.size(), near.puffs.size() / 2);
  float layers = 0.0f;
  for (const Puff& p : merged.puffs) layers += p.data[11];
  EXPECT_GT(layers, 2.0f * static_cast<float>(merged.puffs.size()));

  s.plumes[0].texture = 2;  // the scene has two smoke textures
  EXPECT_THROW(s.Plan(side, snapshot), std::invalid_argument);
}

}  // namespace
}  // namespace uavsim::render
