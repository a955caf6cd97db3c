#include "uavsim/pipeline/run_video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "uavsim/engine/data_dir.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/dataset.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::pipeline {

using engine::FlightMode;
using engine::Scenario;
using engine::Simulation;
using engine::TowerState;
using engine::UavState;

namespace {

constexpr int kOverviewWidth = 1280;
constexpr int kOverviewHeight = 720;
// A UAV's camera films at 4:3, the shape of a survey camera's sensor: with the dataset's 84 deg
// vertical FoV that is 100 deg across, where 16:9 would stretch to 116 deg. 640 x 480 keeps the
// frame cheap to render and encode.
constexpr int kOnboardWidth = 640;
constexpr int kOnboardHeight = 480;
// The dataset's haze (1.5e-3 per m) would wash out a view across a kilometre; the overview sees
// through a clearer sky. A UAV's camera, 100 m up, sees the dataset's.
constexpr double kOverviewHazePerM = 4e-4;
// From the overview a plume's puffs are 1-2.5 pixels apart: merged in runs spanning 8 pixels, the
// plumes keep their outline and density, and the video draws faster than with the dataset's 2
// (about 30 % at 6 pixels, 6 % more at 8: docs/rendering.md). Its ground is coarse: from a
// kilometre off the macro texture's shades look the same sampled every 31 m.
constexpr double kOverviewSmokeMergePx = 8.0;

std::vector<Eigen::Vector3d> PositionsOf(const std::vector<render::UavPose>& uavs) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(uavs.size());
  for (const render::UavPose& u : uavs) out.push_back(u.p_W);
  return out;
}

int CountOver(const District& d, const std::vector<render::UavPose>& uavs) {
  return static_cast<int>(std::count_if(
      uavs.begin(), uavs.end(), [&](const render::UavPose& u) { return d.Contains(u.p_W); }));
}

render::MarkerState MarkerStateOf(FlightMode mode) {
  switch (mode) {
    case FlightMode::kLanded:
    case FlightMode::kCharging:
      return render::MarkerState::kOnPanel;
    case FlightMode::kFalling:
    case FlightMode::kEmergency:
    case FlightMode::kGrounded:
      return render::MarkerState::kFalling;
    case FlightMode::kSurvey:
    case FlightMode::kTransit:
    case FlightMode::kDead:  // never marked: dead UAVs are not drawn
      break;
  }
  return render::MarkerState::kFlying;
}

/// What is painted over a frame once it is drawn: the onboard camera's clock and caption, or the
/// overview's outline of the district it follows (if any), UAV markers and HUD.
struct Overlay {
  double t_s = 0.0;
  std::string caption;
  std::vector<render::ImagePoint> outline;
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

/// The onboard camera: the first camera `uav` carries (its gimbal and field of view) at the
/// onboard video's size.
render::CameraSpec OnboardSpec(const Scenario& scenario, int uav) {
  render::CameraSpec spec = render::SpecOf(*sensors::CamerasOf(scenario.sensors, uav).front());
  spec.width = kOnboardWidth;
  spec.height = kOnboardHeight;
  return spec;
}

/// Points `view` from `uav`'s gimbal, hiding its own body. A dead UAV's camera stays where it
/// last was alive: its body may have been removed.
void AimOnboard(const render::UavPose& self, int uav, const std::vector<int>& live, render::CameraView* view) {
  const auto hidden = std::find(live.begin(), live.end(), uav);
  if (hidden != live.end()) {
    view->pose = render::GimbalCameraPose(self.p_W, self.q_WB, view->spec.gimbal_pitch_rad, view->spec.gimbal_yaw_rad);
    view->hidden_uav = static_cast<int>(hidden - live.begin());
  } else {
    view->hidden_uav = -1;
  }
}

/// The UAVs still alive, by id, with their poses in `poses` in the same order.
std::vector<int> LiveUavs(const std::vector<render::UavPose>& uavs, const std::vector<FlightMode>& modes,
                          std::vector<render::UavPose>* poses) {
  std::vector<int> live;
  poses->clear();
  for (std::size_t id = 0; id < uavs.size(); ++id) {
    if (modes[id] == FlightMode::kDead) continue;
    poses->push_back(uavs[id]);
    live.push_back(static_cast<int>(id));
  }
  return live;
}

/// From a kilometre away a UAV is under a pixel: a marker shows where each live one is (each one
/// over the district, when the camera follows one). `poses[j]` is UAV `live[j]`'s.
std::vector<render::UavMarker> Markers(const std::vector<render::UavPose>& poses, const std::vector<int>& live,
                                       const std::vector<FlightMode>& modes, const District* district,
                                       const render::CameraView& view) {
  std::vector<render::UavMarker> markers;
  for (std::size_t j = 0; j < live.size(); ++j) {
    if (district != nullptr && !district->Contains(poses[j].p_W)) continue;
    const auto pixel = render::ProjectToPixel(view.spec, view.pose, poses[j].p_W);
    if (pixel) markers.push_back({pixel->x(), pixel->y(), live[j], MarkerStateOf(modes[live[j]])});
  }
  return markers;
}

/// The district's outline on the ground in pixels, or none while a corner is behind the camera.
std::vector<render::ImagePoint> DistrictOutline(const District& district, const render::CameraView& view) {
  std::vector<render::ImagePoint> outline;
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, std::pair{1.0, 0.0}, std::pair{1.0, 1.0}, std::pair{0.0, 1.0}}) {
    const auto pixel = render::ProjectToPixel(
        view.spec, view.pose,
        Eigen::Vector3d(district.x0_m + x * district.side_m, district.y0_m + y * district.side_m, 0.0));
    if (!pixel) return {};
    outline.push_back({pixel->x(), pixel->y()});
  }
  return outline;
}

}  // namespace

bool District::Contains(const Eigen::Vector3d& p_W) const {
  return p_W.x() >= x0_m && p_W.x() <= x0_m + side_m && p_W.y() >= y0_m && p_W.y() <= y0_m + side_m;
}

std::string District::Caption(int live) const {
  char text[128];
  std::snprintf(text, sizeof text, "district x %.1f-%.1f km, y %.1f-%.1f km: %d of %d UAVs",
                x0_m / 1000.0, (x0_m + side_m) / 1000.0, y0_m / 1000.0, (y0_m + side_m) / 1000.0,
                uavs, live);
  return text;
}

District BusiestDistrict(const world::GridMap& map, const std::vector<render::UavPose>& uavs,
                         const District* current) {
  const double side = std::min(kDistrictM, map.size_m);
  std::vector<double> corners;
  for (int k = 0; k * kDistrictStepM + side < map.size_m; ++k)
    corners.push_back(k * kDistrictStepM);
  corners.push_back(map.size_m - side);
  District best;
  best.uavs = -1;
  for (double y0 : corners) {
    for (double x0 : corners) {
      District d{x0, y0, side, 0};
      d.uavs = CountOver(d, uavs);
      if (d.uavs > best.uavs) best = d;
    }
  }
  if (current != nullptr) {
    District kept = *current;
    kept.uavs = CountOver(kept, uavs);
    if (best.uavs <= kept.uavs + std::max<double>(kSwitchUavs, kSwitchShare * kept.uavs))
      return kept;
  }
  return best;
}

render::CameraSpec OverviewCamera::Spec() {
  render::CameraSpec spec;
  spec.width = kOverviewWidth;
  spec.height = kOverviewHeight;
  spec.vertical_fov_rad = 50.0 * std::numbers::pi / 180.0;
  spec.near_m = 2.0;
  spec.smoke_merge_px = kOverviewSmokeMergePx;
  spec.coarse_ground = true;
  return spec;
}

OverviewCamera::OverviewCamera(const world::GridMap& map)
    : map_(map), centre_(0.5 * map.size_m, 0.5 * map.size_m, 0.0) {}

void OverviewCamera::Follow(const std::vector<render::UavPose>& uavs, render::CameraView* view) {
  if (!uavs.empty()) {
    const std::vector<Eigen::Vector3d> points = PositionsOf(uavs);
    Eigen::AlignedBox3d extent;
    for (const Eigen::Vector3d& p : points) extent.extend(p);
    Eigen::Vector3d middle = extent.center();
    middle.z() = 0.0;
    if (Fits(points, middle, district_ ? kReturnZoom : kMaxZoom, view)) {
      district_.reset();
      centre_ += kGlide * (middle - centre_);
      zoom_ += kGlide * (ZoomToFit(points, view) - zoom_);
    } else {
      district_ = BusiestDistrict(map_, uavs, district());
      const District& d = *district_;
      centre_ += kGlide *
                 (Eigen::Vector3d(d.x0_m + 0.5 * d.side_m, d.y0_m + 0.5 * d.side_m, 0.0) - centre_);
      // All of the district, from the ground to the highest UAV, so that the frame stays still
      // while UAVs cross it.
      std::vector<Eigen::Vector3d> corners;
      for (double z : {0.0, std::max(extent.max().z(), 0.0)}) {
        for (double x : {d.x0_m, d.x0_m + d.side_m}) {
          for (double y : {d.y0_m, d.y0_m + d.side_m}) corners.emplace_back(x, y, z);
        }
      }
      zoom_ += kGlide * (ZoomToFit(corners, view) - zoom_);
    }
  }
  view->pose = PoseAt(centre_, zoom_);
}

render::CameraPose OverviewCamera::PoseAt(const Eigen::Vector3d& centre, double zoom) {
  return render::LookAtCameraPose(centre + zoom * Eigen::Vector3d(0.0, -kCameraBackM, kCameraUpM),
                                  centre);
}

bool OverviewCamera::Fits(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre,
                          double zoom, render::CameraView* view) const {
  view->pose = PoseAt(centre, zoom);
  const double margin = kFitMargin * view->spec.height;
  for (const Eigen::Vector3d& p : points) {
    const auto pixel = render::ProjectToPixel(view->spec, view->pose, p);
    if (!pixel || pixel->x() < margin || pixel->x() > view->spec.width - margin ||
        pixel->y() < margin || pixel->y() > view->spec.height - margin) {
      return false;
    }
  }
  return true;
}

double OverviewCamera::ZoomToFit(const std::vector<Eigen::Vector3d>& points,
                                 render::CameraView* view) const {
  // Backing off shrinks what is filmed towards the frame's centre, so the least zoom that fits is
  // found by bisection (to a thousandth of the distance).
  if (Fits(points, centre_, 1.0, view)) return 1.0;
  double lo = 1.0, hi = kMaxZoom;
  for (int k = 0; k < 11; ++k)
    (Fits(points, centre_, 0.5 * (lo + hi), view) ? hi : lo) = 0.5 * (lo + hi);
  return hi;
}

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
    s.hud.uav_falling.push_back(u.mode == FlightMode::kFalling);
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
  if (sensors::CamerasOf(scenario.sensors, uav).empty()) {
    throw std::invalid_argument("UAV " + std::to_string(uav) +
                                " carries no camera; allowed: a UAV that [[sensors]] gives one");
  }
}

int RunVideo::WriteOnboard(const std::filesystem::path& file, const Simulation& sim,
                           int uav) const {
  CheckOnboardUav(sim.scenario(), uav);
  return Encode(file, sim, uav);
}

RunVideoRecorder::RunVideoRecorder(const Scenario& scenario, bool overview, std::optional<int> onboard_uav)
    : video_(scenario), overview_(overview), onboard_uav_(onboard_uav) {
  if (onboard_uav) RunVideo::CheckOnboardUav(scenario, *onboard_uav);
}

void RunVideoRecorder::Observe(const Simulation& sim) {
  if (video_.Due(sim)) video_.Sample(sim);
}

engine::RunRecorder::SummaryEntries RunVideoRecorder::Finish(const Simulation& sim,
                                                             const std::filesystem::path& out_dir) {
  SummaryEntries entries;
  if (overview_) entries.emplace_back("video_frames", video_.Write(out_dir / "video.mp4", sim));
  if (onboard_uav_) {
    const int uav = *onboard_uav_;
    entries.emplace_back("onboard_video_uav", uav);
    entries.emplace_back("onboard_video_frames",
                         video_.WriteOnboard(out_dir / ("onboard_" + std::to_string(uav) + ".mp4"), sim, uav));
  }
  return entries;
}

int RunVideo::Encode(const std::filesystem::path& file, const Simulation& sim,
                     int onboard_uav) const {
  const Scenario& scenario = sim.scenario();
  const bool onboard = onboard_uav >= 0;
  render::CameraView view;
  view.spec = onboard ? OnboardSpec(scenario, onboard_uav) : OverviewCamera::Spec();
  render::VideoWriter video(file, view.spec.width, view.spec.height, kFps);
  // Every tower's data bar on one scale: the most any tower holds by the end.
  double max_frames = 1.0;
  for (const TowerState& t : sim.towers()) max_frames = std::max(max_frames, static_cast<double>(t.frames));

  render::AssetLibrary assets(engine::AssetsDir());
  const render::SceneBuilder builder(assets);
  render::OsMesaBackend backend(assets);
  render::Hud hud;
  render::SceneLayout layout;
  layout.map = scenario.map;
  layout.wind_xy_mps = scenario.weather.wind_mps.head<2>();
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
      render::DrawOutline(frame.rgb, overlay.outline);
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
    live = LiveUavs(s.uavs, s.modes, &snapshot.uavs);
    Overlay overlay;
    overlay.t_s = s.t_s;
    if (onboard) {
      const render::UavPose& self = s.uavs[onboard_uav];
      AimOnboard(self, onboard_uav, live, &view);
      overlay.caption =
          OnboardCaption(onboard_uav, self, s.modes[onboard_uav], s.hud.uav_soc[onboard_uav]);
    } else {
      overview.Follow(snapshot.uavs, &view);
      const District* district = overview.district();
      overlay.markers = Markers(snapshot.uavs, live, s.modes, district, view);
      overlay.hud = s.hud;
      overlay.hud.max_tower_frames = max_frames;
      if (district != nullptr) {
        overlay.hud.view = district->Caption(static_cast<int>(live.size()));
        overlay.outline = DistrictOutline(*district, view);
      }
    }
    if (backend.RenderNext(snapshot, view, {}, &frame)) paint_and_encode(in_flight);
    in_flight = std::move(overlay);
  }
  if (backend.FinishFrames(&frame)) paint_and_encode(in_flight);
  video.Finish();
  return video.frames_written();
}

}  // namespace uavsim::pipeline
