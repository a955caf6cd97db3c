// The OSMesa backend end to end: a headless core context; frames with known content checked with
// tolerances (not goldens, which break with Mesa versions); markers where the camera model says;
// segmentation that follows the materials; depth in metres; the same scene and seed giving the
// same bytes; culling; and the null backend.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "render/tiny_assets.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"

namespace uavsim::render {
namespace {

using world::RegionState;
constexpr double kPi = std::numbers::pi;

const std::uint8_t* Pixel(const RgbImage& image, int x, int y) {
  return &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
}
int ClassAt(const Frame& f, double u, double v) {
  const int x = static_cast<int>(u), y = static_cast<int>(v);
  return f.segmentation.class_id[static_cast<std::size_t>(y) * f.segmentation.width + x];
}
/// The test's idea of fire colour: bright red, more red than green, more green than blue.
bool FireColoured(const std::uint8_t* p) {
  return p[0] > 150 && p[0] > p[1] && p[1] > p[2];
}

/// One 125 m region of grass, no haze, midday.
SceneSpec OneRegion() {
  SceneSpec s;
  s.map = {125.0, 1};
  s.regions = {{"ground_grass", RegionState::kDefault}};
  s.effects.flame_frames = {"textures/flame_0.png", "textures/flame_1.png"};
  s.effects.ember = "textures/ember.png";
  s.effects.glow = "textures/glow.png";
  s.effects.smoke = {"textures/smoke.png"};
  return s;
}

FireSpec FireAt(const Eigen::Vector3d& centre, double radius) {
  FireSpec fire;
  fire.centre_m = centre;
  fire.radius_m = radius;
  for (int k = 0; k < 24; ++k) {
    const double a = 2.39996 * k, d = radius * std::sqrt((k + 0.5) / 24.0) * 0.9;
    fire.flames.push_back(
        {centre + Eigen::Vector3d(d * std::cos(a), d * std::sin(a), 0.0), 3.0, 2.0, k / 24.0});
  }
  return fire;
}

SceneSnapshot ClearNoon(double t_s = 1.0) {
  SceneSnapshot s;
  s.t_s = t_s;
  s.atmosphere.haze_density_per_m = 0.0;
  return s;
}

/// A default camera at `p`, heading `yaw`, its gimbal at `pitch` (nadir unless given).
CameraView Gimbal(const Eigen::Vector3d& p, double yaw = 0.0, double pitch = -kPi / 2) {
  CameraView view;
  view.spec.gimbal_pitch_rad = pitch;
  view.pose = GimbalCameraPose(
      p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), pitch);
  return view;
}

/// A town of 3 x 3 regions, three of each state.
SceneLayout MixedTown() {
  SceneLayout layout;
  layout.map = {375.0, 3};
  layout.states = {RegionState::kFire,    RegionState::kSmoke,   RegionState::kDefault,
                   RegionState::kDefault, RegionState::kFire,    RegionState::kSmoke,
                   RegionState::kSmoke,   RegionState::kDefault, RegionState::kFire};
  return layout;
}

class OsMesaBackendTest : public ::testing::Test {
 protected:
  OsMesaBackendTest() : assets_("osmesa_backend"), library_(assets_.dir()), backend_(library_) {}

  Frame Render(const SceneSpec& scene, const SceneSnapshot& snapshot, const CameraView& view,
               Channels outputs = {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}) {
    backend_.SetScene(scene);
    Frame frame;
    backend_.Render(snapshot, view, outputs, &frame);
    return frame;
  }

  testing::TinyAssets assets_;
  AssetLibrary library_;
  OsMesaBackend backend_;
};

TEST_F(OsMesaBackendTest, HeadlessContextIsACoreProfile) {
  EXPECT_NE(backend_.Describe().find("Core"), std::string::npos) << backend_.Describe();
}

TEST_F(OsMesaBackendTest, AFireSeenFromAboveIsFireColouredAroundTheCentre) {
  SceneSpec scene = OneRegion();
  scene.regions[0].state = RegionState::kFire;
  scene.fires = {FireAt({62.5, 62.5, 0.0}, 8.0)};
  const Frame f = Render(scene, ClearNoon(), Gimbal({62.5, 62.5, 100.0}));
  ASSERT_EQ(f.rgb.width, 224);
  ASSERT_EQ(f.rgb.height, 224);
  // Within 10 px of the centre (8 m at 100 m): inside the burning patch of 8 m radius.
  int fire = 0, near_centre = 0;
  for (int y = 102; y < 122; ++y) {
    for (int x = 102; x < 122; ++x) {
      if (std::hypot(x + 0.5 - 112, y + 0.5 - 112) > 10) continue;
      ++near_centre;
      fire += FireColoured(Pixel(f.rgb, x, y));
    }
  }
  // Flames, embers and glow cover the patch; a pixel between sprites may show scorched ground.
  EXPECT_GT(fire, near_centre * 6 / 10) << fire << " of " << near_centre;
  // A corner of the frame (60 m from the fire) is grass.
  EXPECT_FALSE(FireColoured(Pixel(f.rgb, 5, 5)));
  EXPECT_GT(Pixel(f.rgb, 5, 5)[1], Pixel(f.rgb, 5, 5)[0]);
}

TEST_F(OsMesaBackendTest, AMarkerAppearsAtThePredictedPixel) {
  SceneSpec scene = OneRegion();
  const std::vector<Eigen::Vector3d> points = {
      {40.0, 50.0, 0.1}, {70.0, 80.0, 0.1}, {90.0, 35.0, 0.1}};
  for (const Eigen::Vector3d& p : points)
    scene.props.push_back({"marker", p, 0.3, Eigen::Vector3d(5, 5, 1)});
  CameraView view;
  view.spec.width = 320;
  view.spec.height = 240;
  view.spec.vertical_fov_rad = 60.0 * kPi / 180;
  view.pose = GimbalCameraPose({-20.0, 10.0, 70.0},
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())),
                               -35.0 * kPi / 180);
  const Frame f = Render(scene, ClearNoon(), view);
  for (const Eigen::Vector3d& p : points) {
    const auto predicted = ProjectToPixel(view.spec, view.pose, p);
    ASSERT_TRUE(predicted.has_value());
    // Centroid of the marker's pixels in a window around the prediction (markers are 5 m, some
    // 10 px here, and far apart).
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = static_cast<int>(predicted->y()) - 15; y <= static_cast<int>(predicted->y()) + 15;
         ++y) {
      for (int x = static_cast<int>(predicted->x()) - 15;
           x <= static_cast<int>(predicted->x()) + 15; ++x) {
        if (x < 0 || y < 0 || x >= view.spec.width || y >= view.spec.height) continue;
        if (ClassAt(f, x, y) != static_cast<int>(SegClass::kMarker)) continue;
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
    }
    ASSERT_GT(n, 10) << p.transpose();
    // Within a pixel: the centroid of a rasterised square lies within half a pixel of its true
    // centre, and perspective moves a 5 m square's centroid by hundredths of a pixel here.
    EXPECT_NEAR(sx / n, predicted->x(), 1.0) << p.transpose();
    EXPECT_NEAR(sy / n, predicted->y(), 1.0) << p.transpose();
    const std::uint8_t* c = Pixel(f.rgb, static_cast<int>(sx / n), static_cast<int>(sy / n));
    EXPECT_EQ(c[0], testing::kMarkerRgb[0]);  // emissive, unlit, no haze: the texture's colour
    EXPECT_EQ(c[1], testing::kMarkerRgb[1]);
    EXPECT_EQ(c[2], testing::kMarkerRgb[2]);
  }
}

TEST_F(OsMesaBackendTest, SegmentationFollowsTheMaterials) {
  SceneSpec scene = OneRegion();
  scene.props = {{"building_box", {30, 30, 0}, 0.0, Eigen::Vector3d::Ones()},
                 {"tree_box", {30, 95, 0}, 0.0, Eigen::Vector3d::Ones()},
                 {"vehicle_box", {95, 30, 0}, 0.0, Eigen::Vector3d::Ones()},
                 {"marker", {62.5, 35, 0.1}, 0.0, Eigen::Vector3d(4, 4, 1)}};
  scene.towers = {{{62.5, 62.5}, 30.0}};
  scene.fires = {FireAt({95, 95, 0}, 6.0)};
  SmokePlume plume;
  plume.source_m = {20, 62.5, 20};
  plume.height_m = 4.0;
  plume.base_radius_m = 6.0;
  plume.top_radius_m = 6.0;
  plume.opacity = 1.0;
  scene.smoke = {plume};
  SceneSnapshot snapshot = ClearNoon();
  // 10 m under the camera: 0.5 m across is some 6 pixels.
  snapshot.uavs = {{{66.0, 64.0, 110.0}, Eigen::Quaterniond::Identity()}};
  CameraView view = Gimbal({62.5, 62.5, 120.0});
  Frame f = Render(scene, snapshot, view);
  const auto class_at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d px = *ProjectToPixel(view.spec, view.pose, p);
    return static_cast<SegClass>(ClassAt(f, px.x(), px.y()));
  };
  EXPECT_EQ(class_at({30, 30, 6}), SegClass::kBuilding);
  EXPECT_EQ(class_at({30, 95, 6}), SegClass::kTree);
  EXPECT_EQ(class_at({95, 30, 1.5}), SegClass::kVehicle);
  EXPECT_EQ(class_at({62.5, 35, 0.1}), SegClass::kMarker);
  EXPECT_EQ(class_at({62.5, 62.5, 30.1}), SegClass::kTower);
  EXPECT_EQ(class_at({66.0, 64.0, 110.0}), SegClass::kUav);
  EXPECT_EQ(class_at({95, 95, 0}), SegClass::kFire);
  EXPECT_EQ(class_at({20, 62.5, 26}), SegClass::kSmoke);
  EXPECT_EQ(class_at({62.5, 110, 0}), SegClass::kBackground);
  // Fire pixels are fire-coloured: all but the rims where a flame blends into the ground.
  int fire = 0, coloured = 0;
  for (int i = 0; i < f.rgb.width * f.rgb.height; ++i) {
    if (f.segmentation.class_id[i] != static_cast<int>(SegClass::kFire)) continue;
    ++fire;
    coloured += FireColoured(&f.rgb.rgb[3 * i]);
  }
  EXPECT_GT(fire, 50);
  EXPECT_GE(coloured, fire * 9 / 10) << coloured << " of " << fire;

  // The camera's own UAV is not drawn.
  view.hidden_uav = 0;
  backend_.Render(snapshot, view, {Channel::kRgb, Channel::kSegmentation}, &f);
  EXPECT_EQ(class_at({66.0, 64.0, 110.0}), SegClass::kBackground);
}

TEST_F(OsMesaBackendTest, ADistantPlumeDrawnInMergedRunsKeepsItsLook) {
  SceneSpec scene = OneRegion();
  SmokePlume plume;
  plume.source_m = {62.5, 62.5, 0.0};
  plume.puffs = 24;  // 1.7 m apart: 1.6 pixels from 400 m away
  scene.smoke = {plume};
  // From 400 m south, nearly level, at the video overview's lens.
  CameraView view = Gimbal({62.5, -340.0, 25.0}, kPi / 2, -2.0 * kPi / 180);
  view.spec.width = 640;
  view.spec.height = 360;
  view.spec.vertical_fov_rad = 50.0 * kPi / 180;
  view.spec.smoke_merge_px = 0.0;  // every puff drawn
  const Frame each = Render(scene, ClearNoon(), view);
  view.spec.smoke_merge_px = 6.0;
  const Frame merged = Render(scene, ClearNoon(), view);

  EXPECT_LT(merged.stats.sprites_drawn, each.stats.sprites_drawn / 2);
  int smoke_each = 0, smoke_merged = 0;
  double rgb_error = 0.0;
  for (int i = 0; i < view.spec.width * view.spec.height; ++i) {
    smoke_each += each.segmentation.class_id[i] == static_cast<int>(SegClass::kSmoke);
    smoke_merged += merged.segmentation.class_id[i] == static_cast<int>(SegClass::kSmoke);
    for (int c = 0; c < 3; ++c)
      rgb_error += std::abs(each.rgb.rgb[3 * i + c] - merged.rgb.rgb[3 * i + c]);
  }
  ASSERT_GT(smoke_each, 500);
  // The plume covers about as much, and its colour over it stays within a few steps.
  EXPECT_NEAR(smoke_merged, smoke_each, 0.15 * smoke_each);
  EXPECT_LT(rgb_error / (3.0 * smoke_each), 8.0);

  // From survey altitude over the plume the puffs are over 2 pixels apart: the default merges none.
  const CameraView above = Gimbal({62.5, 62.5, 100.0});
  Frame near = Render(scene, ClearNoon(), above);
  const int sprites = near.stats.sprites_drawn;
  CameraView unmerged = above;
  unmerged.spec.smoke_merge_px = 0.0;
  near = Render(scene, ClearNoon(), unmerged);
  EXPECT_EQ(near.stats.sprites_drawn, sprites);
}

TEST_F(OsMesaBackendTest, DepthIsTheDistanceAlongTheOpticalAxis) {
  const SceneSpec scene = OneRegion();
  const Frame nadir = Render(scene, ClearNoon(), Gimbal({62.5, 62.5, 100.0}));
  // 24-bit depth at 100 m with a 0.5 m near plane steps by 1.2 mm (z^2 / (near 2^24)): within
  // two steps (measured: 0.2 mm at worst).
  ASSERT_EQ(nadir.depth.depth_m.size(), 224u * 224u);
  for (float d : nadir.depth.depth_m) ASSERT_NEAR(d, 100.0, 2.4e-3);

  const CameraView oblique = Gimbal({62.5, -37.5, 100.0}, kPi / 2, -kPi / 4);
  const Frame f = Render(scene, ClearNoon(), oblique, {Channel::kRgb, Channel::kDepth});
  EXPECT_TRUE(f.segmentation.class_id.empty());
  // Pixel (111, 111)'s ray, half a pixel up and left of the axis, meets the ground at a planar
  // depth of about 100 sqrt(2) m; 24-bit depth resolves 2.4 mm at 141 m.
  const double f_px = 112.0 / std::tan(0.5 * oblique.spec.vertical_fov_rad);
  const Eigen::Vector3d ray_W = oblique.pose.q_WC * Eigen::Vector3d(-0.5 / f_px, -0.5 / f_px, 1.0);
  EXPECT_NEAR(f.depth.depth_m[111 * 224 + 111], -100.0 / ray_W.z(), 0.02);
  // The sky has no depth.
  EXPECT_TRUE(std::isinf(f.depth.depth_m[0]));
}

TEST_F(OsMesaBackendTest, TheSameSceneAndSeedGiveByteIdenticalFrames) {
  SceneLayout layout = MixedTown();
  layout.layout_seed = 11;
  layout.event_seed = 12;
  const CameraView view = Gimbal({187.5, 187.5, 100.0}, 0.4);
  SceneSnapshot snapshot;
  snapshot.t_s = 3.7;
  const auto frame = [&](std::uint64_t seed) {
    AssetLibrary library(assets_.dir());
    OsMesaBackend backend(library);  // a fresh context each time
    SceneLayout l = layout;
    l.event_seed = seed;
    backend.SetScene(SceneBuilder(library).Build(l));
    Frame f;
    backend.Render(snapshot, view, {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &f);
    return f;
  };
  const Frame a = frame(12), b = frame(12), c = frame(13);
  EXPECT_EQ(a.rgb.rgb, b.rgb.rgb);
  EXPECT_EQ(a.depth.depth_m, b.depth.depth_m);
  EXPECT_EQ(a.segmentation.class_id, b.segmentation.class_id);
  EXPECT_NE(a.rgb.rgb, c.rgb.rgb);
}

TEST_F(OsMesaBackendTest, AFrameDrawsOnlyWhatTheCameraSees) {
  SceneLayout layout;
  layout.map = {375.0, 3};
  layout.states.assign(9, RegionState::kDefault);
  layout.layout_seed = 3;
  const SceneSpec scene = SceneBuilder(library_).Build(layout);
  backend_.SetScene(scene);
  Frame f;
  // 9 ground tiles, 40 apron tiles, the props.
  const int total = static_cast<int>(scene.props.size()) + 9 + 40;
  backend_.Render(ClearNoon(), Gimbal({375.0 / 2, 375.0 / 2, 3000.0}), {}, &f);
  EXPECT_EQ(f.stats.instances_culled, 0);
  EXPECT_EQ(f.stats.instances_drawn, total);
  backend_.Render(ClearNoon(), Gimbal({62.5, 62.5, 60.0}), {}, &f);
  EXPECT_GT(f.stats.instances_drawn, 0);
  EXPECT_LT(f.stats.instances_drawn, total / 3);
  EXPECT_EQ(f.stats.instances_drawn + f.stats.instances_culled, total);
  const CameraView sky = Gimbal({187.5, 187.5, 100.0}, 0.0, kPi / 2);  // straight up
  backend_.Render(ClearNoon(), sky, {}, &f);
  EXPECT_EQ(f.stats.instances_drawn, 0);
  EXPECT_EQ(f.stats.triangles, 0);
}

TEST_F(OsMesaBackendTest, FramesFollowTheCamerasSize) {
  const SceneSpec scene = OneRegion();
  Frame f;
  backend_.SetScene(scene);
  for (const auto& [w, h] : {std::pair{224, 224}, std::pair{64, 48}, std::pair{320, 200}}) {
    CameraView view = Gimbal({62.5, 62.5, 100.0});
    view.spec.width = w;
    view.spec.height = h;
    backend_.Render(ClearNoon(), view, {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &f);
    EXPECT_EQ(f.rgb.rgb.size(), static_cast<std::size_t>(w * h * 3));
    EXPECT_EQ(f.depth.depth_m.size(), static_cast<std::size_t>(w * h));
    EXPECT_EQ(f.segmentation.class_id.size(), static_cast<std::size_t>(w * h));
  }
  backend_.Render(ClearNoon(), Gimbal({62.5, 62.5, 100.0}), {}, &f);
  EXPECT_TRUE(f.depth.depth_m.empty());
  EXPECT_TRUE(f.segmentation.class_id.empty());
}

TEST_F(OsMesaBackendTest, ViewsRenderedTogetherAreTheFramesRenderedOneByOne) {
  SceneLayout layout = MixedTown();
  layout.layout_seed = 5;
  backend_.SetScene(SceneBuilder(library_).Build(layout));
  SceneSnapshot snapshot = ClearNoon(3.0);
  std::vector<CameraView> views;
  for (int j = 0; j < 7; ++j) {
    const Eigen::Vector3d p(40.0 + 45.0 * j, 60.0 + 35.0 * j, 60.0 + 10.0 * j);
    snapshot.uavs.push_back(
        {p, Eigen::Quaterniond(Eigen::AngleAxisd(0.7 * j, Eigen::Vector3d::UnitZ()))});
    CameraView view = Gimbal(p, 0.7 * j, j % 2 == 0 ? -kPi / 2 : -kPi / 4);
    view.hidden_uav = j;
    // Sizes off llvmpipe's 64-pixel tiles, and unequal, so the views' slots are not their size.
    view.spec.width = j == 3 ? 100 : 64;
    view.spec.height = j == 3 ? 30 : 48;
    views.push_back(view);
  }
  std::vector<Frame> together(views.size());
  backend_.RenderViews(snapshot, views, {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, together);
  for (std::size_t j = 0; j < views.size(); ++j) {
    Frame alone;
    backend_.Render(snapshot, views[j], {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &alone);
    EXPECT_EQ(together[j].rgb.width, views[j].spec.width);
    EXPECT_EQ(together[j].rgb.height, views[j].spec.height);
    // Drawn elsewhere in the framebuffer, a vertex lands on another float: now and then an edge
    // falls on the other side of a pixel centre, and depth differs in its last bits.
    const std::size_t values = alone.rgb.rgb.size();
    const std::size_t pixels = static_cast<std::size_t>(views[j].spec.width) * views[j].spec.height;
    ASSERT_EQ(values, 3 * pixels);
    ASSERT_EQ(together[j].rgb.rgb.size(), values);
    ASSERT_EQ(alone.segmentation.class_id.size(), pixels);
    ASSERT_EQ(together[j].segmentation.class_id.size(), pixels);
    ASSERT_EQ(alone.depth.depth_m.size(), pixels);
    ASSERT_EQ(together[j].depth.depth_m.size(), pixels);
    std::size_t rgb_off = 0, class_off = 0;
    for (std::size_t i = 0; i < values; ++i) {
      rgb_off += std::abs(together[j].rgb.rgb[i] - alone.rgb.rgb[i]) > 1;
    }
    for (std::size_t i = 0; i < alone.segmentation.class_id.size(); ++i) {
      class_off += together[j].segmentation.class_id[i] != alone.segmentation.class_id[i];
      const float a = alone.depth.depth_m[i], b = together[j].depth.depth_m[i];
      if (std::isinf(a)) {
        EXPECT_TRUE(std::isinf(b)) << "view " << j << " pixel " << i;
      } else {
        EXPECT_NEAR(b, a, 1e-3 * a) << "view " << j << " pixel " << i;
      }
    }
    EXPECT_LE(rgb_off, values / 200) << "view " << j;
    EXPECT_LE(class_off, alone.segmentation.class_id.size() / 200) << "view " << j;
    EXPECT_EQ(together[j].stats.triangles, alone.stats.triangles) << "view " << j;
  }
  std::vector<Frame> too_few(views.size() - 1);
  EXPECT_THROW(backend_.RenderViews(snapshot, views, {}, too_few), std::invalid_argument);
}

TEST_F(OsMesaBackendTest, FramesInFlightComeBackInOrderAsRenderDrawsThem) {
  SceneLayout layout = MixedTown();
  layout.layout_seed = 5;
  backend_.SetScene(SceneBuilder(library_).Build(layout));
  // Five frames of a flight across the town, of two sizes, with every output: more than the
  // framebuffers the frames take turns in.
  std::vector<CameraView> views;
  std::vector<SceneSnapshot> snapshots;
  for (int k = 0; k < 5; ++k) {
    CameraView view = Gimbal({60.0 + 60.0 * k, 100.0 + 30.0 * k, 90.0}, 0.3 * k);
    if (k >= 3) {
      view.spec.width = 160;
      view.spec.height = 120;
    }
    views.push_back(view);
    snapshots.push_back(ClearNoon(1.0 + 0.5 * k));
  }
  std::vector<Frame> streamed;
  Frame handed;
  EXPECT_FALSE(backend_.FinishFrames(&handed));  // nothing in flight yet
  for (std::size_t k = 0; k < views.size(); ++k) {
    const bool back = backend_.RenderNext(snapshots[k], views[k], {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &handed);
    EXPECT_EQ(back, k > 0) << "call " << k;
    if (back) streamed.push_back(handed);
  }
  ASSERT_TRUE(backend_.FinishFrames(&handed));
  streamed.push_back(handed);
  EXPECT_FALSE(backend_.FinishFrames(&handed));
  ASSERT_EQ(streamed.size(), views.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    Frame alone;
    backend_.Render(snapshots[k], views[k], {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &alone);
    EXPECT_EQ(streamed[k].rgb.width, views[k].spec.width) << "frame " << k;
    EXPECT_EQ(streamed[k].rgb.rgb, alone.rgb.rgb) << "frame " << k;
    EXPECT_EQ(streamed[k].depth.depth_m, alone.depth.depth_m) << "frame " << k;
    EXPECT_EQ(streamed[k].segmentation.class_id, alone.segmentation.class_id) << "frame " << k;
    EXPECT_EQ(streamed[k].stats.triangles, alone.stats.triangles) << "frame " << k;
  }
  // A new stream starts after FinishFrames.
  EXPECT_FALSE(backend_.RenderNext(snapshots[0], views[0], {}, &handed));
  ASSERT_TRUE(backend_.FinishFrames(&handed));
  EXPECT_EQ(handed.rgb.rgb, streamed[0].rgb.rgb);
  EXPECT_TRUE(handed.depth.depth_m.empty());
}

TEST_F(OsMesaBackendTest, BadScenesAreRefusedWithTheirReason) {
  SceneSpec scene = OneRegion();
  scene.regions[0].ground_material = "ground_lava";
  try {
    backend_.SetScene(scene);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground_lava"), std::string::npos) << e.what();
  }
  scene = OneRegion();
  scene.props = {{"spaceship", Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3d::Ones()}};
  EXPECT_THROW(backend_.SetScene(scene), std::runtime_error);
  Frame f;
  AssetLibrary library(assets_.dir());
  EXPECT_THROW(OsMesaBackend(library).Render(ClearNoon(), Gimbal({0, 0, 100}), {}, &f),
               std::logic_error);
}

TEST(OsMesaBackendAuthored, FireAndSmokeRegionsSeenFromAboveShowAndAreLabelled) {
  if (!testing::AuthoredAssetsPresent())
    GTEST_SKIP() << "no authored assets in " << UAVSIM_ASSETS_DIR;
  AssetLibrary library(UAVSIM_ASSETS_DIR);
  const SceneBuilder builder(library);
  OsMesaBackend backend(library);
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    for (RegionState state : {RegionState::kFire, RegionState::kSmoke}) {
      // Default regions around one in `state`, seen from 100 m over its centre.
      SceneLayout layout;
      layout.map = {375.0, 3};
      layout.states.assign(9, RegionState::kDefault);
      layout.states[4] = state;
      layout.layout_seed = seed;
      layout.event_seed = seed + 100;
      backend.SetScene(builder.Build(layout));
      Frame f;
      backend.Render(SceneSnapshot{}, Gimbal({187.5, 187.5, 100.0}), {Channel::kRgb, Channel::kSegmentation}, &f);
      int fire = 0, fire_coloured = 0, smoke = 0;
      for (int i = 0; i < f.rgb.width * f.rgb.height; ++i) {
        const int c = f.segmentation.class_id[i];
        fire += c == static_cast<int>(SegClass::kFire);
        fire_coloured += c == static_cast<int>(SegClass::kFire) && FireColoured(&f.rgb.rgb[3 * i]);
        smoke += c == static_cast<int>(SegClass::kSmoke);
      }
      if (state == RegionState::kFire) {
        EXPECT_GT(fire, 0) << seed;
        // Fire pixels look like fire, but for the odd one dimmed by smoke drifting over it.
        EXPECT_GE(fire_coloured, fire * 9 / 10) << seed;
      } else {
        EXPECT_EQ(fire, 0) << seed;
        EXPECT_GT(smoke, 0) << seed;
      }
    }
  }
}

// From a kilometre off, the coarse ground (its macro texture sampled every 31 m, not 16 m) draws
// a quarter of the ground's triangles, the props' the same, for a frame that looks the same.
TEST(OsMesaBackendAuthored, CoarseGroundFromAfarHasFewerTrianglesAndTheSameLook) {
  if (!testing::AuthoredAssetsPresent())
    GTEST_SKIP() << "no authored assets in " << UAVSIM_ASSETS_DIR;
  AssetLibrary library(UAVSIM_ASSETS_DIR);
  OsMesaBackend backend(library);
  SceneLayout layout;
  layout.map = {375.0, 3};
  layout.states.assign(9, RegionState::kDefault);
  layout.layout_seed = 8;
  const SceneSpec scene = SceneBuilder(library).Build(layout);
  ASSERT_FALSE(scene.ground_macro.empty());
  backend.SetScene(scene);
  CameraView view;
  view.spec.width = 320;
  view.spec.height = 180;
  view.spec.vertical_fov_rad = 50.0 * kPi / 180.0;
  view.pose = LookAtCameraPose({187.5, 187.5 - 750.0, 900.0}, {187.5, 187.5, 0.0});
  Frame fine, coarse;
  backend.Render(ClearNoon(), view, {}, &fine);
  view.spec.coarse_ground = true;
  backend.Render(ClearNoon(), view, {}, &coarse);
  // Every tile of the map and its apron is in view: 49 of them, 128 triangles each, or 32.
  EXPECT_EQ(coarse.stats.instances_drawn, fine.stats.instances_drawn);
  EXPECT_EQ(fine.stats.triangles - coarse.stats.triangles, 49 * (128 - 32));
  double difference = 0.0;
  for (std::size_t i = 0; i < fine.rgb.rgb.size(); ++i)
    difference += std::abs(fine.rgb.rgb[i] - coarse.rgb.rgb[i]);
  // 8-bit levels on average: 0.34 with Mesa 22.3; the ground shades the same, only smoother.
  EXPECT_LT(difference / fine.rgb.rgb.size(), 1.0);
  EXPECT_NE(fine.rgb.rgb, coarse.rgb.rgb);
}

// Backends on four threads at once, each with a context of its own, drawing frames of the same
// scene in turns: the bytes one backend draws alone. Mesa 22.3's llvmpipe crashed on contexts
// drawing at once on several threads; GlTurn makes them take turns.
TEST(OsMesaBackendAuthored, BackendsOnSeveralThreadsDrawTheBytesOfOne) {
  if (!testing::AuthoredAssetsPresent())
    GTEST_SKIP() << "no authored assets in " << UAVSIM_ASSETS_DIR;
  constexpr int kThreads = 4, kFrames = 24;
  SceneLayout layout = MixedTown();
  layout.layout_seed = 3;
  std::vector<CameraView> views(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    views[k].spec.width = 640;
    views[k].spec.height = 360;
    views[k].pose = LookAtCameraPose({187.5 + 20.0 * k, -250.0, 300.0}, {187.5, 187.5, 0.0});
  }
  const SceneSnapshot snapshot = ClearNoon(2.0);
  // Frames first, first + step, ... drawn by a backend of its own.
  const auto draw = [&](int first, int step, std::vector<Frame>* frames) {
    AssetLibrary library(UAVSIM_ASSETS_DIR);
    OsMesaBackend backend(library);
    backend.SetScene(SceneBuilder(library).Build(layout));
    for (int k = first; k < kFrames; k += step)
      backend.Render(snapshot, views[k], {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &(*frames)[k]);
  };
  std::vector<Frame> alone(kFrames), together(kFrames);
  draw(0, 1, &alone);
  {
    std::vector<std::jthread> threads;
    for (int t = 0; t < kThreads; ++t) threads.emplace_back(draw, t, kThreads, &together);
  }
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(together[k].rgb.rgb, alone[k].rgb.rgb) << "frame " << k;
    EXPECT_EQ(together[k].segmentation.class_id, alone[k].segmentation.class_id) << "frame " << k;
    EXPECT_EQ(together[k].depth.depth_m, alone[k].depth.depth_m) << "frame " << k;
  }
}

// Nothing drawn and nothing paid for: whatever the frame held and whatever was asked, it comes
// back empty, with no instance, sprite, draw call or triangle counted, from Render and from
// RenderViews alike.
TEST(NullBackend, DrawsNothingAndCostsNothing) {
  NullBackend backend;
  backend.SetScene(OneRegion());
  const auto used = [] {
    Frame f;
    f.rgb = RgbImage{2, 2, std::vector<std::uint8_t>(12, 7)};
    f.depth = DepthImage{2, 2, std::vector<float>(4, 5.0f)};
    f.segmentation = SegmentationImage{2, 2, std::vector<std::uint8_t>(4, 3)};
    f.stats = FrameStats{4, 3, 2, 1, 9};
    return f;
  };
  const auto expect_empty = [](const Frame& f) {
    EXPECT_EQ(f.rgb.width, 0);
    EXPECT_EQ(f.rgb.height, 0);
    EXPECT_TRUE(f.rgb.rgb.empty());
    EXPECT_EQ(f.depth.width, 0);
    EXPECT_TRUE(f.depth.depth_m.empty());
    EXPECT_EQ(f.segmentation.width, 0);
    EXPECT_TRUE(f.segmentation.class_id.empty());
    EXPECT_EQ(f.stats.instances_drawn, 0);
    EXPECT_EQ(f.stats.instances_culled, 0);
    EXPECT_EQ(f.stats.sprites_drawn, 0);
    EXPECT_EQ(f.stats.draw_calls, 0);
    EXPECT_EQ(f.stats.triangles, 0);
  };
  Frame f = used();
  backend.Render(ClearNoon(), Gimbal({62.5, 62.5, 100.0}), {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, &f);
  expect_empty(f);
  const std::vector<CameraView> views = {Gimbal({10, 10, 50}), Gimbal({100, 100, 80})};
  std::vector<Frame> frames = {used(), used()};
  backend.RenderViews(ClearNoon(), views, {Channel::kRgb, Channel::kDepth, Channel::kSegmentation}, frames);
  for (const Frame& frame : frames) expect_empty(frame);
  std::vector<Frame> too_few(1);
  EXPECT_THROW(backend.RenderViews(ClearNoon(), views, {}, too_few), std::invalid_argument);
  EXPECT_EQ(backend.Describe(), "null");
}

}  // namespace
}  // namespace uavsim::render
