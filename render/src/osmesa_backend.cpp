// The OSMesa backend: a context, a framebuffer and the drawing code, put together per frame.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gl_scene.h"
#include "osmesa_context.h"
#include "uavsim/render/render_backend.h"

namespace uavsim::render {
namespace {

// llvmpipe bins and rasterises in tiles of 64 x 64 pixels: views laid out on that grid fill
// tiles of their own, which its rasteriser threads draw side by side.
constexpr int kTilePx = 64;
int RoundUpToTile(int px) {
  return (px + kTilePx - 1) / kTilePx * kTilePx;
}

}  // namespace

struct OsMesaBackend::Impl {
  explicit Impl(AssetLibrary& assets) : scene(assets) {}
  // Members are made in order: the context must be current before any GL object exists, and is
  // destroyed last.
  OsMesaContext context;
  Framebuffer framebuffer;
  GlScene scene;
  bool has_scene = false;
  std::vector<std::uint8_t> smoke_coverage;  ///< the colour buffer's alpha, kept between frames

  /// Reads the frame drawn from `view` in `area` back into `frame`.
  void Read(const PixelRect& area, const CameraView& view, const FrameOutputs& outputs,
            Frame* frame) {
    framebuffer.ReadColour(area, &frame->rgb, outputs.segmentation ? &smoke_coverage : nullptr);
    if (outputs.depth) {
      framebuffer.ReadDepth(area, view.spec.near_m, view.spec.far_m, &frame->depth);
    } else {
      frame->depth = DepthImage{};
    }
    if (outputs.segmentation) {
      framebuffer.ReadSegmentation(area, &frame->segmentation);
      GlScene::LabelSmoke(smoke_coverage, &frame->segmentation);
    } else {
      frame->segmentation = SegmentationImage{};
    }
  }
};

OsMesaBackend::OsMesaBackend(AssetLibrary& assets) : impl_(std::make_unique<Impl>(assets)) {}

OsMesaBackend::~OsMesaBackend() {
  if (impl_) impl_->context.MakeCurrent();  // GL objects are released in this context
}

void OsMesaBackend::SetScene(const SceneSpec& scene) {
  impl_->context.MakeCurrent();
  impl_->has_scene = false;
  impl_->scene.SetScene(scene);
  impl_->has_scene = true;
}

void OsMesaBackend::Render(const SceneSnapshot& snapshot, const CameraView& view,
                           const FrameOutputs& outputs, Frame* frame) {
  RenderViews(snapshot, {&view, 1}, outputs, {frame, 1});
}

void OsMesaBackend::RenderViews(const SceneSnapshot& snapshot, std::span<const CameraView> views,
                                const FrameOutputs& outputs, std::span<Frame> frames) {
  CheckOneFrameEach(views.size(), frames.size());
  if (!impl_->has_scene) throw std::logic_error("OsMesaBackend::Render before SetScene");
  if (views.empty()) return;
  impl_->context.MakeCurrent();
  // One view: a framebuffer of its size. Several: slots of the largest, on llvmpipe's tile grid,
  // about as many across as down, as many at a time as the largest framebuffer holds.
  Framebuffer& fb = impl_->framebuffer;
  int slot_w = 0, slot_h = 0;
  for (const CameraView& v : views) {
    fb.CheckSize(v.spec.width, v.spec.height);
    slot_w = std::max(slot_w, v.spec.width);
    slot_h = std::max(slot_h, v.spec.height);
  }
  const int n = static_cast<int>(views.size());
  const int max_size = fb.max_size();
  if (n > 1 && RoundUpToTile(slot_w) <= max_size) slot_w = RoundUpToTile(slot_w);
  if (n > 1 && RoundUpToTile(slot_h) <= max_size) slot_h = RoundUpToTile(slot_h);
  // Every view is within max_size, so a framebuffer holds one slot at least.
  const int across = std::min(static_cast<int>(std::ceil(std::sqrt(n))), max_size / slot_w);
  const int down = std::min((n + across - 1) / across, max_size / slot_h);
  const std::array<float, 3> background = impl_->scene.Background(snapshot);
  for (int first = 0; first < n; first += across * down) {
    const int count = std::min(across * down, n - first);
    const int columns = std::min(across, count);
    fb.Resize(columns * slot_w, (count + columns - 1) / columns * slot_h);
    fb.Bind(outputs.segmentation);
    const auto area = [&](int k) {
      const CameraSpec& spec = views[first + k].spec;
      return PixelRect{k % columns * slot_w, k / columns * slot_h, spec.width, spec.height};
    };
    for (int k = 0; k < count; ++k) {
      fb.Clear(area(k), background, outputs.segmentation);
      impl_->scene.Draw(snapshot, views[first + k], k, &frames[first + k].stats);
    }
    for (int k = 0; k < count; ++k) {
      impl_->Read(area(k), views[first + k], outputs, &frames[first + k]);
    }
  }
}

std::string OsMesaBackend::Describe() const {
  impl_->context.MakeCurrent();
  return impl_->context.Describe();
}

}  // namespace uavsim::render
