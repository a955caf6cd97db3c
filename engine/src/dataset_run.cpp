#include "uavsim/engine/dataset_run.h"

#include "uavsim/engine/scenario.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"

namespace uavsim::engine {

render::DatasetSummary RenderRunDataset(const std::filesystem::path& run_dir, const DatasetOptions& options) {
  for (const char* file : {"scenario.toml", "contents.csv", "events.csv", "telemetry.csv"}) {
    if (!std::filesystem::is_regular_file(run_dir / file)) {
      throw RunFolderError((run_dir / file).string() + ": missing; a run folder written by `uavsim run` holds it");
    }
  }
  const Scenario scenario = LoadScenarioFile(run_dir / "scenario.toml");
  render::DatasetRequest request;
  request.map = scenario.map;
  for (const world::TowerSpec& t : scenario.towers) request.towers.push_back({t.base_xy_m, t.height_m});
  request.epoch_s = scenario.plan.epoch_s;
  request.seed = scenario.seed;
  request.camera.width = options.width;
  request.camera.height = options.height;
  request.test_frames_per_class = options.test_frames_per_class;
  request.out_dir = options.out_dir.empty() ? run_dir : options.out_dir;
  request.formats = options.formats;
  try {
    request.captures = render::ReadCaptures(run_dir / "contents.csv");
    request.region_history = render::ReadRegionHistory(run_dir / "events.csv");
    request.fleet = render::ReadFleetTrack(run_dir / "telemetry.csv");
  } catch (const std::runtime_error& e) {
    throw RunFolderError(e.what());
  }
  render::AssetLibrary assets(UAVSIM_ASSETS_DIR);
  render::OsMesaBackend backend(assets);
  const render::SceneBuilder builder(assets);
  return render::WriteDataset(request, backend, builder);
}

}  // namespace uavsim::engine
