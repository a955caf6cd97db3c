// The video of a run (`uavsim run --video`): an overview camera that follows the fleet, with a
// HUD of the clock, the policy, every UAV's battery (a bolt on those charging) and every tower's
// data, H.264 1280 x 720 at 30 frames/s, simulated time compressed 60x. The simulation samples
// what the video needs while it runs; the frames are rendered and encoded afterwards.
#pragma once

#include <filesystem>
#include <vector>

#include "uavsim/engine/simulation.h"
#include "uavsim/render/hud.h"
#include "uavsim/render/scene.h"

namespace uavsim::engine {

class RunVideo {
 public:
  static constexpr int kFps = 30;
  static constexpr double kSpeedup = 60.0;  ///< simulated seconds per video second

  explicit RunVideo(const Scenario& scenario);

  /// Whether the tick just stepped is a video frame's time (every kSpeedup / kFps = 2 s).
  bool Due(const Simulation& sim) const { return sim.tick() % every_ == 0; }
  /// Records the fleet and towers as they are now.
  void Sample(const Simulation& sim);
  /// Renders and encodes every sample to `file`; returns the number of frames.
  int Write(const std::filesystem::path& file, const Simulation& sim) const;

 private:
  struct VideoSample {
    int epoch = 0;
    render::SceneSnapshot scene;
    render::HudState hud;
  };
  std::int64_t every_ = 1;
  std::vector<VideoSample> samples_;
};

}  // namespace uavsim::engine
