// `uavsim bench render` (a): dataset frames per second at 224 x 224 on the paper-sized scene,
// against a raw OSMesa loop drawing as many triangles a frame in the same process.
#pragma once

#include <cstdint>
#include <string>

namespace uavsim::bench {

struct RenderBenchResult {
  int frames = 0;   ///< frames of each timed run
  int repeats = 0;  ///< timed runs of each loop, alternating; the figures are medians
  double triangles_per_frame = 0.0;   ///< mean the renderer submitted, after culling
  double draw_calls_per_frame = 0.0;  ///< mean of the renderer
  double dataset_fps_224 = 0.0;       ///< renderer: RGB + segmentation frames per second
  double raw_osmesa_fps = 0.0;        ///< bare loop: one shader, one draw, the same read-back
  double ratio = 0.0;                 ///< dataset_fps_224 / raw_osmesa_fps
  std::string renderer;               ///< GL version and renderer that drew them
};

/// The paper scenario's map (1250 m, 100 regions in states drawn by its event model from its
/// seed), towers and 10 UAVs, built from the source tree's assets; each frame is a nadir
/// 224 x 224 camera of one UAV at 100 m over a random spot of a random region (seeded by
/// `seed`), heading anywhere, with RGB and segmentation read back as the dataset needs. The
/// frames run once untimed (llvmpipe compiles its shader variants on first use), then the two
/// loops alternate `repeats` times.
RenderBenchResult RunRenderBench(int frames = 1000, int repeats = 3, std::uint64_t seed = 1);

}  // namespace uavsim::bench
