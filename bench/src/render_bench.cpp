#include "uavsim/bench/render_bench.h"

#include <cassert>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "statistics.h"
#include "temp_folder.h"
#include "uavsim/engine/data_dir.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/pipeline/dataset_run.h"
#include "uavsim/pipeline/run_video.h"
#include "uavsim/render/dataset.h"
#include "uavsim/render/raw_gl_loop.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/world/random.h"
#include "uavsim/world/region_events.h"

namespace uavsim::bench {
namespace {

using Clock = std::chrono::steady_clock;

// gym-pybullet-drones' published vision conditions (Panerati et al., IROS 2021): 64 x 48 RGB,
// depth and segmentation per drone at 24 frames/s, every 10th tick of 240 Hz physics.
constexpr double kVisionFps = 24.0;  // [frames/s] per UAV
constexpr int kVisionWidth = 64;     // [pixels]
constexpr int kVisionHeight = 48;    // [pixels]

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// One camera frame's inputs: which UAV looks, from where.
struct Shot {
  int uav = 0;
  Eigen::Vector3d p_W;
  Eigen::Quaterniond q_WB;
  double t_s = 0.0;
};

/// Every UAV's gimbal camera at the vision resolution, drawn from the simulation as it stands in
/// one RenderViews call. Snapshot and frame buffers are kept between calls, as a vision loop would
/// keep them.
class FleetCameras {
 public:
  explicit FleetCameras(render::RenderBackend& backend) : backend_(backend) {}

  void Render(const engine::Simulation& sim) {
    snapshot_.t_s = sim.time_s();
    snapshot_.uavs.clear();
    for (const engine::UavState& u : sim.uavs()) snapshot_.uavs.push_back({u.body.p_W, u.body.q_WB});
    const std::size_t n = snapshot_.uavs.size();
    views_.resize(n);
    frames_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      render::CameraView& view = views_[j];
      view.spec.width = kVisionWidth;
      view.spec.height = kVisionHeight;
      const render::UavPose& u = snapshot_.uavs[j];
      view.pose = render::GimbalCameraPose(u.p_W, u.q_WB, view.spec.gimbal_pitch_rad);
      view.hidden_uav = static_cast<int>(j);
    }
    backend_.RenderViews(snapshot_, views_, {render::Channel::kRgb, render::Channel::kDepth, render::Channel::kSegmentation}, frames_);
  }

 private:
  render::RenderBackend& backend_;
  render::SceneSnapshot snapshot_;
  std::vector<render::CameraView> views_;
  std::vector<render::Frame> frames_;
};

/// Wall time [s] of one flight from the start to camera tick `camera_ticks` (at kVisionFps),
/// building the simulation included; with `cameras`, every UAV's camera renders at each tick.
double TimeFlight(const engine::Scenario& s, long camera_ticks, FleetCameras* cameras) {
  const auto start = Clock::now();
  engine::Simulation sim(s);
  if (cameras == nullptr) {
    sim.RunUntil(camera_ticks / kVisionFps);
  } else {
    for (long k = 1; k <= camera_ticks; ++k) {
      sim.RunUntil(k / kVisionFps);
      cameras->Render(sim);
    }
  }
  return SecondsSince(start);
}

/// The scene of the run's first epoch, the states the simulation draws too (a vision run past the
/// epoch keeps them: a new epoch changes only where fires and smoke are), set on `backend`.
void SetFirstEpochScene(const engine::Scenario& s, render::AssetLibrary& assets, render::OsMesaBackend& backend) {
  render::SceneLayout layout;
  layout.map = s.map;
  layout.states = world::RegionEvents(s.events, s.map.region_count(), s.seed).states();
  for (const world::TowerSpec& t : s.towers) layout.towers.push_back({t.base_xy_m, t.height_m});
  layout.layout_seed = render::RunLayoutSeed(s.seed);  // a run's town and first fires
  layout.event_seed = render::RunEventSeed(s.seed, 0);
  backend.SetScene(render::SceneBuilder(assets).Build(layout));
}

/// (a)'s frames: each moves one UAV over a random spot of a random region, 100 m up.
std::vector<Shot> RandomShots(const engine::Scenario& s, const RenderBenchOptions& options) {
  world::Rng rng(options.seed, 0);
  std::vector<Shot> shots;
  const double half_region = 0.5 * s.map.region_size_m();
  for (int i = 0; i < options.frames; ++i) {
    Shot shot;
    shot.uav = i % s.uav_count();
    const Eigen::Vector2d centre = s.map.RegionCentre(static_cast<int>(rng.Below(s.map.region_count())));
    shot.p_W = Eigen::Vector3d(centre.x() + (2 * rng.Uniform() - 1) * half_region,
                               centre.y() + (2 * rng.Uniform() - 1) * half_region, 100.0);
    shot.q_WB = Eigen::AngleAxisd(2 * std::numbers::pi * rng.Uniform(), Eigen::Vector3d::UnitZ());
    shot.t_s = 0.5 * i;  // contents are captured seconds apart
    shots.push_back(shot);
  }
  return shots;
}

/// (a) The dataset writer's input: a run folder as `uavsim run --no-render` writes it (policy
/// proposed, as `uavsim run` flies by default), simulated once, untimed.
void FlyRunFolder(const std::filesystem::path& run_dir, double seconds) {
  engine::RunOptions flight;
  flight.out_dir = run_dir;
  flight.duration_s = seconds;
  engine::RunToFolder(engine::LoadPaperScenario({{"scheduler.policy", "proposed", "bench render"}}), flight);
}

/// (c) The samples `uavsim run --video` takes, 2 s of flight apart; simulated once, untimed.
void SampleVideo(int frames, engine::Simulation* sim, pipeline::RunVideo* video) {
  video->Sample(*sim);
  for (int sampled = 1; sampled < frames;) {
    sim->Step();
    if (video->Due(*sim)) {
      video->Sample(*sim);
      ++sampled;
    }
  }
}

/// (a) Frames drawn alone: the UAVs at their first waypoints, one moved to each shot's pose.
class ShotLoop {
 public:
  ShotLoop(const engine::Scenario& s, const RenderBenchOptions& options, render::OsMesaBackend& backend)
      : backend_(backend), shots_(RandomShots(s, options)) {
    for (int j = 0; j < s.uav_count(); ++j)
      snapshot_.uavs.push_back({s.plan.Waypoint(0, j), Eigen::Quaterniond::Identity()});
  }

  /// Renders every shot; with `count`, adds up their triangles and draw calls.
  void Run(bool count) {
    for (const Shot& shot : shots_) {
      snapshot_.t_s = shot.t_s;
      snapshot_.uavs[shot.uav] = {shot.p_W, shot.q_WB};
      view_.pose = render::GimbalCameraPose(shot.p_W, shot.q_WB, view_.spec.gimbal_pitch_rad);
      view_.hidden_uav = shot.uav;
      backend_.Render(snapshot_, view_, {render::Channel::kRgb, render::Channel::kSegmentation}, &frame_);
      if (count) {
        triangles += static_cast<double>(frame_.stats.triangles);
        draw_calls += frame_.stats.draw_calls;
      }
    }
  }
  const render::CameraSpec& spec() const { return view_.spec; }

  double triangles = 0.0;
  double draw_calls = 0.0;

 private:
  render::OsMesaBackend& backend_;
  const std::vector<Shot> shots_;
  render::SceneSnapshot snapshot_;
  render::CameraView view_;  // 224 x 224, 84 deg, nadir
  render::Frame frame_;
};

/// Each figure's timings, one a repeat.
struct Samples {
  std::vector<double> fps, raw_fps, dataset_fps, vision_rtf, physics_rtf, video_fps;
};

/// The medians of `samples` and their ratios into `r`.
void Summarise(const Samples& samples, RenderBenchResult* r) {
  r->render_fps_224 = Median(samples.fps);
  r->raw_osmesa_fps = Median(samples.raw_fps);
  r->ratio = r->render_fps_224 / r->raw_osmesa_fps;
  r->dataset_fps_224 = Median(samples.dataset_fps);
  r->dataset_ratio = r->dataset_fps_224 / r->render_fps_224;
  r->vision_rtf = Median(samples.vision_rtf);
  r->vision_physics_rtf = Median(samples.physics_rtf);
  r->vision_ratio = r->vision_rtf / r->vision_physics_rtf;
  r->video_fps = Median(samples.video_fps);
}

}  // namespace

RenderBenchResult RunRenderBench(const RenderBenchOptions& options) {
  // The rates are pinned here rather than taken from the paper scenario's defaults, so (b) stays
  // under gym-pybullet-drones' conditions if those change; policy none, as in `bench physics`.
  const engine::Scenario s = engine::LoadPaperScenario({{"simulation.physics_hz", "240", "bench render"},
                                                        {"simulation.control_hz", "48", "bench render"},
                                                        {"scheduler.policy", "none", "bench render"}});
  render::AssetLibrary assets(engine::AssetsDir());
  render::OsMesaBackend backend(assets);
  SetFirstEpochScene(s, assets, backend);

  ShotLoop shots(s, options, backend);
  shots.Run(true);  // untimed: llvmpipe compiles its shader variants on first use; counts the work
  RenderBenchResult r;
  r.frames = options.frames;
  r.repeats = options.repeats;
  r.triangles_per_frame = shots.triangles / options.frames;
  r.draw_calls_per_frame = shots.draw_calls / options.frames;
  r.renderer = backend.Describe();

  // (a) The dataset writer: each timed write renders the run folder's dataset as `uavsim render`
  // does, into a folder that the next write replaces.
  const TempFolder scratch("render");
  const std::filesystem::path run_dir = scratch.path() / "run";
  FlyRunFolder(run_dir, options.dataset_seconds);
  pipeline::DatasetOptions dataset;  // 224 x 224, as the run's
  dataset.test_frames_per_class = options.dataset_test_frames;
  dataset.out_dir = scratch.path() / "written";
  r.dataset_seconds = options.dataset_seconds;

  // (b) Whole camera ticks only, so both flights cover the same simulated time.
  const long camera_ticks = std::lround(std::floor(options.vision_seconds * kVisionFps));
  assert(camera_ticks > 0);
  r.vision_seconds = camera_ticks / kVisionFps;
  r.vision_frames = camera_ticks * s.uav_count();
  FleetCameras cameras(backend);
  cameras.Render(engine::Simulation(s));  // untimed: the shader variants of depth at 64 x 48

  // (c) The video's samples.
  engine::Simulation video_sim(s);
  pipeline::RunVideo video(s);
  SampleVideo(options.video_frames, &video_sim, &video);
  r.video_frames = options.video_frames;
  const std::filesystem::path video_file = scratch.path() / "video.mp4";  // each replaces the last

  // The figures' loops alternate, so a change in the machine's load falls on all of them.
  Samples samples;
  for (int k = 0; k < options.repeats; ++k) {
    auto start = Clock::now();
    shots.Run(false);
    samples.fps.push_back(options.frames / SecondsSince(start));
    samples.raw_fps.push_back(render::RawOsMesaFps(std::lround(r.triangles_per_frame), shots.spec().width,
                                                   shots.spec().height, options.frames));
    start = Clock::now();
    const render::DatasetSummary written = pipeline::RenderRunDataset(run_dir, dataset);
    samples.dataset_fps.push_back((written.frames + written.test_frames) / SecondsSince(start));
    r.dataset_frames = written.frames;
    r.dataset_test_frames = written.test_frames;
    r.dataset_test_renders = written.test_renders;
    samples.physics_rtf.push_back(r.vision_seconds / TimeFlight(s, camera_ticks, nullptr));
    samples.vision_rtf.push_back(r.vision_seconds / TimeFlight(s, camera_ticks, &cameras));
    start = Clock::now();
    const int encoded = video.Write(video_file, video_sim);
    samples.video_fps.push_back(encoded / SecondsSince(start));
  }
  Summarise(samples, &r);
  return r;
}

}  // namespace uavsim::bench
