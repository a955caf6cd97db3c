#include "uavsim/records/run_folder.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace uavsim::records {

namespace fs = std::filesystem;
using world::RegionState;

std::optional<Eigen::Vector3d> FleetTrack::PositionAt(int uav, double t_s) const {
  if (uav < 0 || uav >= static_cast<int>(uavs.size()) || uavs[static_cast<size_t>(uav)].empty()) return std::nullopt;
  const std::vector<Fix>& fixes = uavs[static_cast<size_t>(uav)];
  const auto after =
      std::upper_bound(fixes.begin(), fixes.end(), t_s, [](double t, const Fix& f) { return t < f.t_s; });
  const Fix& before = after == fixes.begin() ? fixes.front() : *(after - 1);
  if (before.dead) return std::nullopt;
  Eigen::Vector3d p_W = before.p_W;
  if (after != fixes.begin() && after != fixes.end() && after->t_s > before.t_s) {
    const double w = (t_s - before.t_s) / (after->t_s - before.t_s);
    p_W += w * (after->p_W - before.p_W);
  }
  return p_W;
}

namespace {

// Rounds to the printed 3 decimals first so that a tiny negative prints as 0.000, not -0.000.
double Mm(double x) { return std::round(x * 1e3) * 1e-3 + 0.0; }

}  // namespace

namespace {

std::string BoxJson(const std::optional<PixelBox>& b) {
  if (!b) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%d,%d,%d,%d]", (*b)[0], (*b)[1], (*b)[2], (*b)[3]);
  return buf;
}

double Round(double x, double unit) { return std::round(x / unit) * unit + 0.0; }

}  // namespace

std::string ManifestLine(const ManifestEntry& e) {
  std::string extras;
  if (!e.sensor.empty()) extras += ",\"sensor\":\"" + e.sensor + "\"";
  if (!e.depth_file.empty()) extras += ",\"depth\":\"" + e.depth_file + "\"";
  if (!e.segmentation_file.empty()) extras += ",\"segmentation\":\"" + e.segmentation_file + "\"";
  const std::string label(world::RegionStateName(e.label));
  const std::string region_state(world::RegionStateName(e.region_state));
  char buf[1536];
  std::snprintf(
      buf, sizeof buf,
      "{\"file\":\"%s\"%s,\"class\":\"%s\",\"tower\":%d,\"uav\":%d,\"content\":%d,\"region\":%d,"
      "\"region_state\":\"%s\",\"t_s\":%.3f,\"camera\":{\"p_W\":[%.3f,%.3f,%.3f],"
      "\"q_WC\":[%.9f,%.9f,%.9f,%.9f],\"width\":%d,\"height\":%d,\"fov_deg\":%.6f,\"fx\":%.6f,"
      "\"fy\":%.6f,\"cx\":%.6f,\"cy\":%.6f},\"fire_pixels\":%ld,\"smoke_pixels\":%ld,"
      "\"fire_box\":%s,\"smoke_box\":%s}\n",
      e.file.c_str(), extras.c_str(), label.c_str(), e.tower, e.uav, e.content, e.region, region_state.c_str(),
      Round(e.t_s, 1e-3), Round(e.p_WC.x(), 1e-3), Round(e.p_WC.y(), 1e-3), Round(e.p_WC.z(), 1e-3),
      Round(e.q_WC.w(), 1e-9), Round(e.q_WC.x(), 1e-9), Round(e.q_WC.y(), 1e-9), Round(e.q_WC.z(), 1e-9), e.width,
      e.height, e.fov_deg, e.focal_px, e.focal_px, e.width / 2.0, e.height / 2.0, e.fire_pixels, e.smoke_pixels,
      BoxJson(e.fire_box).c_str(), BoxJson(e.smoke_box).c_str());
  return buf;
}

void WriteRow(std::FILE* out, const TelemetryRow& r) {
  std::fprintf(out, "%.3f,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.6f,%.*s,%.3f,%.3f\n", r.t_s, r.uav,
               Mm(r.p_W.x()), Mm(r.p_W.y()), Mm(r.p_W.z()), Mm(r.v_W.x()), Mm(r.v_W.y()), Mm(r.v_W.z()),
               Mm(r.v_W.norm()), Mm(r.thrust_n), Mm(r.power_w), Mm(r.energy_j), r.soc, static_cast<int>(r.mode.size()),
               r.mode.data(), Mm(r.voltage_v), Mm(r.current_a));
}

void WriteRow(std::FILE* out, const TowerRow& r) {
  std::fprintf(out, "%.3f,%d,%d,%d,%d\n", r.t_s, r.tower, r.frames, r.contents, r.queued_frames);
}

void WriteRow(std::FILE* out, const DecisionRow& r) {
  char gap[32] = "";
  if (std::isfinite(r.gap)) std::snprintf(gap, sizeof(gap), "%.9f", r.gap);
  std::fprintf(out, "%d,%.3f,%d,%d,%.9f,%.9f,%.9f,%.*s,%lld,%s,%.6f\n", r.epoch, r.t_s, r.uav, r.tower, r.reward,
               r.r_data, r.r_power, static_cast<int>(r.solver.size()), r.solver.data(), r.nodes, gap,
               r.decide_wall_s);
}

void WriteRow(std::FILE* out, const EventRow& r) {
  const std::string_view state = world::RegionStateName(r.state);
  std::fprintf(out, "%d,%.3f,%d,%.3f,%.3f,%.*s\n", r.epoch, r.t_s, r.region, r.centre_m.x(), r.centre_m.y(),
               static_cast<int>(state.size()), state.data());
}

void WriteRow(std::FILE* out, const PredictionRow& r) {
  std::fprintf(out, "%d,%d,%d,%.3f,%.3f,%.3f\n", r.epoch, r.uav, r.scheduled ? 1 : 0, Mm(r.predicted_j), Mm(r.realised_j),
               Mm(r.capacity_j));
}

void WriteRow(std::FILE* out, const Capture& c, double delivered_t_s) {
  const std::string_view state = world::RegionStateName(c.state);
  std::fprintf(out, "%d,%d,%d,%.*s,%.3f,%d,%.3f,%.3f,%.3f,%.9f,%.9f,%.9f,%.9f,%d,%.3f\n", c.content, c.uav, c.region,
               static_cast<int>(state.size()), state.data(), c.t_s, c.frames, Mm(c.p_W.x()), Mm(c.p_W.y()),
               Mm(c.p_W.z()), c.q_WB.w(), c.q_WB.x(), c.q_WB.y(), c.q_WB.z(), c.tower, delivered_t_s);
}

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

[[noreturn]] void Fail(const fs::path& file, int line, const std::string& why) {
  throw RunFolderError(file.string() + ":" + std::to_string(line) + ": " + why);
}

long ToInt(const std::string& s, const fs::path& f, int line, const char* col) {
  try {
    size_t n = 0;
    const long v = std::stol(s, &n);
    if (n == s.size()) return v;
  } catch (const std::exception&) {
  }
  Fail(f, line, std::string("bad integer in column ") + col + ": '" + s + "'");
}

double ToDouble(const std::string& s, const fs::path& f, int line, const char* col) {
  try {
    size_t n = 0;
    const double v = std::stod(s, &n);
    if (n == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  Fail(f, line, std::string("bad number in column ") + col + ": '" + s + "'");
}

RegionState ToState(const std::string& s, const fs::path& f, int line) {
  for (int k = 0; k < world::kRegionStateCount; ++k) {
    if (s == world::RegionStateName(static_cast<RegionState>(k))) return static_cast<RegionState>(k);
  }
  Fail(f, line, "bad region state '" + s + "'");
}

struct Csv {
  fs::path file;
  std::ifstream in;
  std::map<std::string, size_t> columns;
  int line_no = 1;

  explicit Csv(const fs::path& f) : file(f), in(f) {
    if (!in) throw RunFolderError("cannot read " + f.string());
    std::string header;
    if (!std::getline(in, header)) Fail(file, 1, "no header");
    if (!header.empty() && header.back() == '\r') header.pop_back();
    const auto names = SplitCsv(header);
    for (size_t i = 0; i < names.size(); ++i) {
      // A name given twice would leave fewer columns than fields (found by fuzzing:
      // fuzz/regressions/run_records/).
      if (!columns.emplace(names[i], i).second) Fail(file, 1, "column '" + names[i] + "' given twice");
    }
  }
  size_t Column(const char* name) {
    const auto it = columns.find(name);
    if (it == columns.end()) Fail(file, 1, std::string("missing column '") + name + "'");
    return it->second;
  }
  // The next non-empty row, or false at the end.
  bool Next(std::vector<std::string>* cells) {
    std::string line;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      *cells = SplitCsv(line);
      if (cells->size() != columns.size())
        Fail(file, line_no, "expected " + std::to_string(columns.size()) + " fields, got " +
                                std::to_string(cells->size()));
      return true;
    }
    return false;
  }
};

}  // namespace

std::vector<Capture> ReadCaptures(const fs::path& contents_csv) {
  Csv csv(contents_csv);
  const size_t c_content = csv.Column("content"), c_uav = csv.Column("uav"),
               c_region = csv.Column("region"), c_state = csv.Column("state"),
               c_t = csv.Column("t_s"), c_frames = csv.Column("frames"), c_x = csv.Column("x_m"),
               c_y = csv.Column("y_m"), c_z = csv.Column("z_m"), c_qw = csv.Column("qw"),
               c_qx = csv.Column("qx"), c_qy = csv.Column("qy"), c_qz = csv.Column("qz"),
               c_tower = csv.Column("tower");
  std::vector<Capture> out;
  std::vector<std::string> row;
  while (csv.Next(&row)) {
    const int n = csv.line_no;
    const fs::path& f = csv.file;
    Capture c;
    c.content = static_cast<int>(ToInt(row[c_content], f, n, "content"));
    c.uav = static_cast<int>(ToInt(row[c_uav], f, n, "uav"));
    c.region = static_cast<int>(ToInt(row[c_region], f, n, "region"));
    c.state = ToState(row[c_state], f, n);
    c.t_s = ToDouble(row[c_t], f, n, "t_s");
    c.frames = static_cast<int>(ToInt(row[c_frames], f, n, "frames"));
    if (c.frames < 0) Fail(f, n, "negative frames");
    c.p_W = {ToDouble(row[c_x], f, n, "x_m"), ToDouble(row[c_y], f, n, "y_m"),
             ToDouble(row[c_z], f, n, "z_m")};
    c.q_WB = Eigen::Quaterniond(ToDouble(row[c_qw], f, n, "qw"), ToDouble(row[c_qx], f, n, "qx"),
                                ToDouble(row[c_qy], f, n, "qy"), ToDouble(row[c_qz], f, n, "qz"));
    if (c.q_WB.norm() < 1e-6) Fail(f, n, "zero quaternion");
    c.q_WB.normalize();
    c.tower = static_cast<int>(ToInt(row[c_tower], f, n, "tower"));
    out.push_back(c);
  }
  return out;
}

FleetTrack ReadFleetTrack(const fs::path& telemetry_csv) {
  Csv csv(telemetry_csv);
  const size_t c_t = csv.Column("t_s"), c_uav = csv.Column("uav"), c_x = csv.Column("x_m"),
               c_y = csv.Column("y_m"), c_z = csv.Column("z_m"), c_mode = csv.Column("mode");
  FleetTrack track;
  std::vector<std::string> row;
  while (csv.Next(&row)) {
    const int n = csv.line_no;
    const fs::path& f = csv.file;
    const long uav = ToInt(row[c_uav], f, n, "uav");
    if (uav < 0 || uav > 1000000) Fail(f, n, "uav out of range");
    if (static_cast<size_t>(uav) >= track.uavs.size()) track.uavs.resize(static_cast<size_t>(uav) + 1);
    std::vector<FleetTrack::Fix>& fixes = track.uavs[static_cast<size_t>(uav)];
    FleetTrack::Fix fix;
    fix.t_s = ToDouble(row[c_t], f, n, "t_s");
    if (!fixes.empty() && !(fix.t_s > fixes.back().t_s))
      Fail(f, n, "rows of uav " + std::to_string(uav) + " out of time order");
    fix.p_W = {ToDouble(row[c_x], f, n, "x_m"), ToDouble(row[c_y], f, n, "y_m"),
               ToDouble(row[c_z], f, n, "z_m")};
    fix.dead = row[c_mode] == "dead";
    fixes.push_back(fix);
  }
  return track;
}

std::vector<std::vector<RegionState>> ReadRegionHistory(const fs::path& events_csv) {
  Csv csv(events_csv);
  const size_t c_epoch = csv.Column("epoch"), c_region = csv.Column("region"),
               c_state = csv.Column("state");
  std::vector<std::vector<RegionState>> history;
  std::vector<std::vector<bool>> seen;
  std::vector<std::string> row;
  while (csv.Next(&row)) {
    const int n = csv.line_no;
    const long epoch = ToInt(row[c_epoch], csv.file, n, "epoch");
    const long region = ToInt(row[c_region], csv.file, n, "region");
    if (epoch < 1 || epoch > 1000000) Fail(csv.file, n, "epoch out of range");
    if (region < 0 || region > 1000000) Fail(csv.file, n, "region out of range");
    const RegionState s = ToState(row[c_state], csv.file, n);
    if (static_cast<size_t>(epoch) > history.size()) {
      history.resize(static_cast<size_t>(epoch));
      seen.resize(static_cast<size_t>(epoch));
    }
    auto& h = history[static_cast<size_t>(epoch - 1)];
    auto& sn = seen[static_cast<size_t>(epoch - 1)];
    if (static_cast<size_t>(region) >= h.size()) {
      h.resize(static_cast<size_t>(region) + 1, RegionState::kDefault);
      sn.resize(static_cast<size_t>(region) + 1, false);
    }
    if (sn[static_cast<size_t>(region)]) Fail(csv.file, n, "region listed twice in one epoch");
    h[static_cast<size_t>(region)] = s;
    sn[static_cast<size_t>(region)] = true;
  }
  for (size_t e = 0; e < history.size(); ++e) {
    if (history[e].size() != history.front().size() ||
        std::find(seen[e].begin(), seen[e].end(), false) != seen[e].end())
      throw RunFolderError(events_csv.string() + ": epoch " + std::to_string(e + 1) +
                           " does not list every region");
  }
  return history;
}

namespace {

/// Rows of one quantity by time and member (a UAV, a tower): each time's row of every member.
class ByTime {
 public:
  ByTime(const fs::path& file, const char* member) : file_(file), member_(member) {}

  void Add(double t_s, long id, double value, int line) {
    auto [it, fresh] = index_.try_emplace(t_s, rows_.size());
    if (fresh) rows_.emplace_back();
    std::vector<double>& row = rows_[it->second];
    const auto at = static_cast<std::size_t>(id);
    if (at >= row.size()) row.resize(at + 1, kAbsent);
    if (!std::isnan(row[at]))
      Fail(file_, line,
           "a second row for " + member_ + " " + std::to_string(id) + " at t_s=" + Format(t_s));
    row[at] = value;
    members_ = std::max(members_, at + 1);
  }

  /// Every time in order with a value of each of `members`; throws naming the first gap.
  std::vector<std::pair<double, std::vector<double>>> Complete(std::size_t members) const {
    std::vector<std::pair<double, std::vector<double>>> out;
    for (const auto& [t, k] : index_) {
      std::vector<double> row = rows_[k];
      row.resize(members, kAbsent);
      for (std::size_t m = 0; m < members; ++m) {
        if (std::isnan(row[m])) {
          throw RunFolderError(file_.string() + ": no row for " + member_ + " " +
                               std::to_string(m) + " at t_s=" + Format(t));
        }
      }
      out.emplace_back(t, std::move(row));
    }
    return out;
  }

  /// One more than the highest id seen: a gap in the ids is a member with no row at any time.
  std::size_t members() const { return members_; }

 private:
  static constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
  static std::string Format(double t_s) {
    std::ostringstream out;
    out << t_s;
    return out.str();
  }

  fs::path file_;
  std::string member_;
  std::map<double, std::size_t> index_;
  std::vector<std::vector<double>> rows_;
  std::size_t members_ = 0;
};

/// The mean, summed in extended precision so that equal values average to themselves.
double Mean(const std::vector<double>& values) {
  long double sum = 0.0L;
  for (double v : values) sum += v;
  return static_cast<double>(sum / static_cast<long double>(values.size()));
}

}  // namespace

FleetEnergy ReadFleetEnergy(const fs::path& telemetry_csv) {
  Csv csv(telemetry_csv);
  const size_t c_t = csv.Column("t_s"), c_uav = csv.Column("uav"),
               c_energy = csv.Column("energy_j"), c_soc = csv.Column("soc");
  ByTime energy(telemetry_csv, "UAV");
  std::vector<std::pair<double, double>>
      fullest;  // per UAV, (soc, energy_j) where soc was highest
  std::vector<std::string> row;
  while (csv.Next(&row)) {
    const int n = csv.line_no;
    const long uav = ToInt(row[c_uav], csv.file, n, "uav");
    if (uav < 0 || uav > 1000000) Fail(csv.file, n, "uav out of range");
    const double e = ToDouble(row[c_energy], csv.file, n, "energy_j");
    const double soc = ToDouble(row[c_soc], csv.file, n, "soc");
    energy.Add(ToDouble(row[c_t], csv.file, n, "t_s"), uav, e, n);
    if (static_cast<size_t>(uav) >= fullest.size()) fullest.resize(static_cast<size_t>(uav) + 1);
    fullest[static_cast<size_t>(uav)] = std::max(fullest[static_cast<size_t>(uav)], {soc, e});
  }
  if (energy.members() == 0) Fail(csv.file, csv.line_no, "no data rows");
  FleetEnergy out;
  out.uavs = static_cast<int>(energy.members());
  for (const auto& [t, values] : energy.Complete(energy.members())) {
    out.t_s.push_back(t);
    out.mean_j.push_back(Mean(values));
    out.min_j.push_back(*std::min_element(values.begin(), values.end()));
    out.max_j.push_back(*std::max_element(values.begin(), values.end()));
  }
  std::vector<double> capacities;
  for (const auto& [soc, e] : fullest) {
    if (soc > 0.05) capacities.push_back(e / soc);
  }
  if (!capacities.empty()) {
    const auto [lo, hi] = std::minmax_element(capacities.begin(), capacities.end());
    if (*hi <= 1.001 * *lo) {
      out.capacity_j = 10.0 * std::nearbyint(Mean(capacities) / 10.0);
    }
  }
  return out;
}

TowerFrames ReadTowerFrames(const fs::path& towers_csv, int towers) {
  Csv csv(towers_csv);
  const size_t c_t = csv.Column("t_s"), c_tower = csv.Column("tower"),
               c_frames = csv.Column("frames");
  ByTime frames(towers_csv, "tower");
  std::vector<std::string> row;
  while (csv.Next(&row)) {
    const int n = csv.line_no;
    const long tower = ToInt(row[c_tower], csv.file, n, "tower");
    if (tower < 0 || tower >= towers) {
      Fail(csv.file, n,
           "tower " + std::to_string(tower) + ", but the run has " + std::to_string(towers) +
               " towers");
    }
    frames.Add(ToDouble(row[c_t], csv.file, n, "t_s"), tower,
               ToDouble(row[c_frames], csv.file, n, "frames"), n);
  }
  if (frames.members() == 0) Fail(csv.file, csv.line_no, "no data rows");
  TowerFrames out;
  out.frames.resize(static_cast<size_t>(towers));
  for (const auto& [t, values] : frames.Complete(static_cast<size_t>(towers))) {
    out.t_s.push_back(t);
    for (size_t i = 0; i < values.size(); ++i) out.frames[i].push_back(values[i]);
  }
  return out;
}

}  // namespace uavsim::records
