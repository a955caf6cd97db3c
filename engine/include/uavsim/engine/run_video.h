// The videos of a run, H.264 at 30 frames/s with simulated time compressed 60x. The simulation
// samples the fleet while it runs; each video is rendered and encoded from the same samples
// afterwards, so every video of a run shows the same instants:
//   - the overview (`uavsim run --video`): a camera that follows the fleet, 1280 x 720, a marker
//     on every live UAV and a HUD of the clock, the policy, every UAV's battery (a bolt on those
//     charging) and every tower's data;
//   - a UAV's own camera (`--onboard-video UAV`): its gimbal camera (CameraSpec's FoV and pitch,
//     nadir by default) at its simulated pose with its own body hidden, 640 x 480, the clock and
//     the UAV's height, battery and mode.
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

  /// Whether `uav` is a UAV of `scenario`, as an onboard video's must be: std::invalid_argument
  /// naming the allowed ids otherwise.
  static void CheckOnboardUav(const Scenario& scenario, int uav);

  /// Whether the tick just stepped is a video frame's time (every kSpeedup / kFps = 2 s).
  bool Due(const Simulation& sim) const { return sim.tick() % every_ == 0; }
  /// Records the fleet and towers as they are now.
  void Sample(const Simulation& sim);

  /// Renders and encodes every sample to `file` from the overview camera; returns the number of
  /// frames. Frames are drawn on the calling thread and encoded on the encoder's.
  int Write(const std::filesystem::path& file, const Simulation& sim) const;
  /// Renders and encodes every sample to `file` from UAV `uav`'s own camera (held at its last
  /// live pose once it is dead); returns the number of frames. `uav` is checked by CheckOnboardUav
  /// before anything is written.
  int WriteOnboard(const std::filesystem::path& file, const Simulation& sim, int uav) const;

 private:
  struct VideoSample {
    int epoch = 0;
    double t_s = 0.0;
    std::vector<render::UavPose> uavs;  ///< every UAV, dead ones included, by id
    std::vector<FlightMode> modes;      ///< by id
    render::HudState hud;
  };
  /// The one path both videos take: scenes per epoch, camera, rendering, HUD, encoding.
  /// `onboard_uav` -1 films the overview.
  int Encode(const std::filesystem::path& file, const Simulation& sim, int onboard_uav) const;

  std::int64_t every_ = 1;
  std::vector<VideoSample> samples_;
};

}  // namespace uavsim::engine
