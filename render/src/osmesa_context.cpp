#include "osmesa_context.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace uavsim::render {
namespace {

std::mutex& TurnMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

OsMesaContext::OsMesaContext() {
  // llvmpipe rasterises on LP_NUM_THREADS threads of its own, one a core unless the user sets
  // it, read once per process: every context of the process queues its frames to one rasteriser.
  // Left to Mesa: measured on 2 cores (`bench render`, same build, quiet machine), one a core
  // against 0 (rasterising on the calling thread) gives dataset frames 371 against 283 frames/s
  // and the video 22.9 against 18.0. Loops of tiny frames drawn one by one gain from 0 (64 x 48:
  // 6.0x against 3.9x real time), where handing each frame over costs more than drawing it; drawn
  // together (RenderViews) they no longer need it.
  // RGBA with 24-bit depth and no stencil or accumulation buffer; a core profile so the context
  // offers exactly the modern API the renderer uses. llvmpipe answers 3.3 with 4.5 core.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr) {
    throw std::runtime_error(
        "OSMesa could not create an OpenGL 3.3 core-profile context "
        "(OSMesaCreateContextAttribs failed): the renderer needs Mesa's libOSMesa with a "
        "Gallium software driver (llvmpipe), Debian package libosmesa6");
  }
  MakeCurrent();
}

OsMesaContext::~OsMesaContext() {
  OSMesaDestroyContext(context_);
}

void OsMesaContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, default_pixel_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw std::runtime_error("OSMesaMakeCurrent failed for the renderer's context");
  }
}

GlTurn::GlTurn() : lock_(TurnMutex()) {}

GlTurn::GlTurn(OsMesaContext& context) : GlTurn() {
  context.MakeCurrent();
}

std::string OsMesaContext::Describe() const {
  const auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return text(GL_VERSION) + "; " + text(GL_RENDERER);
}

Framebuffer::Framebuffer() {
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &colour_);
  glGenRenderbuffers(1, &segmentation_);
  glGenRenderbuffers(1, &depth_);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size_);
}

Framebuffer::~Framebuffer() {
  glDeleteRenderbuffers(1, &depth_);
  glDeleteRenderbuffers(1, &segmentation_);
  glDeleteRenderbuffers(1, &colour_);
  glDeleteFramebuffers(1, &fbo_);
}

void Framebuffer::CheckSize(int width, int height) const {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("frame size " + std::to_string(width) + " x " +
                                std::to_string(height) + " (must be positive)");
  }
  if (width > max_size_ || height > max_size_) {
    throw std::invalid_argument("frame size " + std::to_string(width) + " x " +
                                std::to_string(height) + " exceeds the renderer's " +
                                std::to_string(max_size_));
  }
}

void Framebuffer::Resize(int width, int height) {
  if (width == width_ && height == height_) return;
  CheckSize(width, height);
  width_ = width;
  height_ = height;
  const auto storage = [&](GLuint rb, GLenum format) {
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  };
  storage(colour_, GL_RGBA8);
  storage(segmentation_, GL_R8);
  storage(depth_, GL_DEPTH_COMPONENT24);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, segmentation_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("the renderer's framebuffer is incomplete (status " +
                             std::to_string(status) + ")");
  }
  staging_bytes_.resize(static_cast<std::size_t>(width) * height * 4);
  staging_depth_.resize(static_cast<std::size_t>(width) * height);
}

void Framebuffer::Bind(bool segmentation) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(segmentation ? 2 : 1, buffers);
}

void Framebuffer::Clear(const PixelRect& area, const std::array<float, 3>& background_rgb,
                        bool segmentation) {
  glViewport(area.x, area.y, area.width, area.height);
  glScissor(area.x, area.y, area.width, area.height);
  glEnable(GL_SCISSOR_TEST);
  const float colour[] = {background_rgb[0], background_rgb[1], background_rgb[2], 0.0f};
  const float background_class[] = {0.0f, 0.0f, 0.0f, 0.0f};
  const float far_depth = 1.0f;
  glClearBufferfv(GL_COLOR, 0, colour);
  if (segmentation) glClearBufferfv(GL_COLOR, 1, background_class);
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
}

void Framebuffer::ReadColour(const PixelRect& area, RgbImage* image,
                             std::vector<std::uint8_t>* alpha) {
  const int w = area.width, h = area.height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  // RGBA is the read-back Mesa copies straight from its tiles; RGB and alpha are split below.
  glReadPixels(area.x, area.y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, staging_bytes_.data());
  image->width = w;
  image->height = h;
  image->rgb.resize(static_cast<std::size_t>(w) * h * 3);
  if (alpha != nullptr) alpha->resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    // GL rows run bottom up; images are stored top row first.
    const std::uint8_t* src = staging_bytes_.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = image->rgb.data() + static_cast<std::size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
    if (alpha == nullptr) continue;
    std::uint8_t* a = alpha->data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) a[x] = src[4 * x + 3];
  }
}

void Framebuffer::ReadDepth(const PixelRect& area, double near_m, double far_m, DepthImage* image) {
  const int w = area.width, h = area.height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(area.x, area.y, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, staging_depth_.data());
  image->width = w;
  image->height = h;
  image->depth_m.resize(static_cast<std::size_t>(w) * h);
  const double n = near_m, f = far_m;
  for (int y = 0; y < h; ++y) {
    const float* src = staging_depth_.data() + static_cast<std::size_t>(h - 1 - y) * w;
    float* dst = image->depth_m.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      if (src[x] >= 1.0f) {
        dst[x] = std::numeric_limits<float>::infinity();
        continue;
      }
      // Window depth d in [0, 1] back to eye distance: z_ndc = 2d - 1 inverts the projection's
      // (f + n) / (n - f), 2 f n / (n - f) rows.
      const double z_ndc = 2.0 * src[x] - 1.0;
      dst[x] = static_cast<float>(2.0 * n * f / (f + n - z_ndc * (f - n)));
    }
  }
}

void Framebuffer::ReadSegmentation(const PixelRect& area, SegmentationImage* image) {
  const int w = area.width, h = area.height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(area.x, area.y, w, h, GL_RED, GL_UNSIGNED_BYTE, staging_bytes_.data());
  image->width = w;
  image->height = h;
  image->class_id.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    std::memcpy(image->class_id.data() + static_cast<std::size_t>(y) * w,
                staging_bytes_.data() + static_cast<std::size_t>(h - 1 - y) * w, w);
  }
}

Fence::Fence() : sync_(glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0)) {
  if (sync_ == nullptr) throw std::runtime_error("glFenceSync failed");
}

Fence::~Fence() {
  if (sync_ != nullptr) glDeleteSync(sync_);
}

Fence::Fence(Fence&& other) noexcept : sync_(std::exchange(other.sync_, nullptr)) {}

Fence& Fence::operator=(Fence&& other) noexcept {
  std::swap(sync_, other.sync_);
  return *this;
}

void Fence::Wait() {
  constexpr GLuint64 kSecondNs = 1'000'000'000;
  GLenum status = GL_TIMEOUT_EXPIRED;
  while (status == GL_TIMEOUT_EXPIRED) status = glClientWaitSync(sync_, 0, kSecondNs);
  if (status == GL_WAIT_FAILED) throw std::runtime_error("glClientWaitSync failed");
}

}  // namespace uavsim::render
