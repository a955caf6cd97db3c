// The image dataset of a run: its recorded captures rendered from the UAVs' simulated poses, with
// the other UAVs where telemetry.csv has them, into <out>/dataset/ (tower folders by class,
// manifest.jsonl, the held-out test set). It reads only the run folder, so a dataset can be
// rendered again at another size without simulating again.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "uavsim/engine/scenario.h"
#include "uavsim/render/dataset.h"

namespace uavsim::pipeline {

struct DatasetOptions {
  /// Every camera's frame size instead of the scenario's ([[sensors]] width and height) [pixels].
  std::optional<int> width;
  std::optional<int> height;
  int test_frames_per_class = 300;   ///< held-out frames of each class
  std::filesystem::path out_dir;     ///< where dataset/ goes; empty: the run folder
  std::vector<render::DatasetFormat> formats = {render::DatasetFormat::kImageFolder};
};

/// The folder dataset/ goes into: `options.out_dir`, or the run folder when that is empty.
std::filesystem::path DatasetParent(const std::filesystem::path& run_dir, const DatasetOptions& options);

/// What a dataset of `scenario` draws with before any capture: its map, towers, epoch length,
/// seed and cameras ([[sensors]]).
render::DatasetRequest DatasetRequestOf(const engine::Scenario& scenario);

/// Renders the dataset of the run in `run_dir` (scenario.toml, contents.csv, events.csv,
/// telemetry.csv). Throws records::RunFolderError naming a file missing or malformed, or when the
/// run did not finish (its INCOMPLETE marker). The folder dataset/ goes into is marked incomplete
/// while it is written; a records::WriteError leaves the marker and the dataset as it was.
render::DatasetSummary RenderRunDataset(const std::filesystem::path& run_dir, const DatasetOptions& options);

}  // namespace uavsim::pipeline
