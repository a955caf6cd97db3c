// `uavsim bench render`: (a) 224 x 224 frames per second on the paper-sized scene, drawn alone
// against a raw OSMesa loop drawing as many triangles a frame in the same process, and written by
// the dataset writer (rendered, labelled, PNG, manifest); (b) the real-time factor of a vision
// run under gym-pybullet-drones' published conditions, against the same simulation without
// cameras; (c) video frames per second, rendering and encoding.
#pragma once

#include <cstdint>
#include <string>

namespace uavsim::bench {

struct RenderBenchOptions {
  int frames = 1000;                ///< (a): frames of each timed run drawn alone
  double dataset_seconds = 1800.0;  ///< (a): simulated time of the run whose dataset is written [s]
  int dataset_test_frames = 100;    ///< (a): held-out test frames per class of each written dataset
  double vision_seconds = 60.0;     ///< (b): simulated time of each timed run [s]
  int video_frames = 120;           ///< (c): frames of each timed video
  int repeats = 3;                  ///< timed runs of each figure; the figures are medians
  std::uint64_t seed = 1;           ///< (a): where the cameras are
};

struct RenderBenchResult {
  int frames = 0;   ///< (a): frames of each timed run drawn alone
  int repeats = 0;  ///< timed runs of each loop, alternating; the figures are medians
  double triangles_per_frame = 0.0;   ///< (a): mean the renderer submitted, after culling
  double draw_calls_per_frame = 0.0;  ///< (a): mean of the renderer
  double render_fps_224 = 0.0;        ///< (a) renderer alone: RGB + segmentation frames per second
  double raw_osmesa_fps = 0.0;        ///< (a) bare loop: one shader, one draw, the same read-back
  double ratio = 0.0;                 ///< render_fps_224 / raw_osmesa_fps
  double dataset_seconds = 0.0;       ///< (a): simulated time of the run whose dataset is written
  int dataset_frames = 0;             ///< (a): content frames of each written dataset
  int dataset_test_frames = 0;        ///< (a): held-out frames of each written dataset
  int dataset_test_renders = 0;       ///< (a): frames rendered to fill its test set (some dropped)
  double dataset_fps_224 = 0.0;       ///< (a) the writer: frames written (both kinds) per second
  double dataset_ratio = 0.0;         ///< dataset_fps_224 / render_fps_224
  std::string renderer;               ///< GL version and renderer that drew them

  double vision_seconds = 0.0;      ///< (b): simulated time of each timed run, whole frames [s]
  long vision_frames = 0;           ///< (b): camera frames of each timed run, all UAVs
  double vision_rtf = 0.0;          ///< (b) physics + cameras: simulated / wall time
  double vision_physics_rtf = 0.0;  ///< (b) the same simulation without cameras
  double vision_ratio = 0.0;        ///< vision_rtf / vision_physics_rtf

  int video_frames = 0;               ///< (c): frames of each timed video
  double video_fps = 0.0;             ///< (c): frames rendered, HUD painted and encoded per second
};

/// The paper scenario's map (1250 m, 100 regions in the states its event model draws for the
/// first epoch from its seed), towers and 10 UAVs, built once from the source tree's assets.
///
/// (a) Drawn alone: each frame is a nadir 224 x 224 camera of one UAV at 100 m over a random spot
/// of a random region (seeded by `seed`), heading anywhere, with RGB and segmentation read back as
/// the dataset needs. The frames run once untimed (llvmpipe compiles its shader variants on first
/// use), then the renderer and the raw loop alternate `repeats` times.
/// Written: the paper scenario with policy proposed is run for `dataset_seconds` into a temporary
/// run folder, once, untimed; each timed write is pipeline::RenderRunDataset on it, what `uavsim
/// run` and `uavsim render` call: the content frames and `dataset_test_frames` held-out frames
/// per class rendered at 224 x 224, labelled from their segmentation, written as PNGs with the
/// manifest, set-up included (assets, renderer, scenes), as a run pays it. The figure counts the
/// frames written; the test set's dropped renders cost time but are not counted.
///
/// (b) gym-pybullet-drones' vision conditions: the paper scenario with policy none, 240 Hz
/// physics, 48 Hz control, and from t = 1/24 s every 10th tick (24 frames/s) every UAV's
/// gimbal camera renders 64 x 48 RGB + depth + segmentation from its simulated pose, its own body
/// hidden. The simulation runs `vision_seconds` with cameras and without, alternating; each wall
/// time includes building the simulation, as in `bench physics`.
///
/// (c) The video `uavsim run --video` writes: pipeline::RunVideo's overview camera and HUD at
/// 1280 x 720, H.264, over the first `video_frames` frames of the same simulation (2 s apart), to
/// a temporary file removed afterwards. Each timed video includes the renderer's, scenes' and
/// encoder's set-up, as a run pays it.
RenderBenchResult RunRenderBench(const RenderBenchOptions& options = {});

}  // namespace uavsim::bench
