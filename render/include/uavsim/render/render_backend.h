// Render backends: the interface the engine draws frames through, the OSMesa backend that makes
// pixels (Mesa's llvmpipe, no display, no GPU) and a null backend for runs that need none.
#pragma once

#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "uavsim/render/asset_library.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/image.h"
#include "uavsim/render/scene.h"
#include "uavsim/sensors/camera.h"

namespace uavsim::render {

/// One camera's view of the scene.
struct CameraView {
  CameraSpec spec;
  CameraPose pose;
  int hidden_uav = -1;  ///< a UAV not drawn (the camera's own carrier), or -1
};

using sensors::Channel;

/// The channels asked of a frame, as a list: `{Channel::kRgb, Channel::kDepth}`; by default RGB
/// alone. The colour image is drawn and read back whatever the list (the segmentation's smoke is
/// read from its alpha); depth and segmentation are read only when listed.
class Channels {
 public:
  Channels() : Channels({Channel::kRgb}) {}
  Channels(std::initializer_list<Channel> channels) {
    for (Channel c : channels) Add(c);
  }
  explicit Channels(const std::vector<Channel>& channels) {
    for (Channel c : channels) Add(c);
  }
  bool Has(Channel channel) const { return (bits_ >> static_cast<unsigned>(channel)) & 1u; }

 private:
  void Add(Channel channel) { bits_ |= 1u << static_cast<unsigned>(channel); }

  unsigned bits_ = 0;
};

/// What a frame cost: how much of the scene was drawn after culling.
struct FrameStats {
  int instances_drawn = 0;   ///< meshes drawn (ground tiles, props, towers, UAVs)
  int instances_culled = 0;  ///< meshes outside the view frustum
  int sprites_drawn = 0;     ///< flames, glows and smoke puffs
  int draw_calls = 0;
  long triangles = 0;  ///< mesh and sprite triangles submitted
};

/// A rendered frame. Images are top row first; those not requested are left empty (0 x 0).
struct Frame {
  RgbImage rgb;
  DepthImage depth;
  SegmentationImage segmentation;
  FrameStats stats;
};

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;

  /// Replaces the scene; static geometry is built here, once, not per frame.
  virtual void SetScene(const SceneSpec& scene) = 0;
  /// Renders one frame into `frame`, reusing its buffers.
  virtual void Render(const SceneSnapshot& snapshot, const CameraView& view,
                      const Channels& channels, Frame* frame) = 0;
  /// Renders `frames[i]` from `views[i]`, all of one instant: a fleet's cameras at a camera tick.
  /// The frames are those Render gives, but that a backend may draw them together, for less than
  /// their cost one by one, and then round differently here and there: a pixel whose centre a
  /// triangle's edge grazes, depth in its last bits. Throws std::invalid_argument unless there
  /// are as many frames as views.
  virtual void RenderViews(const SceneSnapshot& snapshot, std::span<const CameraView> views,
                           const Channels& channels, std::span<Frame> frames);
  /// What draws: the GL version and renderer, or "null".
  virtual std::string Describe() const = 0;

 protected:
  /// RenderViews' check: one frame for each view.
  static void CheckOneFrameEach(std::size_t views, std::size_t frames);
};

/// Draws nothing: frames come back empty and free. For runs and tests that need no pixels.
class NullBackend final : public RenderBackend {
 public:
  void SetScene(const SceneSpec& scene) override;
  void Render(const SceneSnapshot& snapshot, const CameraView& view, const Channels& channels,
              Frame* frame) override;
  std::string Describe() const override;
};

/// Draws with OpenGL 3.3 core on an OSMesa context of its own. Models and textures come from
/// `assets`, which must outlive the backend. Throws std::runtime_error if no context can be made.
/// Backends may be used on several threads, one thread each; their calls take turns, one
/// backend of the process drawing at a time (Mesa 22.3's llvmpipe crashed on contexts drawing at
/// once: docs/rendering.md).
class OsMesaBackend final : public RenderBackend {
 public:
  explicit OsMesaBackend(AssetLibrary& assets);
  ~OsMesaBackend() override;
  OsMesaBackend(const OsMesaBackend&) = delete;
  OsMesaBackend& operator=(const OsMesaBackend&) = delete;

  void SetScene(const SceneSpec& scene) override;
  void Render(const SceneSnapshot& snapshot, const CameraView& view, const Channels& channels,
              Frame* frame) override;
  /// Draws the views side by side in two framebuffers, half in each, as many as they hold at a
  /// time, and reads them back once they are all drawn: llvmpipe hands a frame to its rasteriser
  /// threads and waits for them once per read-back, which costs more than a 64 x 48 frame's
  /// drawing; its threads rasterise the first half while the second half is drawn.
  void RenderViews(const SceneSnapshot& snapshot, std::span<const CameraView> views,
                   const Channels& channels, std::span<Frame> frames) override;
  /// A stream of frames with one in flight, such as a video's: draws `view` and returns while
  /// llvmpipe's rasteriser threads are still at it, handing back in `previous` the frame the call
  /// before began (true), or nothing on the first call since the last FinishFrames (false). The
  /// caller paints and encodes each frame while the next one is rasterised. The frames are those
  /// Render gives, in order.
  bool RenderNext(const SceneSnapshot& snapshot, const CameraView& view,
                  const Channels& channels, Frame* previous);
  /// Hands back the frame still in flight (true), or nothing if there is none (false).
  bool FinishFrames(Frame* last);
  std::string Describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavsim::render
