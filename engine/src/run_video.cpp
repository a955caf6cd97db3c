#include "uavsim/engine/run_video.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "uavsim/render/asset_library.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::engine {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;
// The overview camera hangs south of the fleet's centre and above it, looking down at 50 deg:
// high enough to keep a fleet spread over the 1.25 km map in view.
constexpr double kCameraBackM = 750.0;
constexpr double kCameraUpM = 900.0;
// The dataset's haze (1.5e-3 per m) would wash out a view across a kilometre; the overview sees
// through a clearer sky.
constexpr double kOverviewHazePerM = 4e-4;

}  // namespace

RunVideo::RunVideo(const Scenario& scenario)
    : every_(std::llround(kSpeedup / kFps * scenario.simulation.physics_hz)) {}

void RunVideo::Sample(const Simulation& sim) {
  VideoSample s;
  s.epoch = sim.scenario().plan.EpochAt(sim.time_s());
  s.scene.t_s = sim.time_s();
  s.scene.atmosphere.haze_density_per_m = kOverviewHazePerM;
  s.hud.t_s = sim.time_s();
  s.hud.policy = sim.scenario().scheduling.policy;
  for (const UavState& u : sim.uavs()) {
    if (u.mode != FlightMode::kDead) s.scene.uavs.push_back({u.body.p_W, u.body.q_WB});
    s.hud.uav_soc.push_back(u.battery.state_of_charge());
    s.hud.uav_charging.push_back(u.mode == FlightMode::kCharging);
    s.hud.uav_dead.push_back(u.mode == FlightMode::kDead);
  }
  for (const TowerState& t : sim.towers()) s.hud.tower_frames.push_back(t.frames);
  samples_.push_back(std::move(s));
}

int RunVideo::Write(const std::filesystem::path& file, const Simulation& sim) const {
  const Scenario& scenario = sim.scenario();
  render::AssetLibrary assets(UAVSIM_ASSETS_DIR);
  render::OsMesaBackend backend(assets);
  const render::SceneBuilder builder(assets);
  render::Hud hud;
  render::VideoWriter video(file, kWidth, kHeight, kFps);

  render::CameraView view;
  view.spec.width = kWidth;
  view.spec.height = kHeight;
  view.spec.vertical_fov_rad = 50.0 * std::numbers::pi / 180.0;
  view.spec.near_m = 2.0;
  // Every tower's data bar on one scale: the most any tower holds by the end.
  double max_frames = 1.0;
  for (const TowerState& t : sim.towers()) max_frames = std::max(max_frames, static_cast<double>(t.frames));

  render::SceneLayout layout;
  layout.map = scenario.map;
  for (const world::TowerSpec& t : scenario.towers) layout.towers.push_back({t.base_xy_m, t.height_m});
  layout.layout_seed = scenario.seed;
  layout.event_seed = scenario.seed + 1;
  int scene_epoch = -1;
  render::Frame frame;
  Eigen::Vector3d centre(0.5 * scenario.map.size_m, 0.5 * scenario.map.size_m, 0.0);
  for (const VideoSample& s : samples_) {
    if (s.epoch != scene_epoch && s.epoch < static_cast<int>(sim.region_history().size())) {
      layout.states = sim.region_history()[s.epoch];
      backend.SetScene(builder.Build(layout));
      scene_epoch = s.epoch;
    }
    // Follow the fleet's centre, smoothed so the camera glides rather than jumps.
    if (!s.scene.uavs.empty()) {
      Eigen::Vector3d fleet = Eigen::Vector3d::Zero();
      for (const render::UavPose& u : s.scene.uavs) fleet += u.p_W;
      fleet /= static_cast<double>(s.scene.uavs.size());
      fleet.z() = 0.0;
      centre += 0.1 * (fleet - centre);
    }
    view.pose = render::LookAtCameraPose(centre + Eigen::Vector3d(0.0, -kCameraBackM, kCameraUpM), centre);
    backend.Render(s.scene, view, {}, &frame);
    render::HudState state = s.hud;
    state.max_tower_frames = max_frames;
    hud.DrawHud(frame.rgb, state);
    video.AddFrame(frame.rgb);
  }
  video.Finish();
  return video.frames_written();
}

}  // namespace uavsim::engine
