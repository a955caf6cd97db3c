#include "uavsim/engine/run_video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "uavsim/render/asset_library.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/dataset.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::engine {
namespace {

constexpr int kOverviewWidth = 1280;
constexpr int kOverviewHeight = 720;
// A UAV's camera films at 4:3, the shape of a survey camera's sensor: with the dataset's 84 deg
// vertical FoV that is 100 deg across, where 16:9 would stretch to 116 deg. 640 x 480 keeps the
// frame cheap to render and encode.
constexpr int kOnboardWidth = 640;
constexpr int kOnboardHeight = 480;
// The overview camera hangs south of the middle of the fleet and above it, looking down at 50 deg,
// at least this far off; it backs away along its line of sight, up to kMaxZoom times as far, when
// the fleet does not fit the frame with kFitMargin of the frame's height to spare all round. At
// the farthest it sees the whole 1.25 km map within its 4 km far plane.
constexpr double kCameraBackM = 750.0;
constexpr double kCameraUpM = 900.0;
constexpr double kMaxZoom = 2.5;
constexpr double kFitMargin = 0.05;
// Each frame the camera moves this fraction of the way to where it should be, so it glides
// rather than jumps (about 10 frames, a third of a video second, to settle).
constexpr double kGlide = 0.1;
// The dataset's haze (1.5e-3 per m) would wash out a view across a kilometre; the overview sees
// through a clearer sky. A UAV's camera, 100 m up, sees the dataset's.
constexpr double kOverviewHazePerM = 4e-4;
// From the overview a plume's puffs are 1-2.5 pixels apart: merged in runs spanning 8 pixels, the
// plumes keep their outline and density, and the video draws faster than with the dataset's 2
// (about 30 % at 6 pixels, 6 % more at 8: docs/rendering.md). Its ground is coarse: from a
// kilometre off the macro texture's shades look the same sampled every 31 m.
constexpr double kOverviewSmokeMergePx = 8.0;

/// The overview camera's aim and distance, carried from frame to frame so that it glides.
class OverviewCamera {
 public:
  explicit OverviewCamera(const world::GridMap& map) : centre_(0.5 * map.size_m, 0.5 * map.size_m, 0.0) {}

  /// Turns `view` towards the middle of the UAVs' extent and backs it off until they all fit.
  void Follow(const std::vector<render::UavPose>& uavs, render::CameraView* view) {
    if (!uavs.empty()) {
      Eigen::AlignedBox3d extent;
      for (const render::UavPose& u : uavs) extent.extend(u.p_W);
      Eigen::Vector3d middle = extent.center();
      middle.z() = 0.0;
      centre_ += kGlide * (middle - centre_);
      // Backing off shrinks the fleet towards the frame's centre, so the least zoom that fits is
      // found by bisection (to a thousandth of the distance).
      double needed = 1.0;
      if (!Fits(uavs, needed, view)) {
        double lo = 1.0, hi = kMaxZoom;
        for (int k = 0; k < 11; ++k) (Fits(uavs, 0.5 * (lo + hi), view) ? hi : lo) = 0.5 * (lo + hi);
        needed = hi;
      }
      zoom_ += kGlide * (needed - zoom_);
    }
    Aim(zoom_, view);
  }

 private:
  void Aim(double zoom, render::CameraView* view) const {
    view->pose = render::LookAtCameraPose(centre_ + zoom * Eigen::Vector3d(0.0, -kCameraBackM, kCameraUpM), centre_);
  }
  /// Whether every UAV is in the frame, kFitMargin clear of its edges, with the camera at `zoom`.
  bool Fits(const std::vector<render::UavPose>& uavs, double zoom, render::CameraView* view) const {
    Aim(zoom, view);
    const double margin = kFitMargin * view->spec.height;
    for (const render::UavPose& u : uavs) {
      const auto pixel = render::ProjectToPixel(view->spec, view->pose, u.p_W);
      if (!pixel || pixel->x() < margin || pixel->x() > view->spec.width - margin || pixel->y() < margin ||
          pixel->y() > view->spec.height - margin) {
        return false;
      }
    }
    return true;
  }

  Eigen::Vector3d centre_;  ///< where it looks, on the ground [m]
  double zoom_ = 1.0;       ///< its distance, in multiples of the nearest
};

render::MarkerState MarkerStateOf(FlightMode mode) {
  switch (mode) {
    case FlightMode::kLanded:
    case FlightMode::kCharging:
      return render::MarkerState::kOnPanel;
    case FlightMode::kFalling:
      return render::MarkerState::kFalling;
    case FlightMode::kSurvey:
    case FlightMode::kTransit:
    case FlightMode::kDead:  // never marked: dead UAVs are not drawn
      break;
  }
  return render::MarkerState::kFlying;
}

/// What is painted over a frame once it is drawn: the onboard camera's clock and caption, or the
/// overview's UAV markers and HUD.
struct Overlay {
  double t_s = 0.0;
  std::string caption;
  std::vector<render::UavMarker> markers;
  render::HudState hud;
};

/// "UAV 3 · 101 m · 87 % · survey", or "UAV 3 · dead".
std::string OnboardCaption(int uav, const render::UavPose& pose, FlightMode mode, double soc) {
  char text[96];
  if (mode == FlightMode::kDead) {
    std::snprintf(text, sizeof text, "UAV %d \u00b7 dead", uav);
  } else {
    std::snprintf(text, sizeof text, "UAV %d \u00b7 %.0f m \u00b7 %.0f %% \u00b7 %s", uav, pose.p_W.z(),
                  100.0 * std::clamp(soc, 0.0, 1.0), ModeName(mode).data());
  }
  return text;
}

}  // namespace

RunVideo::RunVideo(const Scenario& scenario)
    : every_(std::llround(kSpeedup / kFps * scenario.simulation.physics_hz)) {}

void RunVideo::Sample(const Simulation& sim) {
  VideoSample s;
  s.epoch = sim.scenario().plan.EpochAt(sim.time_s());
  s.t_s = sim.time_s();
  s.hud.t_s = sim.time_s();
  s.hud.policy = sim.scenario().scheduling.policy;
  for (const UavState& u : sim.uavs()) {
    s.uavs.push_back({u.body.p_W, u.body.q_WB});
    s.modes.push_back(u.mode);
    s.hud.uav_soc.push_back(u.battery.state_of_charge());
    s.hud.uav_charging.push_back(u.mode == FlightMode::kCharging);
    s.hud.uav_dead.push_back(u.mode == FlightMode::kDead);
  }
  for (const TowerState& t : sim.towers()) s.hud.tower_frames.push_back(t.frames);
  samples_.push_back(std::move(s));
}

int RunVideo::Write(const std::filesystem::path& file, const Simulation& sim) const {
  return Encode(file, sim, -1);
}

void RunVideo::CheckOnboardUav(const Scenario& scenario, int uav) {
  const int uavs = scenario.uav_count();
  if (uav < 0 || uav >= uavs) {
    throw std::invalid_argument("no UAV " + std::to_string(uav) + " in a fleet of " + std::to_string(uavs) +
                                "; allowed: 0 to " + std::to_string(uavs - 1) + " (the uav ids of telemetry.csv)");
  }
}

int RunVideo::WriteOnboard(const std::filesystem::path& file, const Simulation& sim,
                           int uav) const {
  CheckOnboardUav(sim.scenario(), uav);
  return Encode(file, sim, uav);
}

int RunVideo::Encode(const std::filesystem::path& file, const Simulation& sim,
                     int onboard_uav) const {
  const Scenario& scenario = sim.scenario();
  const bool onboard = onboard_uav >= 0;
  render::CameraView view;
  if (onboard) {
    view.spec.width = kOnboardWidth;
    view.spec.height = kOnboardHeight;
  } else {
    view.spec.width = kOverviewWidth;
    view.spec.height = kOverviewHeight;
    view.spec.vertical_fov_rad = 50.0 * std::numbers::pi / 180.0;
    view.spec.near_m = 2.0;
    view.spec.smoke_merge_px = kOverviewSmokeMergePx;
    view.spec.coarse_ground = true;
  }
  render::VideoWriter video(file, view.spec.width, view.spec.height, kFps);
  // Every tower's data bar on one scale: the most any tower holds by the end.
  double max_frames = 1.0;
  for (const TowerState& t : sim.towers()) max_frames = std::max(max_frames, static_cast<double>(t.frames));

  render::AssetLibrary assets(UAVSIM_ASSETS_DIR);
  const render::SceneBuilder builder(assets);
  render::OsMesaBackend backend(assets);
  render::Hud hud;
  render::SceneLayout layout;
  layout.map = scenario.map;
  for (const world::TowerSpec& t : scenario.towers)
    layout.towers.push_back({t.base_xy_m, t.height_m});
  layout.layout_seed = render::RunLayoutSeed(scenario.seed);  // the dataset's town and fires
  int scene_epoch = -1;
  OverviewCamera overview(scenario.map);
  render::SceneSnapshot snapshot;
  if (!onboard) snapshot.atmosphere.haze_density_per_m = kOverviewHazePerM;
  std::vector<int> live;  // ids of the UAVs in snapshot.uavs
  // One frame in flight: each frame is painted and encoded while the next one is rasterised.
  render::Frame frame;
  Overlay in_flight;  // what to paint on the frame in flight
  const auto paint_and_encode = [&](const Overlay& overlay) {
    if (onboard) {
      hud.DrawClock(frame.rgb, overlay.t_s, overlay.caption);
    } else {
      hud.DrawMarkers(frame.rgb, overlay.markers);
      hud.DrawHud(frame.rgb, overlay.hud);
    }
    video.AddFrame(frame.rgb);
  };
  for (const VideoSample& s : samples_) {
    if (s.epoch != scene_epoch) {
      // A sample taken before the first step is of an epoch not yet begun: the regions are as it
      // will find them.
      const auto& history = sim.region_history();
      layout.states =
          s.epoch < static_cast<int>(history.size()) ? history[s.epoch] : sim.region_states();
      layout.event_seed = render::RunEventSeed(scenario.seed, s.epoch);
      backend.SetScene(builder.Build(layout));
      scene_epoch = s.epoch;
    }
    snapshot.t_s = s.t_s;
    snapshot.uavs.clear();
    live.clear();
    for (std::size_t id = 0; id < s.uavs.size(); ++id) {
      if (s.modes[id] == FlightMode::kDead) continue;
      snapshot.uavs.push_back(s.uavs[id]);
      live.push_back(static_cast<int>(id));
    }
    Overlay overlay;
    overlay.t_s = s.t_s;
    if (onboard) {
      // A dead UAV's camera stays where it last was alive: its body may have been removed.
      const render::UavPose& self = s.uavs[onboard_uav];
      const auto hidden = std::find(live.begin(), live.end(), onboard_uav);
      if (hidden != live.end()) {
        view.pose = render::GimbalCameraPose(self.p_W, self.q_WB, view.spec.gimbal_pitch_rad);
        view.hidden_uav = static_cast<int>(hidden - live.begin());
      } else {
        view.hidden_uav = -1;
      }
      overlay.caption =
          OnboardCaption(onboard_uav, self, s.modes[onboard_uav], s.hud.uav_soc[onboard_uav]);
    } else {
      overview.Follow(snapshot.uavs, &view);
      // From a kilometre away a UAV is under a pixel: a marker shows where each one is.
      for (std::size_t j = 0; j < live.size(); ++j) {
        const auto pixel = render::ProjectToPixel(view.spec, view.pose, snapshot.uavs[j].p_W);
        if (pixel) {
          overlay.markers.push_back(
              {pixel->x(), pixel->y(), live[j], MarkerStateOf(s.modes[live[j]])});
        }
      }
      overlay.hud = s.hud;
      overlay.hud.max_tower_frames = max_frames;
    }
    if (backend.RenderNext(snapshot, view, {}, &frame)) paint_and_encode(in_flight);
    in_flight = std::move(overlay);
  }
  if (backend.FinishFrames(&frame)) paint_and_encode(in_flight);
  video.Finish();
  return video.frames_written();
}

}  // namespace uavsim::engine
