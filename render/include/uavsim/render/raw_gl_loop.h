// The baseline of `uavsim bench render`: what bare OSMesa does with the same work.
#pragma once

namespace uavsim::render {

/// Frames per second of a bare loop on a fresh OSMesa context: one trivial shader writing colour
/// and a class id, one draw call of a `triangles`-triangle grid covering the screen, then the
/// read-back a frame with segmentation ends with (RGB, alpha and class ids, as the renderer reads
/// them for the dataset); `frames` frames timed after a warm-up.
double RawOsMesaFps(long triangles, int width, int height, int frames);

}  // namespace uavsim::render
