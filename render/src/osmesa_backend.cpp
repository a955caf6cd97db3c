// The OSMesa backend: a context, a framebuffer and the drawing code, put together per frame.
#include <stdexcept>

#include "gl_scene.h"
#include "osmesa_context.h"
#include "uavsim/render/render_backend.h"

namespace uavsim::render {

struct OsMesaBackend::Impl {
  explicit Impl(AssetLibrary& assets) : scene(assets) {}
  // Members are made in order: the context must be current before any GL object exists, and is
  // destroyed last.
  OsMesaContext context;
  Framebuffer framebuffer;
  GlScene scene;
  bool has_scene = false;
  std::vector<std::uint8_t> smoke_coverage;  ///< the colour buffer's alpha, kept between frames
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
  if (!impl_->has_scene) throw std::logic_error("OsMesaBackend::Render before SetScene");
  impl_->context.MakeCurrent();
  Framebuffer& fb = impl_->framebuffer;
  fb.Resize(view.spec.width, view.spec.height);
  fb.BindAndClear(impl_->scene.Background(snapshot), outputs.segmentation);
  impl_->scene.Draw(snapshot, view, &frame->stats);
  fb.ReadColour(&frame->rgb, outputs.segmentation ? &impl_->smoke_coverage : nullptr);
  if (outputs.depth) {
    fb.ReadDepth(view.spec.near_m, view.spec.far_m, &frame->depth);
  } else {
    frame->depth = DepthImage{};
  }
  if (outputs.segmentation) {
    fb.ReadSegmentation(&frame->segmentation);
    GlScene::LabelSmoke(impl_->smoke_coverage, &frame->segmentation);
  } else {
    frame->segmentation = SegmentationImage{};
  }
}

std::string OsMesaBackend::Describe() const {
  impl_->context.MakeCurrent();
  return impl_->context.Describe();
}

}  // namespace uavsim::render
