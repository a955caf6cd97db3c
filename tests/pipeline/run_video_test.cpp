// A run's videos: the same samples give the same bytes, over scenes that change with the epochs,
// and a UAV's video shows what the renderer draws from its camera; the overview keeps a small
// fleet in view and follows the busiest district of one too large for a frame, chosen with
// hysteresis.
#include "uavsim/pipeline/run_video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "support/files.h"
#include "support/video.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/dataset.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::pipeline {
namespace {

using engine::FlightMode;
using engine::LoadBuiltinScenario;
using engine::LoadPaperScenario;
using engine::Scenario;
using engine::ParseOverride;
using engine::Simulation;
using engine::UavState;

using testing::DecodedVideo;
using testing::DecodeVideo;
using testing::ReadFile;
using testing::ScratchDir;

// 60 s of the paper scenario with 20 s epochs: 31 frames over three scenes.
Scenario Short() {
  return LoadPaperScenario({{"fleet.epoch_s", "20"}});
}

struct Video {
  int frames = 0;
  std::string bytes;
};

/// The overview (`onboard_uav` -1) or a UAV's video of `duration_s` of Short().
Video Make(int onboard_uav, const std::filesystem::path& file, double duration_s = 60.0) {
  render::VideoWriter::QuietLibraryLogs();
  const Scenario s = Short();
  Simulation sim(s);
  RunVideo video(s);
  video.Sample(sim);
  while (sim.time_s() < duration_s - 1e-9) {
    sim.Step();
    if (video.Due(sim)) video.Sample(sim);
  }
  Video v;
  v.frames = onboard_uav < 0 ? video.Write(file, sim) : video.WriteOnboard(file, sim, onboard_uav);
  v.bytes = ReadFile(file);
  return v;
}

/// The video made twice, each time with a renderer of its own: the same 31 frames, the same bytes.
void ExpectTheSameBytesTwice(int onboard_uav, const std::string& name) {
  const ScratchDir dir(name);
  const Video first = Make(onboard_uav, dir / "first.mp4");
  const Video second = Make(onboard_uav, dir / "second.mp4");
  EXPECT_EQ(first.frames, 31);
  EXPECT_EQ(second.frames, 31);
  ASSERT_GT(first.bytes.size(), 1000u);
  EXPECT_TRUE(first.bytes == second.bytes) << "the same samples gave two videos";
}

TEST(RunVideo, TheOverviewOfTheSameSamplesHasTheSameBytes) {
  ExpectTheSameBytesTwice(-1, "run_video_overview");
}

TEST(RunVideo, AnOnboardVideoOfTheSameSamplesHasTheSameBytes) {
  ExpectTheSameBytesTwice(2, "run_video_onboard");
}

TEST(RunVideo, AVideoOfARunNotYetStartedShowsItsFirstInstant) {
  const ScratchDir dir("run_video_unstarted");
  EXPECT_EQ(Make(-1, dir / "start.mp4", 0.0).frames, 1);
}

/// The renderer's own image of what UAV `uav`'s camera sees at the start of `sim`, as
/// docs/rendering.md describes the onboard video: the dataset's town and the first epoch's fires
/// (RunLayoutSeed, RunEventSeed), the gimbal camera at the UAV's simulated pose with CameraSpec's
/// defaults at 640 x 480, its own body hidden, the dataset's haze.
render::RgbImage CameraViewAtTheStart(const Simulation& sim, int uav) {
  const Scenario& s = sim.scenario();
  render::AssetLibrary assets(UAVSIM_ASSETS_DIR);
  const render::SceneBuilder builder(assets);
  render::OsMesaBackend backend(assets);
  render::SceneLayout layout;
  layout.map = s.map;
  for (const world::TowerSpec& t : s.towers) layout.towers.push_back({t.base_xy_m, t.height_m});
  layout.states = sim.region_states();
  layout.layout_seed = render::RunLayoutSeed(s.seed);
  layout.event_seed = render::RunEventSeed(s.seed, s.plan.EpochAt(0.0));
  backend.SetScene(builder.Build(layout));
  render::SceneSnapshot snapshot;
  for (const UavState& u : sim.uavs()) snapshot.uavs.push_back({u.body.p_W, u.body.q_WB});
  render::CameraView view;
  view.spec.width = 640;
  view.spec.height = 480;
  const UavState& self = sim.uavs()[uav];
  view.pose = render::GimbalCameraPose(self.body.p_W, self.body.q_WB, view.spec.gimbal_pitch_rad);
  view.hidden_uav = uav;  // every UAV is alive at the start: the snapshot's index is its id
  render::Frame frame;
  backend.Render(snapshot, view, {}, &frame);
  return frame.rgb;
}

// The colours of an onboard video's frame are those of the scene it films: decoded, its frame
// matches the renderer's image of the same instant block by block, outside the clock's panel.
TEST(RunVideo, AnOnboardFrameIsWhatTheRendererDrawsFromThatUav) {
  const ScratchDir dir("run_video_colours");
  render::VideoWriter::QuietLibraryLogs();
  const Scenario s = Short();
  const Simulation sim(s);
  RunVideo video(s);
  video.Sample(sim);
  constexpr int kUav = 2;
  ASSERT_EQ(video.WriteOnboard(dir / "onboard.mp4", sim, kUav), 1);
  const DecodedVideo decoded = DecodeVideo(dir / "onboard.mp4");
  ASSERT_EQ(decoded.frames.size(), 1u);
  const render::RgbImage& frame = decoded.frames[0];
  const render::RgbImage drawn = CameraViewAtTheStart(sim, kUav);
  ASSERT_EQ(frame.width, 640);
  ASSERT_EQ(frame.height, 480);
  ASSERT_EQ(drawn.rgb.size(), frame.rgb.size());
  // Mean colours of 32 x 32 blocks, clear of the clock's panel (inside the top-left 320 x 120).
  constexpr int kBlock = 32;
  double worst = 0, mean = 0;
  int blocks = 0;
  for (int by = 0; by < 480 / kBlock; ++by) {
    for (int bx = 0; bx < 640 / kBlock; ++bx) {
      if (bx * kBlock < 320 && by * kBlock < 120) continue;
      ++blocks;
      for (int k = 0; k < 3; ++k) {
        double difference = 0;
        for (int y = by * kBlock; y < (by + 1) * kBlock; ++y) {
          for (int x = bx * kBlock; x < (bx + 1) * kBlock; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * 640 + x) * 3 + k;
            difference += frame.rgb[i] - drawn.rgb[i];
          }
        }
        difference /= kBlock * kBlock;
        worst = std::max(worst, std::abs(difference));
        mean += difference / 3;
      }
    }
  }
  ASSERT_EQ(blocks, 20 * 15 - 10 * 4);
  mean /= blocks;
  // 8-bit levels. Measured: 4.8 at worst, 1.8 darker on average (x264 at CRF 23 on textured ground,
  // and the round trip through limited-range YUV). Against the same reference, the view an hour
  // earlier in the day is 8.6 off at worst, the overview's thinner haze 20.8 (8.1 brighter on
  // average), another UAV's view 168.
  EXPECT_LT(worst, 7.0);
  EXPECT_NEAR(mean, 0.0, 3.0);
}

/// A live UAV at (x, y) [m] and 100 m up.
render::UavPose At(double x_m, double y_m) {
  return {Eigen::Vector3d(x_m, y_m, 100.0), Eigen::Quaterniond::Identity()};
}

/// `n` UAVs on a grid over the square [x0, x0 + side] x [y0, y0 + side] [m], a cell each, each at
/// its cell's centre, so that their extent is centred on the square's.
void Spread(std::vector<render::UavPose>* uavs, int n, double x0_m, double y0_m, double side_m) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
  const int rows = (n + columns - 1) / columns;
  for (int k = 0; k < n; ++k) {
    uavs->push_back(At(x0_m + side_m * (k % columns + 0.5) / columns,
                       y0_m + side_m * (k / columns + 0.5) / rows));
  }
}

/// `view` after `frames` frames of `camera` following `uavs`: the glide settles to a millionth
/// of the way in 130.
render::CameraView Settled(OverviewCamera* camera, const std::vector<render::UavPose>& uavs,
                           int frames = 200) {
  render::CameraView view;
  view.spec = OverviewCamera::Spec();
  for (int k = 0; k < frames; ++k) camera->Follow(uavs, &view);
  return view;
}

/// The least margin, as a share of the frame's height, by which `points` clear the edges of
/// `view`'s frame (negative when one is outside, -1 when one is behind the camera).
double Clearance(const render::CameraView& view, const std::vector<Eigen::Vector3d>& points) {
  double least = view.spec.height;
  for (const Eigen::Vector3d& p : points) {
    const auto pixel = render::ProjectToPixel(view.spec, view.pose, p);
    if (!pixel) return -1.0;
    least = std::min({least, pixel->x(), view.spec.width - pixel->x(), pixel->y(),
                      view.spec.height - pixel->y()});
  }
  return least / view.spec.height;
}

std::vector<Eigen::Vector3d> PositionsOf(const std::vector<render::UavPose>& uavs) {
  std::vector<Eigen::Vector3d> out;
  for (const render::UavPose& u : uavs) out.push_back(u.p_W);
  return out;
}

/// How far the overview camera is from the point it looks at, in multiples of the nearest.
double ZoomOf(const render::CameraView& view) {
  return view.pose.p_WC.z() / OverviewCamera::kCameraUpM;
}

// The paper's fleet spread to the corners of its 1.25 km map is all in the frame, 5 % of its
// height clear of the edges, from the least distance that holds it; a tight cluster is filmed
// from the nearest distance. No district either way.
TEST(OverviewCamera, KeepsAllOfASmallFleetInView) {
  const world::GridMap paper{1250.0, 10};
  std::vector<render::UavPose> corners = {At(0, 0),     At(1250, 0),   At(0, 1250),  At(1250, 1250),
                                          At(625, 625), At(100, 1100), At(1150, 80), At(600, 1240),
                                          At(20, 640),  At(1240, 700)};
  OverviewCamera wide(paper);
  const render::CameraView view = Settled(&wide, corners);
  EXPECT_EQ(wide.district(), nullptr);
  const double clearance = Clearance(view, PositionsOf(corners));
  EXPECT_GE(clearance, OverviewCamera::kFitMargin - 1e-3);
  // The least distance: a thousandth of it nearer is too near.
  EXPECT_LT(clearance, OverviewCamera::kFitMargin + 0.01);
  EXPECT_GT(ZoomOf(view), 1.2);  // backed off: from the nearest the map is not all in the frame
  EXPECT_LE(ZoomOf(view), OverviewCamera::kMaxZoom);

  std::vector<render::UavPose> cluster;
  Spread(&cluster, 10, 300, 500, 200);
  OverviewCamera near(paper);
  const render::CameraView close = Settled(&near, cluster);
  EXPECT_EQ(near.district(), nullptr);
  EXPECT_NEAR(ZoomOf(close), 1.0, 1e-6);
  EXPECT_GT(Clearance(close, PositionsOf(cluster)), OverviewCamera::kFitMargin);
  // It looks at the cluster's middle.
  const auto middle = render::ProjectToPixel(close.spec, close.pose, Eigen::Vector3d(400, 600, 0));
  ASSERT_TRUE(middle.has_value());
  EXPECT_NEAR(middle->x(), 640.0, 0.5);
  EXPECT_NEAR(middle->y(), 360.0, 0.5);
}

// 1,000 UAVs over the city's 12.5 km map do not fit one frame: the camera follows the district
// with the most of them (a cluster of 60 over x 6-8 km, y 3-5 km, among 940 spread evenly, about 24
// a district), holds all of it in the frame, and names it.
TEST(OverviewCamera, FollowsTheBusiestDistrictOfAFleetTooLargeForOneFrame) {
  const world::GridMap city{12500.0, 100};
  std::vector<render::UavPose> fleet;
  Spread(&fleet, 940, 0, 0, 12500);
  Spread(&fleet, 60, 6100, 3100, 1800);
  OverviewCamera camera(city);
  const render::CameraView view = Settled(&camera, fleet);
  ASSERT_NE(camera.district(), nullptr);
  const District& d = *camera.district();
  EXPECT_EQ(d.x0_m, 6000.0);
  EXPECT_EQ(d.y0_m, 3000.0);
  EXPECT_EQ(d.side_m, kDistrictM);
  EXPECT_GE(d.uavs, 60);
  std::vector<Eigen::Vector3d> corners;
  for (double z : {0.0, 100.0}) {
    for (double x : {6000.0, 8000.0}) {
      for (double y : {3000.0, 5000.0}) corners.emplace_back(x, y, z);
    }
  }
  // All of the district, from the least distance that holds it.
  EXPECT_GE(Clearance(view, corners), OverviewCamera::kFitMargin - 1e-3);
  EXPECT_LT(Clearance(view, corners), OverviewCamera::kFitMargin + 0.01);
  EXPECT_LE(ZoomOf(view), OverviewCamera::kMaxZoom);
  EXPECT_EQ(d.Caption(1000),
            "district x 6.0-8.0 km, y 3.0-5.0 km: " + std::to_string(d.uavs) + " of 1000 UAVs");

  // Gathered into the paper's map size, the same fleet fits again and the district is let go.
  std::vector<render::UavPose> gathered;
  Spread(&gathered, 1000, 5000, 5000, 1250);
  Settled(&camera, gathered, 1);
  EXPECT_EQ(camera.district(), nullptr);
}

// The district with the most UAVs wins; ties go to the first from the south-west, rows before
// columns; the last row and column lie against the map's edges; a map smaller than a district is
// one district.
TEST(BusiestDistrict, IsTheWindowWithTheMostUavsFirstFromTheSouthWest) {
  const world::GridMap city{12500.0, 100};
  std::vector<render::UavPose> uavs;
  Spread(&uavs, 30, 5100, 7100, 1800);  // only the district at (5.0, 7.0) km holds all 30
  Spread(&uavs, 10, 500, 500, 1000);
  District d = BusiestDistrict(city, uavs, nullptr);
  EXPECT_EQ(d.x0_m, 5000.0);
  EXPECT_EQ(d.y0_m, 7000.0);
  EXPECT_EQ(d.side_m, 2000.0);
  EXPECT_EQ(d.uavs, 30);
  EXPECT_EQ(d.Caption(40), "district x 5.0-7.0 km, y 7.0-9.0 km: 30 of 40 UAVs");

  // Two clusters of 20, one further north, one further east: the southern one.
  std::vector<render::UavPose> tie;
  Spread(&tie, 20, 2100, 9100, 1800);
  Spread(&tie, 20, 9100, 2100, 1800);
  d = BusiestDistrict(city, tie, nullptr);
  EXPECT_EQ(d.x0_m, 9000.0);
  EXPECT_EQ(d.y0_m, 2000.0);
  // Side by side on one row: the western one.
  tie.clear();
  Spread(&tie, 20, 8100, 4100, 1800);
  Spread(&tie, 20, 1100, 4100, 1800);
  d = BusiestDistrict(city, tie, nullptr);
  EXPECT_EQ(d.x0_m, 1000.0);
  EXPECT_EQ(d.y0_m, 4000.0);

  // On a 3.2 km map the corners are 0, 500, 1000 and, against the far edges, 1200 m: of them
  // only 1200 m has both 1,300 m and 3,150 m in its 2 km.
  const world::GridMap small{3200.0, 32};
  d = BusiestDistrict(small, {At(1300, 1300), At(3150, 3150), At(2000, 2500)}, nullptr);
  EXPECT_EQ(d.x0_m, 1200.0);
  EXPECT_EQ(d.y0_m, 1200.0);
  EXPECT_EQ(d.uavs, 3);

  const world::GridMap paper{1250.0, 10};
  d = BusiestDistrict(paper, {At(10, 10), At(1240, 1240)}, nullptr);
  EXPECT_EQ(d.x0_m, 0.0);
  EXPECT_EQ(d.y0_m, 0.0);
  EXPECT_EQ(d.side_m, 1250.0);
  EXPECT_EQ(d.uavs, 2);
}

// The district followed is kept, its count brought up to date, until another holds more than 3
// and more than half as many again as it does.
TEST(BusiestDistrict, KeepsTheDistrictFollowedUntilAnotherClearlyHasMore) {
  const world::GridMap city{12500.0, 100};
  std::vector<render::UavPose> a;
  Spread(&a, 30, 5100, 7100, 1800);
  District current = BusiestDistrict(city, a, nullptr);
  current.uavs = 999;  // stale: recounted
  for (const auto& [b_uavs, switches] :
       {std::pair{33, false}, std::pair{45, false}, std::pair{46, true}, std::pair{60, true}}) {
    std::vector<render::UavPose> uavs = a;
    Spread(&uavs, b_uavs, 1100, 1100, 1800);  // district (1.0, 1.0) km
    const District d = BusiestDistrict(city, uavs, &current);
    EXPECT_EQ(d.x0_m, switches ? 1000.0 : 5000.0) << b_uavs << " against 30";
    EXPECT_EQ(d.uavs, switches ? b_uavs : 30) << b_uavs << " against 30";
  }
  // A district gone empty goes to any other with more than 3.
  std::vector<render::UavPose> elsewhere = {At(1100, 1100), At(2900, 2900), At(1100, 2900),
                                            At(2900, 1100)};
  EXPECT_EQ(BusiestDistrict(city, elsewhere, &current).x0_m, 1000.0);
  elsewhere.pop_back();
  EXPECT_EQ(BusiestDistrict(city, elsewhere, &current).x0_m, 5000.0);
}

// A generated fleet of 40 UAVs and 16 towers over a 6 km map, more than the HUD has rows for
// (their summaries: HudTest.ALargeFleetAndManyTowersAreSummarisedWhereTheirRowsWere) and more than
// one overview frame holds (the district followed: OverviewCamera.FollowsTheBusiestDistrict...):
// the whole pipeline writes its video, a frame a sample.
TEST(RunVideo, AnOverviewOfALargeFleetIsWritten) {
  const ScratchDir dir("run_video_large");
  render::VideoWriter::QuietLibraryLogs();
  const Scenario s = LoadBuiltinScenario(
      "city", {ParseOverride("fleet.uavs=40"), ParseOverride("map.size_m=6000"),
               ParseOverride("map.regions_per_side=48"), ParseOverride("towers.count=16")});
  Simulation sim(s);
  RunVideo video(s);
  video.Sample(sim);
  while (sim.time_s() < 4.0 - 1e-9) {
    sim.Step();
    if (video.Due(sim)) video.Sample(sim);
  }
  EXPECT_EQ(video.Write(dir / "overview.mp4", sim), 3);
  EXPECT_EQ(DecodeVideo(dir / "overview.mp4").frames.size(), 3u);
}

}  // namespace
}  // namespace uavsim::pipeline
