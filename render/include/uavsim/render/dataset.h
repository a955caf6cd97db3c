// The dataset writer (docs/rendering.md, "The dataset"): every content's frames rendered from the
// UAV's pose at capture time, with the other UAVs where they were then, sorted into torchvision
// ImageFolder trees by the tower that received them, with a manifest and a held-out test set from
// random poses over random region states.
//
// Layout under `out_dir/dataset/`:
//   tower_<i>/<class>/c<content>_f<k>.png   frames delivered to tower i
//   undelivered/<class>/c<content>_f<k>.png frames still on a UAV at the end (tower -1)
//   test/<class>/t<n>.png                   held-out set, test_frames_per_class per class
//   depth/<as above>                        depth of the frames of cameras that record it
//   segmentation/<as above>                 and their classes, where cameras record them
//   manifest.jsonl                          one JSON object a frame, in the order written
// Every capture is rendered by each camera its UAV carries; with more than one camera in the
// request a frame's name ends in its camera's (c<content>_f<k>_<camera>.png).
// Classes are `default`, `fire` and `smoke`, labelled from the frame's segmentation: `fire` if fire
// pixels are at least kFireFraction of the frame, else `smoke` if smoke pixels are at least
// kSmokeFraction, else `default`; the held-out set keeps clear cases only (kClearSmokeFraction).
// The same request gives byte-identical PNGs and manifest.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>
#include "uavsim/records/run_folder.h"
#include "uavsim/render/detection_labels.h"
#include "uavsim/render/camera.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/world/grid_map.h"
#include "uavsim/world/region_events.h"

namespace uavsim::render {

/// Fire pixels for class `fire` (0.2 %: 100 px of a 224 x 224 frame, a 4 m fire from 100 m; about
/// 8 px once a classifier resamples the frame to 64 x 64).
inline constexpr double kFireFraction = 0.002;
inline constexpr double kSmokeFraction = 0.02;  ///< smoke pixels for class `smoke` (2 %)
/// The held-out set keeps only frames whose label is clear: `default` with no fire pixel and
/// smoke under kClearSmokeFraction, `smoke` with no fire pixel. A frame with a sliver of fire or
/// a thin veil of smoke is a fair training frame but a coin toss to judge a model by.
inline constexpr double kClearSmokeFraction = 0.005;

/// Depth files count in centimetres (16 bits: to 655.34 m; 65535 is farther, or sky).
inline constexpr double kDatasetDepthUnitM = 0.01;

/// Every UAV of `track` but `except_uav` at `t_s` (records::FleetTrack::PositionAt), for the scene: level
/// and heading east, as the flight controller holds yaw 0. A UAV dead by then is left out.
std::vector<UavPose> FleetAt(const records::FleetTrack& track, double t_s, int except_uav);

struct DatasetRequest {
  world::GridMap map;
  std::vector<TowerPlacement> towers;
  /// Region states per epoch: region_history[e] holds from e * epoch_s (one entry per region).
  std::vector<std::vector<world::RegionState>> region_history;
  double epoch_s = 1.0;
  std::vector<records::Capture> captures;
  /// The other UAVs drawn in a content frame, where they were at its time; empty: none.
  records::FleetTrack fleet;
  /// The cameras (the run's [[sensors]]); the held-out set is rendered by the first.
  std::vector<sensors::Camera> cameras = {sensors::Camera{}};
  std::uint64_t seed = 0;  ///< the town, the fires, the jitter and the test set
  Eigen::Vector2d wind_xy_mps = Eigen::Vector2d::Zero();  ///< the run's mean wind (SceneLayout)
  double hour = 12.0;      ///< local solar time of the light
  int test_frames_per_class = 300;
  std::filesystem::path out_dir;  ///< the dataset goes to out_dir / "dataset"
  /// ImageFolder is always written (the towers train on it); kCoco and kYolo add their files.
  std::vector<DatasetFormat> formats = {DatasetFormat::kImageFolder};
};

struct DatasetSummary {
  int frames = 0;                        ///< content frames written
  std::array<int, 3> per_class{};        ///< content frames by class (RegionState order)
  int test_frames = 0;                   ///< held-out frames written
  std::array<int, 3> test_per_class{};   ///< always test_frames_per_class each
  int test_renders = 0;                  ///< frames rendered to fill the test set (some dropped)
  double render_s = 0.0;  ///< wall time from the first content frame to the manifest, test set included
};

/// The seeds of a run's scenes, shared by its dataset and its videos so that both show the same
/// town and the same fires. The town comes from the run's seed alone; each epoch's fires and smoke
/// are drawn anew (where a region keeps burning from one epoch to the next, ten minutes later its
/// fires burn elsewhere in it and its smoke drifts in that epoch's wind), so the frames a fixed
/// route delivers epoch after epoch are not one view of one fire again and again.
std::uint64_t RunLayoutSeed(std::uint64_t run_seed);
std::uint64_t RunEventSeed(std::uint64_t run_seed, int epoch);

/// The scene the dataset draws the content frames of 0-based epoch `epoch` in: the run's town and
/// that epoch's regions, fires and smoke (RunLayoutSeed, RunEventSeed of the request's seed).
SceneSpec ContentScene(const DatasetRequest& request, const SceneBuilder& builder, int epoch);

/// Draws `camera` carried by a UAV at (p_W, q_WB) at `t_s`, with `uavs` in view, as the dataset
/// draws a content frame (its gimbal, the light of `hour`), the `channels` asked into `frame`.
/// Returns the camera's view: its spec and pose.
CameraView DrawCarried(RenderBackend& backend, const sensors::Camera& camera, const Eigen::Vector3d& p_W,
                 const Eigen::Quaterniond& q_WB, double t_s, std::vector<UavPose> uavs, double hour,
                 const Channels& channels, Frame* frame);

/// Writes the dataset. The backend's scene is replaced. A previous `dataset/` is replaced as a
/// whole once the new one is complete (it is written to `dataset.partial/` first). Throws
/// std::invalid_argument on a request that does not fit the map, std::runtime_error if a file
/// cannot be written or the test set cannot be filled.
DatasetSummary WriteDataset(const DatasetRequest& request, RenderBackend& backend,
                            const SceneBuilder& builder);

/// The class a segmentation is labelled with (thresholds above).
world::RegionState LabelOf(const SegmentationImage& segmentation);

}  // namespace uavsim::render
