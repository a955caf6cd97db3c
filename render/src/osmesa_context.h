// The OSMesa context, the framebuffer frames are drawn into and fences between frames. The only
// place that talks to OSMesa; drawing lives in gl_scene.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "gl.h"
#include "uavsim/render/image.h"

struct osmesa_context;  // OSMesaContext, from <GL/osmesa.h>

namespace uavsim::render {

/// An OpenGL 3.3 (or later) core-profile context on Mesa's software rasteriser, current on the
/// calling thread after construction and after MakeCurrent(). A context is made, used and
/// destroyed by one thread at a time, under a GlTurn.
class OsMesaContext {
 public:
  /// Throws std::runtime_error saying what is needed if Mesa cannot make the context.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void MakeCurrent();
  /// GL_VERSION and GL_RENDERER, e.g. "4.5 (Core Profile) Mesa 22.3.6; llvmpipe (LLVM 15.0.6,
  /// ...)".
  std::string Describe() const;

 private:
  osmesa_context* context_ = nullptr;
  // The window-system framebuffer OSMesa requires; frames go to a Framebuffer instead, so one
  // pixel is enough.
  std::array<std::uint8_t, 4> default_pixel_{};
};

/// The right to call OpenGL, held by one thread of the process at a time: every context is made,
/// drawn with and destroyed under a turn.
///
/// Several contexts drawing at once on several threads are allowed by GL, but Debian 12's Mesa
/// (22.3.6) crashed on it: llvmpipe queues every context's scenes to one rasteriser, and with
/// three contexts drawing on three threads, 3 test processes in 10 (10 overview videos each)
/// died in llvmpipe's draw calls; with LP_NUM_THREADS=0 none of 10 did. Under turns llvmpipe
/// sees one context at a time, as in a program with one thread. Its rasteriser threads were
/// shared anyway; what threads still do side by side is everything but GL (a video's HUD,
/// encoding, the simulation).
class GlTurn {
 public:
  /// Waits for the turn; makes no context current (for making one).
  GlTurn();
  /// Waits for the turn and makes `context` current.
  explicit GlTurn(OsMesaContext& context);

 private:
  std::unique_lock<std::mutex> lock_;
};

/// A rectangle of a framebuffer [pixels], in GL's window coordinates: x right, y up from the
/// bottom row.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// An off-screen framebuffer object, single-sampled: RGBA8 colour (attachment 0), R8 segmentation
/// class ids (attachment 1) and a 24-bit depth buffer. Frames are drawn into areas of it, one or
/// several, each read back as an image of its own, top row first.
class Framebuffer {
 public:
  Framebuffer();
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  /// Reallocates the attachments if the size changes; throws std::invalid_argument, naming the
  /// size and the limit, if it is empty or larger than the renderer's max_size().
  void Resize(int width, int height);
  /// The largest width or height the renderer allows.
  int max_size() const { return max_size_; }
  /// Throws std::invalid_argument, naming the size, unless it is positive and within max_size().
  void CheckSize(int width, int height) const;
  PixelRect whole() const { return {0, 0, width_, height_}; }

  /// Binds it for drawing, with the segmentation attachment written or not.
  void Bind(bool segmentation);
  /// Clears `area` (its colour to `background_rgb`, class 0, far depth) and confines drawing to
  /// it, viewport and scissor, until the next Clear.
  void Clear(const PixelRect& area, const std::array<float, 3>& background_rgb, bool segmentation);

  /// The colour of `area`: RGB into `image`, and its alpha channel into `alpha` unless null.
  void ReadColour(const PixelRect& area, RgbImage* image, std::vector<std::uint8_t>* alpha);
  /// Planar depth in metres for the projection's near and far planes; +infinity where cleared.
  void ReadDepth(const PixelRect& area, double near_m, double far_m, DepthImage* image);
  void ReadSegmentation(const PixelRect& area, SegmentationImage* image);

 private:
  GLuint fbo_ = 0;
  GLuint colour_ = 0;
  GLuint segmentation_ = 0;
  GLuint depth_ = 0;
  int width_ = 0;
  int height_ = 0;
  GLint max_size_ = 0;  ///< GL_MAX_RENDERBUFFER_SIZE
  std::vector<std::uint8_t> staging_bytes_;  // read-back before the flip, kept between frames
  std::vector<float> staging_depth_;
};

/// A point in the command stream (glFenceSync). Making one hands every draw call before it to
/// llvmpipe's rasteriser threads; Wait blocks until they have drawn them.
class Fence {
 public:
  Fence();
  ~Fence();
  Fence(Fence&& other) noexcept;
  Fence& operator=(Fence&& other) noexcept;
  Fence(const Fence&) = delete;
  Fence& operator=(const Fence&) = delete;

  /// Throws std::runtime_error if GL reports the wait failed.
  void Wait();

 private:
  GLsync sync_ = nullptr;
};

}  // namespace uavsim::render
