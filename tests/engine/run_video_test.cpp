// A run's videos drawn on several threads: the same bytes as on one, every frame in order.
#include "uavsim/engine/run_video.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "support/files.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::engine {
namespace {

using testing::ReadFile;
using testing::ScratchDir;

// 60 s of the paper scenario with 20 s epochs: 31 frames over three scenes, so each thread
// builds scenes of its own as the epochs change.
Scenario Short() {
  return LoadPaperScenario({{"fleet.epoch_s", "20"}});
}

struct Video {
  int frames = 0;
  std::string bytes;
};

/// The overview (`onboard_uav` -1) or a UAV's video of `duration_s` of Short(), drawn on
/// `threads`.
Video Make(int threads, int onboard_uav, const std::filesystem::path& file,
           double duration_s = 60.0) {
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
  v.frames = onboard_uav < 0 ? video.Write(file, sim, threads)
                             : video.WriteOnboard(file, sim, onboard_uav, threads);
  v.bytes = ReadFile(file);
  return v;
}

/// The video drawn on one thread and on `threads`: the same 31 frames, the same bytes.
void ExpectTheBytesOfOneThread(int onboard_uav, int threads, const std::string& name) {
  const ScratchDir dir(name);
  const Video one = Make(1, onboard_uav, dir / "one.mp4");
  const Video more = Make(threads, onboard_uav, dir / "more.mp4");
  EXPECT_EQ(one.frames, 31);
  EXPECT_EQ(more.frames, 31);
  ASSERT_GT(one.bytes.size(), 1000u);
  EXPECT_TRUE(one.bytes == more.bytes)
      << "the video drawn on " << threads << " threads differs from the one drawn on 1";
}

TEST(RunVideo, TheOverviewHasTheSameBytesOnOneThreadOrThree) {
  ExpectTheBytesOfOneThread(-1, 3, "run_video_overview");
}

TEST(RunVideo, AnOnboardVideoHasTheSameBytesOnOneThreadOrTwo) {
  ExpectTheBytesOfOneThread(2, 2, "run_video_onboard");
}

TEST(RunVideo, AVideoOfARunNotYetStartedShowsItsFirstInstant) {
  const ScratchDir dir("run_video_unstarted");
  EXPECT_EQ(Make(2, -1, dir / "start.mp4", 0.0).frames, 1);
}

TEST(RunVideo, NeedsAThreadToDrawOn) {
  const ScratchDir dir("run_video_no_thread");
  EXPECT_THROW(Make(0, -1, dir / "none.mp4", 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace uavsim::engine
