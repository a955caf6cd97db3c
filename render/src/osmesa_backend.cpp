// The OSMesa backend: a context, framebuffers and the drawing code, put together per frame.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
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
  std::array<Framebuffer, 2> framebuffers;  ///< the second for views drawn together
  /// RenderNext's frames take turns in these: one is read back while the next is rasterised and
  /// the third waits to be drawn into.
  std::array<Framebuffer, 3> ring;
  GlScene scene;
  bool has_scene = false;
  std::vector<std::uint8_t> smoke_coverage;  ///< the colour buffer's alpha, kept between frames

  /// The frame RenderNext began last, until the next call hands it back.
  struct InFlight {
    CameraView view;
    Channels channels;
    FrameStats stats;
    Fence drawn;
    int slot = 0;  ///< in `ring`
  };
  std::optional<InFlight> in_flight;
  int next_slot = 0;

  /// Reads the frame drawn from `view` in `area` of `framebuffer` back into `frame`.
  void Read(Framebuffer& framebuffer, const PixelRect& area, const CameraView& view,
            const Channels& channels, Frame* frame) {
    framebuffer.ReadColour(area, &frame->rgb, channels.Has(Channel::kSegmentation) ? &smoke_coverage : nullptr);
    if (channels.Has(Channel::kDepth)) {
      framebuffer.ReadDepth(area, view.spec.near_m, view.spec.far_m, &frame->depth);
    } else {
      frame->depth = DepthImage{};
    }
    if (channels.Has(Channel::kSegmentation)) {
      framebuffer.ReadSegmentation(area, &frame->segmentation);
      GlScene::LabelSmoke(smoke_coverage, &frame->segmentation);
    } else {
      frame->segmentation = SegmentationImage{};
    }
  }

  /// Reads the frame in flight, drawn by now (its fence waited for), back into `frame`.
  void ReadInFlight(Frame* frame) {
    const InFlight& f = *in_flight;
    Read(ring[f.slot], PixelRect{0, 0, f.view.spec.width, f.view.spec.height}, f.view, f.channels,
         frame);
    frame->stats = f.stats;
    in_flight.reset();
  }
};

OsMesaBackend::OsMesaBackend(AssetLibrary& assets) {
  const GlTurn turn;
  impl_ = std::make_unique<Impl>(assets);
}

OsMesaBackend::~OsMesaBackend() {
  const GlTurn turn(impl_->context);  // GL objects are released in this context
  impl_.reset();
}

void OsMesaBackend::SetScene(const SceneSpec& scene) {
  const GlTurn turn(impl_->context);
  impl_->has_scene = false;
  impl_->scene.SetScene(scene);
  impl_->has_scene = true;
}

void OsMesaBackend::Render(const SceneSnapshot& snapshot, const CameraView& view,
                           const Channels& channels, Frame* frame) {
  RenderViews(snapshot, {&view, 1}, channels, {frame, 1});
}

void OsMesaBackend::RenderViews(const SceneSnapshot& snapshot, std::span<const CameraView> views,
                                const Channels& channels, std::span<Frame> frames) {
  CheckOneFrameEach(views.size(), frames.size());
  if (!impl_->has_scene) throw std::logic_error("OsMesaBackend::Render before SetScene");
  if (views.empty()) return;
  const GlTurn turn(impl_->context);
  // One view: a framebuffer of its size. Several: slots of the largest, on llvmpipe's tile grid,
  // in two framebuffers, half the views in each, about as many across as down. Binding the second
  // hands the first's scene to llvmpipe's rasteriser threads, which draw it while this thread
  // works out the second half's geometry. As many at a time as the largest framebuffers hold.
  int slot_w = 0, slot_h = 0;
  for (const CameraView& v : views) {
    impl_->framebuffers[0].CheckSize(v.spec.width, v.spec.height);
    slot_w = std::max(slot_w, v.spec.width);
    slot_h = std::max(slot_h, v.spec.height);
  }
  const int n = static_cast<int>(views.size());
  const int max_size = impl_->framebuffers[0].max_size();
  if (n > 1 && RoundUpToTile(slot_w) <= max_size) slot_w = RoundUpToTile(slot_w);
  if (n > 1 && RoundUpToTile(slot_h) <= max_size) slot_h = RoundUpToTile(slot_h);
  // Every view is within max_size, so a framebuffer holds one slot at least.
  const int half = (n + 1) / 2;
  const int across = std::min(static_cast<int>(std::ceil(std::sqrt(half))), max_size / slot_w);
  const int per_framebuffer = across * std::min((half + across - 1) / across, max_size / slot_h);
  const std::array<float, 3> background = impl_->scene.Background(snapshot);
  for (int first = 0; first < n; first += 2 * per_framebuffer) {
    const int count = std::min(2 * per_framebuffer, n - first);
    const int parts[2] = {(count + 1) / 2, count / 2};  // views in each framebuffer
    const int columns[2] = {std::min(across, parts[0]), std::min(across, parts[1])};
    const auto part = [&](int k) { return k < parts[0] ? 0 : 1; };  // of view first + k
    const auto area = [&](int k) {  // of view first + k, in its part's framebuffer
      const int p = part(k), i = p == 0 ? k : k - parts[0];
      const CameraSpec& spec = views[first + k].spec;
      return PixelRect{i % columns[p] * slot_w, i / columns[p] * slot_h, spec.width, spec.height};
    };
    for (int p = 0, k = 0; p < 2 && parts[p] > 0; ++p) {
      Framebuffer& fb = impl_->framebuffers[p];
      fb.Resize(columns[p] * slot_w, (parts[p] + columns[p] - 1) / columns[p] * slot_h);
      fb.Bind(channels.Has(Channel::kSegmentation));
      for (const int end = k + parts[p]; k < end; ++k) {
        fb.Clear(area(k), background, channels.Has(Channel::kSegmentation));
        impl_->scene.Draw(snapshot, views[first + k], k, &frames[first + k].stats);
      }
    }
    for (int k = 0; k < count; ++k) {
      impl_->Read(impl_->framebuffers[part(k)], area(k), views[first + k], channels,
                  &frames[first + k]);
    }
  }
}

bool OsMesaBackend::RenderNext(const SceneSnapshot& snapshot, const CameraView& view,
                               const Channels& channels, Frame* previous) {
  if (!impl_->has_scene) throw std::logic_error("OsMesaBackend::RenderNext before SetScene");
  const GlTurn turn(impl_->context);
  Impl& m = *impl_;
  const int slot = m.next_slot;
  const PixelRect area{0, 0, view.spec.width, view.spec.height};
  const std::array<float, 3> background = m.scene.Background(snapshot);
  m.ring[slot].Resize(area.width, area.height);
  m.ring[slot].Bind(channels.Has(Channel::kSegmentation));
  m.ring[slot].Clear(area, background, channels.Has(Channel::kSegmentation));
  FrameStats stats;
  m.scene.Draw(snapshot, view, slot, &stats);
  Fence drawn;  // the rasteriser threads start on this frame
  m.next_slot = (slot + 1) % static_cast<int>(m.ring.size());
  const bool handed_back = m.in_flight.has_value();
  if (handed_back) {
    // llvmpipe (22.3) lets go of a drawn frame's framebuffer only when it reuses the frame's
    // scene for a new one, and reading a framebuffer it still holds waits for every frame
    // queued, this one too. Clearing the next framebuffer now begins the next scene, in the drawn
    // frame's place once it is done, so the read-back below waits for that frame alone.
    m.in_flight->drawn.Wait();
    Framebuffer& following = m.ring[m.next_slot];
    following.Resize(area.width, area.height);
    following.Bind(channels.Has(Channel::kSegmentation));
    following.Clear(area, background, channels.Has(Channel::kSegmentation));
    m.ReadInFlight(previous);
  }
  m.in_flight = Impl::InFlight{view, channels, stats, std::move(drawn), slot};
  return handed_back;
}

bool OsMesaBackend::FinishFrames(Frame* last) {
  if (!impl_->in_flight) return false;
  const GlTurn turn(impl_->context);
  impl_->in_flight->drawn.Wait();
  impl_->ReadInFlight(last);
  return true;
}

std::string OsMesaBackend::Describe() const {
  const GlTurn turn(impl_->context);
  return impl_->context.Describe();
}

}  // namespace uavsim::render
