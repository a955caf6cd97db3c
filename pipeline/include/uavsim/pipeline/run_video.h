// The videos of a run, H.264 at 30 frames/s with simulated time compressed 60x. The simulation
// samples the fleet while it runs; each video is rendered and encoded from the same samples
// afterwards, so every video of a run shows the same instants:
//   - the overview (`uavsim run --video`): a camera that follows the fleet, 1280 x 720, a marker
//     on every live UAV and a HUD of the clock, the policy, every UAV's battery (a bolt on those
//     charging) and every tower's data; a fleet too large for one frame gets the busiest district
//     of the map, its outline and markers on the UAVs over it, and past 20 UAVs or 10 towers the
//     HUD summarises them (docs/rendering.md, "At city scale");
//   - a UAV's own camera (`--onboard-video UAV`): the first camera it carries ([[sensors]]: its
//     gimbal and field of view, the paper's nadir camera by default) at its simulated pose with
//     its own body hidden, 640 x 480, the clock and the UAV's height, battery and mode.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uavsim/engine/run.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/hud.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene.h"
#include "uavsim/world/grid_map.h"

namespace uavsim::pipeline {

/// A square window of the map, which the overview follows when the fleet does not fit its frame.
struct District {
  double x0_m = 0.0;    ///< its south-west corner [m]
  double y0_m = 0.0;    ///< [m]
  double side_m = 0.0;  ///< [m]
  int uavs = 0;         ///< live UAVs over it, its edges included

  /// Whether `p_W` is over the window (edges included), at any height.
  bool Contains(const Eigen::Vector3d& p_W) const;
  /// "district x 4.5-6.5 km, y 2.0-4.0 km: 43 of 998 UAVs", `live` the fleet's live UAVs.
  std::string Caption(int live) const;
};

/// Districts are kDistrictM square (the map's side if that is less), their corners on a
/// kDistrictStepM grid from the map's south-west corner, and those of the last row and column
/// against its north and east edges. The overview holds one at 2.1 times its nearest distance.
inline constexpr double kDistrictM = 2000.0;
inline constexpr double kDistrictStepM = 500.0;
/// A district followed is kept until another holds more than kSwitchUavs and more than
/// kSwitchShare of its own count more live UAVs, so the camera does not hop between districts
/// whose counts differ by a few: over the city's first 1,800 s it moves 6 times, 1.5 to 5.5 video
/// seconds apart, while the fleet flies to new waypoints (15 times with a quarter).
inline constexpr int kSwitchUavs = 3;
inline constexpr double kSwitchShare = 0.5;

/// The district of `map` over which the most of `uavs` fly; ties go to the first from the
/// south-west, rows (south to north) before columns. With `current` (a district of this map), the
/// current one, its count brought up to date, unless the busiest beats it as kSwitchUavs and
/// kSwitchShare say.
District BusiestDistrict(const world::GridMap& map, const std::vector<render::UavPose>& uavs,
                         const District* current);

/// The overview camera, carried from frame to frame so that it glides. It hangs south of what it
/// films and above it, looking down at 50 deg, at least kCameraBackM back and kCameraUpM up; it
/// backs away along its line of sight, up to kMaxZoom times as far, until every live UAV is in
/// the frame with kFitMargin of the frame's height to spare all round. A fleet that does not fit
/// at kMaxZoom (aimed at its middle) is too large for one frame: the camera follows the busiest
/// district instead, backed off to hold all of it, and goes back to the whole fleet once that
/// fits at kReturnZoom.
class OverviewCamera {
 public:
  static constexpr double kCameraBackM = 750.0;
  static constexpr double kCameraUpM = 900.0;
  /// At the farthest it sees the whole of the paper's 1.25 km map within its 4 km far plane.
  static constexpr double kMaxZoom = 2.5;
  static constexpr double kReturnZoom = 0.9 * kMaxZoom;
  static constexpr double kFitMargin = 0.05;
  /// Each frame the camera moves this fraction of the way to where it should be, so it glides
  /// rather than jumps (about 10 frames, a third of a video second, to settle).
  static constexpr double kGlide = 0.1;

  /// What the overview films with: 1280 x 720, 50 deg vertical FoV, a 2 m near plane, smoke
  /// merged in 8-pixel runs and the coarse ground.
  static render::CameraSpec Spec();

  /// Aimed at the middle of `map` at the nearest distance.
  explicit OverviewCamera(const world::GridMap& map);

  /// Turns `view` (its spec as the video films) towards the live `uavs` for the next frame.
  void Follow(const std::vector<render::UavPose>& uavs, render::CameraView* view);
  /// The district followed after the last Follow, or null while the whole fleet is filmed.
  const District* district() const { return district_ ? &*district_ : nullptr; }

 private:
  /// Aimed at `centre` from `zoom` times the nearest distance.
  static render::CameraPose PoseAt(const Eigen::Vector3d& centre, double zoom);
  /// Whether every point is in the frame, kFitMargin clear of its edges, aimed at `centre` from
  /// `zoom` times the nearest distance.
  bool Fits(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre, double zoom,
            render::CameraView* view) const;
  /// The least zoom in [1, kMaxZoom] at which `points` fit around centre_, to a thousandth.
  double ZoomToFit(const std::vector<Eigen::Vector3d>& points, render::CameraView* view) const;

  world::GridMap map_;
  Eigen::Vector3d centre_;  ///< where it looks, on the ground [m]
  double zoom_ = 1.0;       ///< its distance, in multiples of the nearest
  std::optional<District> district_;
};

class RunVideo {
 public:
  static constexpr int kFps = 30;
  static constexpr double kSpeedup = 60.0;  ///< simulated seconds per video second

  explicit RunVideo(const engine::Scenario& scenario);

  /// Whether `uav` is a UAV of `scenario` that carries a camera, as an onboard video's must be:
  /// std::invalid_argument naming what is allowed otherwise.
  static void CheckOnboardUav(const engine::Scenario& scenario, int uav);

  /// Whether the tick just stepped is a video frame's time (every kSpeedup / kFps = 2 s).
  bool Due(const engine::Simulation& sim) const { return sim.tick() % every_ == 0; }
  /// Records the fleet and towers as they are now.
  void Sample(const engine::Simulation& sim);

  /// Renders and encodes every sample to `file` from the overview camera; returns the number of
  /// frames. Frames are drawn on the calling thread and encoded on the encoder's.
  int Write(const std::filesystem::path& file, const engine::Simulation& sim) const;
  /// Renders and encodes every sample to `file` from UAV `uav`'s own camera (held at its last
  /// live pose once it is dead); returns the number of frames. `uav` is checked by CheckOnboardUav
  /// before anything is written.
  int WriteOnboard(const std::filesystem::path& file, const engine::Simulation& sim, int uav) const;

 private:
  struct VideoSample {
    int epoch = 0;
    double t_s = 0.0;
    std::vector<render::UavPose> uavs;  ///< every UAV, dead ones included, by id
    std::vector<engine::FlightMode> modes;  ///< by id
    render::HudState hud;
  };
  /// The one path both videos take: scenes per epoch, camera, rendering, HUD, encoding.
  /// `onboard_uav` -1 films the overview.
  int Encode(const std::filesystem::path& file, const engine::Simulation& sim, int onboard_uav) const;

  std::int64_t every_ = 1;
  std::vector<VideoSample> samples_;
};

/// The videos `uavsim run` is asked for, recorded while the run flies: video.mp4 (the overview)
/// and onboard_<uav>.mp4, from one set of samples so that they show the same instants. Each adds
/// its frame count to summary.json (video_frames; onboard_video_uav and onboard_video_frames).
class RunVideoRecorder : public engine::RunRecorder {
 public:
  /// Throws std::invalid_argument if `onboard_uav` is not a UAV of `scenario` (CheckOnboardUav).
  RunVideoRecorder(const engine::Scenario& scenario, bool overview, std::optional<int> onboard_uav);

  void Observe(const engine::Simulation& sim) override;
  SummaryEntries Finish(const engine::Simulation& sim, const std::filesystem::path& out_dir) override;

 private:
  RunVideo video_;
  bool overview_ = false;
  std::optional<int> onboard_uav_;
};

}  // namespace uavsim::pipeline
