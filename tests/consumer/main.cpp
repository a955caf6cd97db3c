// The paper scenario's first epoch through the installed core, one frame of its map through the
// installed renderer, and a classifier trained through the installed learning library, whose
// libtorch half it loads from the prefix: consumer OUT_DIR writes OUT_DIR/run/ and
// OUT_DIR/frame.png and prints what it did. Exits 1 with a message if anything fails.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>

#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/learning/classifier.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/image.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"

namespace {

void RenderMap(const uavsim::engine::Scenario& scenario, const std::filesystem::path& file) {
  uavsim::render::AssetLibrary assets(std::filesystem::path(CONSUMER_DATA_DIR) / "assets");
  uavsim::render::OsMesaBackend backend(assets);
  const uavsim::render::SceneBuilder builder(assets);
  uavsim::render::SceneLayout layout;
  layout.map = scenario.map;
  layout.states.assign(scenario.map.region_count(), {});
  for (const uavsim::world::TowerSpec& t : scenario.towers)
    layout.towers.push_back({t.base_xy_m, t.height_m});
  backend.SetScene(builder.Build(layout));

  uavsim::render::CameraView view;
  view.spec.width = 320;
  view.spec.height = 240;
  const Eigen::Vector3d centre(0.5 * scenario.map.size_m, 0.5 * scenario.map.size_m, 0.0);
  view.pose =
      uavsim::render::LookAtCameraPose(centre + Eigen::Vector3d(0.0, -900.0, 700.0), centre);
  uavsim::render::Frame frame;
  backend.Render({}, view, {}, &frame);
  uavsim::render::WritePng(file, frame.rgb);
  // A frame of one colour is a scene that did not draw (no assets, no context).
  bool varied = false;
  for (std::size_t i = 3; i < frame.rgb.rgb.size() && !varied; ++i)
    varied = frame.rgb.rgb[i] != frame.rgb.rgb[i % 3];
  if (!varied) throw std::runtime_error(file.string() + ": every pixel is the same colour");
  std::printf("rendered %s (%d x %d) with %s\n", file.c_str(), frame.rgb.width, frame.rgb.height,
              backend.Describe().c_str());
}

// Three classes of flat images, one colour each, learnt in a few epochs.
void TrainClassifier() {
  constexpr int kSize = 16;
  uavsim::learning::ImageSet set;
  set.size = kSize;
  for (int n = 0; n < 12; ++n) {
    const int label = n % 3;
    set.pixels.insert(set.pixels.end(), 3 * kSize * kSize, static_cast<std::uint8_t>(40 + 90 * label));
    set.labels.push_back(label);
  }
  uavsim::learning::TrainingOptions options;
  options.input_size = kSize;
  options.width = 0.5;
  options.epochs = 3;
  options.batch = 4;
  options.threads = 1;
  const uavsim::learning::TrainResult result = uavsim::learning::TrainClassifier(set, set, options);
  if (!std::isfinite(result.test_loss)) throw std::runtime_error("training gave a test loss that is not a number");
  std::printf("trained a %s classifier for %zu epochs: test accuracy %.0f %%\n", options.model.c_str(),
              result.epochs.size(), 100.0 * result.test_accuracy);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer OUT_DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path out = argv[1];
    const uavsim::engine::Scenario scenario = uavsim::engine::LoadPaperScenario();
    uavsim::engine::RunOptions options;
    options.out_dir = out / "run";
    options.duration_s = scenario.plan.epoch_s;
    const uavsim::engine::RunResult result = uavsim::engine::RunToFolder(scenario, options);
    std::printf("flew %.0f s of %s: %d of %d UAVs alive\n", result.sim_time_s,
                scenario.name.c_str(), result.uavs_alive, scenario.uav_count());
    RenderMap(scenario, out / "frame.png");
    TrainClassifier();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
