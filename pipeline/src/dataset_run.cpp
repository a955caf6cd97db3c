#include "uavsim/pipeline/dataset_run.h"

#include "uavsim/engine/data_dir.h"
#include "uavsim/records/writing.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"

namespace uavsim::pipeline {

std::filesystem::path DatasetParent(const std::filesystem::path& run_dir, const DatasetOptions& options) {
  return options.out_dir.empty() ? run_dir : options.out_dir;
}

render::DatasetRequest DatasetRequestOf(const engine::Scenario& scenario) {
  render::DatasetRequest request;
  request.map = scenario.map;
  for (const world::TowerSpec& t : scenario.towers) request.towers.push_back({t.base_xy_m, t.height_m});
  request.epoch_s = scenario.plan.epoch_s;
  request.seed = scenario.seed;
  request.wind_xy_mps = scenario.weather.wind_mps.head<2>();
  request.cameras = scenario.sensors;
  return request;
}

render::DatasetSummary RenderRunDataset(const std::filesystem::path& run_dir, const DatasetOptions& options) {
  records::RefuseIncompleteRun(run_dir);
  for (const char* file : {records::kScenarioToml, records::kContentsCsv, records::kEventsCsv, records::kTelemetryCsv}) {
    if (!std::filesystem::is_regular_file(run_dir / file)) {
      throw records::RunFolderError((run_dir / file).string() + ": missing; a run folder written by `uavsim run` holds it");
    }
  }
  render::DatasetRequest request = DatasetRequestOf(engine::LoadScenarioFile(run_dir / records::kScenarioToml));
  for (sensors::Camera& camera : request.cameras) {
    camera.width = options.width.value_or(camera.width);
    camera.height = options.height.value_or(camera.height);
  }
  request.test_frames_per_class = options.test_frames_per_class;
  request.out_dir = DatasetParent(run_dir, options);
  request.formats = options.formats;
  try {
    request.captures = records::ReadCaptures(run_dir / records::kContentsCsv);
    request.region_history = records::ReadRegionHistory(run_dir / records::kEventsCsv);
    request.fleet = records::ReadFleetTrack(run_dir / records::kTelemetryCsv);
  } catch (const std::runtime_error& e) {
    throw records::RunFolderError(e.what());
  }
  render::AssetLibrary assets(engine::AssetsDir());
  render::OsMesaBackend backend(assets);
  const render::SceneBuilder builder(assets);
  records::MarkIncomplete(request.out_dir, "render");
  const render::DatasetSummary summary = render::WriteDataset(request, backend, builder);
  records::ClearIncomplete(request.out_dir);
  return summary;
}

}  // namespace uavsim::pipeline
