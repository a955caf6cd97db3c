#include "uavsim/bench/render_bench.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "statistics.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/render/raw_gl_loop.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/world/random.h"
#include "uavsim/world/region_events.h"

namespace uavsim::bench {
namespace {

using Clock = std::chrono::steady_clock;

/// One camera frame's inputs: which UAV looks, from where.
struct Shot {
  int uav = 0;
  Eigen::Vector3d p_W;
  Eigen::Quaterniond q_WB;
  double t_s = 0.0;
};

}  // namespace

RenderBenchResult RunRenderBench(int frames, int repeats, std::uint64_t seed) {
  const engine::Scenario s = engine::LoadPaperScenario();
  render::AssetLibrary assets(UAVSIM_ASSETS_DIR);
  render::SceneLayout layout;
  layout.map = s.map;
  layout.states = world::RegionEvents(s.events, s.map.region_count(), s.seed).states();
  for (const world::TowerSpec& t : s.towers) layout.towers.push_back({t.base_xy_m, t.height_m});
  layout.layout_seed = s.seed;
  layout.event_seed = s.seed;
  render::OsMesaBackend backend(assets);
  backend.SetScene(render::SceneBuilder(assets).Build(layout));

  // The UAVs at their first waypoints; each frame moves one over a random spot of a random region.
  render::SceneSnapshot snapshot;
  for (int j = 0; j < s.uav_count(); ++j)
    snapshot.uavs.push_back({s.plan.Waypoint(0, j), Eigen::Quaterniond::Identity()});
  world::Rng rng(seed, 0);
  std::vector<Shot> shots;
  const double half_region = 0.5 * s.map.region_size_m();
  for (int i = 0; i < frames; ++i) {
    Shot shot;
    shot.uav = i % s.uav_count();
    const Eigen::Vector2d centre =
        s.map.RegionCentre(static_cast<int>(rng.Below(s.map.region_count())));
    shot.p_W = Eigen::Vector3d(centre.x() + (2 * rng.Uniform() - 1) * half_region,
                               centre.y() + (2 * rng.Uniform() - 1) * half_region, 100.0);
    shot.q_WB = Eigen::AngleAxisd(2 * std::numbers::pi * rng.Uniform(), Eigen::Vector3d::UnitZ());
    shot.t_s = 0.5 * i;  // contents are captured seconds apart
    shots.push_back(shot);
  }

  render::Frame frame;
  render::CameraView view;  // 224 x 224, 84 deg, nadir
  double triangles = 0.0, draw_calls = 0.0;
  const auto run = [&](bool count) {
    for (const Shot& shot : shots) {
      snapshot.t_s = shot.t_s;
      snapshot.uavs[shot.uav] = {shot.p_W, shot.q_WB};
      view.pose = render::GimbalCameraPose(shot.p_W, shot.q_WB, view.spec.gimbal_pitch_rad);
      view.hidden_uav = shot.uav;
      backend.Render(snapshot, view, {false, true}, &frame);
      if (count) {
        triangles += static_cast<double>(frame.stats.triangles);
        draw_calls += frame.stats.draw_calls;
      }
    }
  };
  run(true);  // untimed: llvmpipe compiles its shader variants on first use; counts the work
  RenderBenchResult r;
  r.frames = frames;
  r.repeats = repeats;
  r.triangles_per_frame = triangles / frames;
  r.draw_calls_per_frame = draw_calls / frames;
  r.renderer = backend.Describe();
  std::vector<double> fps, raw_fps;
  for (int k = 0; k < repeats; ++k) {
    const auto start = Clock::now();
    run(false);
    fps.push_back(frames / std::chrono::duration<double>(Clock::now() - start).count());
    raw_fps.push_back(render::RawOsMesaFps(std::lround(r.triangles_per_frame), view.spec.width,
                                           view.spec.height, frames));
  }
  r.dataset_fps_224 = Median(fps);
  r.raw_osmesa_fps = Median(raw_fps);
  r.ratio = r.dataset_fps_224 / r.raw_osmesa_fps;
  return r;
}

}  // namespace uavsim::bench
