// A run's videos: the same samples give the same bytes, over scenes that change with the epochs.
#include "uavsim/engine/run_video.h"

#include <gtest/gtest.h>

#include <string>

#include "support/files.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::engine {
namespace {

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

}  // namespace
}  // namespace uavsim::engine
