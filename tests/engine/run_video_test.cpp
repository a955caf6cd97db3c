// A run's videos: the same samples give the same bytes, over scenes that change with the epochs,
// and a UAV's video shows what the renderer draws from its camera.
#include "uavsim/engine/run_video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

namespace uavsim::engine {
namespace {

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

}  // namespace
}  // namespace uavsim::engine
