// A run folder's records as one JSON document, what `uavsim export RUN --json` prints and
// scripts/report reads (docs/reports.md, "What the report reads"):
//   {"run": RUN, "summary": summary.json as written,
//    "fleet_energy": {"t_s", "mean_j", "min_j", "max_j": [...], "uavs": N, "capacity_j": J or null},
//    "tower_frames": {"t_s": [...], "frames": [[...] one list a tower]}}
#pragma once

#include <filesystem>
#include <string>

namespace uavsim::records {

/// The export of the run folder `run_dir` (summary.json, telemetry.csv, towers.csv), as JSON
/// text. Throws RunFolderError naming the file (and line) that is missing or malformed, or when
/// the run did not finish (RefuseIncompleteRun).
std::string ExportRunJson(const std::filesystem::path& run_dir);

}  // namespace uavsim::records
