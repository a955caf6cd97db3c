// The run folder's records, owned here: the name of every file `uavsim run` writes, the CSV
// headers and rows it writes them with, and the readers of the records that other parts read
// back (the dataset is rendered from contents.csv, events.csv and telemetry.csv; the reports
// read the fleet's energy and the towers' frames through `uavsim export`). README "The run folder"
// and docs/model.md section 9 say what each column holds.
#pragma once

#include <cstdio>
#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "uavsim/world/region_events.h"

namespace uavsim::records {

/// A run folder that cannot be read for what is asked of it: missing, a file missing or
/// malformed. The message names the path and what to do.
class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The files of a run folder.
inline constexpr const char* kScenarioToml = "scenario.toml";
inline constexpr const char* kTelemetryCsv = "telemetry.csv";
inline constexpr const char* kTowersCsv = "towers.csv";
inline constexpr const char* kDecisionsCsv = "decisions.csv";
inline constexpr const char* kEventsCsv = "events.csv";
inline constexpr const char* kContentsCsv = "contents.csv";
inline constexpr const char* kPredictionsCsv = "predictions.csv";
inline constexpr const char* kSummaryJson = "summary.json";
inline constexpr const char* kDatasetDir = "dataset";  ///< the rendered dataset (docs/rendering.md)
inline constexpr const char* kManifestJsonl = "manifest.jsonl";  ///< in dataset/

/// The CSV headers, exactly as written.
inline constexpr const char* kTelemetryHeader =
    "t_s,uav,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,thrust_n,power_w,energy_j,soc,mode,voltage_v,current_a";
/// towers.csv: queued_frames are on board of the UAVs on the tower's panels, not yet uploaded.
inline constexpr const char* kTowersHeader = "t_s,tower,frames,contents,queued_frames";
/// decisions.csv: solver, nodes and gap say how the epoch was decided (docs/scheduler.md);
/// decide_wall_s, its wall time, is the one column that differs between two runs of one scenario.
inline constexpr const char* kDecisionsHeader =
    "epoch,t_s,uav,tower,reward,r_data,r_power,solver,nodes,gap,decide_wall_s";
inline constexpr const char* kEventsHeader = "epoch,t_s,region,x_m,y_m,state";
/// predictions.csv: each epoch's predicted end-of-epoch energy of every UAV alive through it,
/// against the flight's (docs/scheduler.md section 3, "How close the prediction comes").
inline constexpr const char* kPredictionsHeader = "epoch,uav,scheduled,predicted_j,realised_j,capacity_j";
inline constexpr const char* kContentsHeader =
    "content,uav,region,state,t_s,frames,x_m,y_m,z_m,qw,qx,qy,qz,tower,delivered_t_s";

/// One row of telemetry.csv: a UAV at one telemetry instant.
struct TelemetryRow {
  double t_s = 0.0;
  int uav = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]; speed_mps is its norm
  double thrust_n = 0.0;
  double power_w = 0.0;
  double energy_j = 0.0;
  double soc = 0.0;
  std::string_view mode;  ///< FlightMode's name
  double voltage_v = 0.0;  ///< the battery's terminal voltage [V]
  double current_a = 0.0;  ///< out of the battery, negative while charging [A]
};

/// One row of towers.csv.
struct TowerRow {
  double t_s = 0.0;
  int tower = 0;
  int frames = 0;
  int contents = 0;
  int queued_frames = 0;  ///< on the panels, not yet uploaded
};

/// One row of decisions.csv: what one epoch's decision gave one UAV.
struct DecisionRow {
  int epoch = 1;  ///< from 1
  double t_s = 0.0;
  int uav = 0;
  int tower = -1;  ///< matched to, or -1
  double reward = 0.0;
  double r_data = 0.0;
  double r_power = 0.0;
  std::string_view solver;
  long long nodes = 0;
  double gap = 0.0;  ///< printed empty when not finite: the policy proves no bound
  double decide_wall_s = 0.0;
};

/// One row of predictions.csv.
struct PredictionRow {
  int epoch = 1;  ///< from 1
  int uav = 0;
  bool scheduled = false;
  double predicted_j = 0.0;
  double realised_j = 0.0;
  double capacity_j = 0.0;
};

/// One row of events.csv: a region's state over one epoch.
struct EventRow {
  int epoch = 1;  ///< from 1
  double t_s = 0.0;
  int region = 0;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  world::RegionState state = world::RegionState::kDefault;
};

/// One content of contents.csv: what a UAV captured of one region at one time.
struct Capture {
  int content = 0;
  int uav = 0;
  int region = 0;
  world::RegionState state = world::RegionState::kDefault;
  double t_s = 0.0;
  int frames = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  int tower = -1;  ///< tower that received it, -1 if undelivered
};

/// Where every UAV was through a run, from telemetry.csv: its positions at the telemetry rate.
struct FleetTrack {
  struct Fix {
    double t_s = 0.0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< centre of mass [m]
    bool dead = false;                              ///< on the ground after a fall, or removed
  };
  std::vector<std::vector<Fix>> uavs;  ///< by UAV id, each in time order

  /// Where `uav` was at `t_s`: linear between the fixes around t_s, held before the first and
  /// after the last; nothing for a UAV without fixes or dead by then.
  std::optional<Eigen::Vector3d> PositionAt(int uav, double t_s) const;
};

/// The fleet's energy through a run, from telemetry.csv: at each time the file has, the mean,
/// lowest and highest energy_j over the UAVs.
struct FleetEnergy {
  std::vector<double> t_s;     ///< in time order [s]
  std::vector<double> mean_j;  ///< [J]
  std::vector<double> min_j;   ///< [J]
  std::vector<double> max_j;   ///< [J]
  int uavs = 0;
  /// The battery size the UAVs share: energy_j / soc where each was fullest (soc above 0.05, so
  /// that the file's rounding of soc matters least), averaged and rounded to 10 J; none where
  /// they differ by more than 0.1 % or none was above 0.05.
  std::optional<double> capacity_j;
};

/// The frames each tower held through a run, from towers.csv.
struct TowerFrames {
  std::vector<double> t_s;                  ///< in time order [s]
  std::vector<std::vector<double>> frames;  ///< frames[tower][k], at t_s[k]
};

/// A pixel box [x0, y0, x1) x [y0, y1), from the image's top-left corner.
using PixelBox = std::array<int, 4>;

/// One line of dataset/manifest.jsonl: a frame of the dataset, with its camera.
struct ManifestEntry {
  std::string file;    ///< the RGB frame, under dataset/
  std::string sensor;  ///< its camera's name, written when the dataset has several; else empty
  std::string depth_file;         ///< written when the camera records depth; else empty
  std::string segmentation_file;  ///< written when it records segmentation; else empty
  world::RegionState label = world::RegionState::kDefault;  ///< the class its pixels give
  int tower = -1;    ///< the tower that received it; -1 undelivered or held out
  int uav = -1;      ///< -1 for a held-out frame
  int content = -1;  ///< -1 for a held-out frame
  int region = 0;
  world::RegionState region_state = world::RegionState::kDefault;
  double t_s = 0.0;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< camera position [m]
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();
  int width = 0;  ///< [pixels]
  int height = 0;
  double fov_deg = 0.0;  ///< vertical
  double focal_px = 0.0;
  long fire_pixels = 0;
  long smoke_pixels = 0;
  std::optional<PixelBox> fire_box;  ///< null when it shows none
  std::optional<PixelBox> smoke_box;
};

/// The manifest line of `entry`, newline included (docs/rendering.md lists its keys).
std::string ManifestLine(const ManifestEntry& entry);

/// Writes one row under its file's header, in the file's number formats (positions, speeds and
/// energies to the millimetre, a tiny negative as 0.000). A content's row adds when it was
/// delivered (-1: still on board).
void WriteRow(std::FILE* out, const TelemetryRow& row);
void WriteRow(std::FILE* out, const TowerRow& row);
void WriteRow(std::FILE* out, const DecisionRow& row);
void WriteRow(std::FILE* out, const EventRow& row);
void WriteRow(std::FILE* out, const PredictionRow& row);
void WriteRow(std::FILE* out, const Capture& content, double delivered_t_s);

/// Reads a run folder's contents.csv (columns by header name). Throws RunFolderError naming
/// `file:line` on a malformed row or a missing column.
std::vector<Capture> ReadCaptures(const std::filesystem::path& contents_csv);

/// Reads a run folder's telemetry.csv (columns by header name: t_s, uav, x_m, y_m, z_m, mode).
/// Throws RunFolderError naming `file:line` on a malformed row, a missing column, a negative
/// UAV id or a UAV's rows out of time order.
FleetTrack ReadFleetTrack(const std::filesystem::path& telemetry_csv);

/// Reads a run folder's telemetry.csv (columns t_s, uav, energy_j, soc) into the fleet's energy.
/// Throws RunFolderError naming `file:line` on a malformed row or a missing column, and the time
/// where a UAV of the file has no row or two.
FleetEnergy ReadFleetEnergy(const std::filesystem::path& telemetry_csv);

/// Reads a run folder's towers.csv (columns t_s, tower, frames) for `towers` towers. Throws
/// RunFolderError naming `file:line` on a malformed row, a missing column or a tower out of
/// range, and the time where a tower has no row or two.
TowerFrames ReadTowerFrames(const std::filesystem::path& towers_csv, int towers);

/// Reads a run folder's events.csv (epoch 1-based, one row per region) into per-epoch states.
/// Throws RunFolderError naming `file:line` on a malformed row.
std::vector<std::vector<world::RegionState>> ReadRegionHistory(
    const std::filesystem::path& events_csv);

}  // namespace uavsim::records
