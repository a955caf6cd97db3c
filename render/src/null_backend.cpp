#include "uavsim/render/render_backend.h"

namespace uavsim::render {

void NullBackend::SetScene(const SceneSpec&) {}

void NullBackend::Render(const SceneSnapshot&, const CameraView&, const Channels&,
                         Frame* frame) {
  frame->rgb = RgbImage{};
  frame->depth = DepthImage{};
  frame->segmentation = SegmentationImage{};
  frame->stats = FrameStats{};
}

std::string NullBackend::Describe() const {
  return "null";
}

}  // namespace uavsim::render
