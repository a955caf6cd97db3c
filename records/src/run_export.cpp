#include "uavsim/records/run_export.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "uavsim/records/run_folder.h"
#include "uavsim/records/writing.h"

namespace uavsim::records {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

fs::path RecordOf(const fs::path& run_dir, const char* file) {
  const fs::path path = run_dir / file;
  if (!fs::is_regular_file(path)) {
    throw RunFolderError(path.string() + ": no such file; a run folder written by `uavsim run` holds it");
  }
  return path;
}

ordered_json ReadSummary(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  ordered_json summary;
  try {
    summary = ordered_json::parse(text.str());
  } catch (const ordered_json::parse_error& e) {
    throw RunFolderError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!summary.is_object()) throw RunFolderError(path.string() + ": not a JSON object");
  const auto frames = summary.find("tower_frames");
  if (frames == summary.end() || !frames->is_array() || frames->empty()) {
    throw RunFolderError(path.string() + ": 'tower_frames' is not a non-empty list (one entry a tower)");
  }
  return summary;
}

}  // namespace

std::string ExportRunJson(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir)) throw RunFolderError(run_dir.string() + ": no such folder");
  RefuseIncompleteRun(run_dir);
  const ordered_json summary = ReadSummary(RecordOf(run_dir, kSummaryJson));
  const FleetEnergy energy = ReadFleetEnergy(RecordOf(run_dir, kTelemetryCsv));
  const TowerFrames towers =
      ReadTowerFrames(RecordOf(run_dir, kTowersCsv), static_cast<int>(summary.at("tower_frames").size()));

  ordered_json out;
  out["run"] = run_dir.string();
  out["summary"] = summary;
  out["fleet_energy"] = {{"t_s", energy.t_s},
                         {"mean_j", energy.mean_j},
                         {"min_j", energy.min_j},
                         {"max_j", energy.max_j},
                         {"uavs", energy.uavs},
                         {"capacity_j", energy.capacity_j ? ordered_json(*energy.capacity_j) : ordered_json(nullptr)}};
  out["tower_frames"] = {{"t_s", towers.t_s}, {"frames", towers.frames}};
  return out.dump() + "\n";
}

}  // namespace uavsim::records
