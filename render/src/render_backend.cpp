#include "uavsim/render/render_backend.h"

#include <stdexcept>
#include <string>

namespace uavsim::render {

void RenderBackend::CheckOneFrameEach(std::size_t views, std::size_t frames) {
  if (frames != views) {
    throw std::invalid_argument(std::to_string(frames) + " frames for " + std::to_string(views) +
                                " views (one each)");
  }
}

void RenderBackend::RenderViews(const SceneSnapshot& snapshot, std::span<const CameraView> views,
                                const Channels& channels, std::span<Frame> frames) {
  CheckOneFrameEach(views.size(), frames.size());
  for (std::size_t i = 0; i < views.size(); ++i) Render(snapshot, views[i], channels, &frames[i]);
}

}  // namespace uavsim::render
