#include "uavsim/engine/scenario.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "uavsim/assets/embedded_scenarios.h"
#include "uavsim/engine/python_policy.h"
#include "uavsim/engine/scenario_schema.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/vehicles/loop_stability.h"
#include "uavsim/world/generators.h"

namespace uavsim::engine {
namespace {

constexpr std::string_view kBaseName = "paper.toml (built-in)";
constexpr std::string_view kSetPrefix = "--set ";
// A generated table's size: far beyond city scale (the schema bounds fleet.uavs and fleet.epochs
// alone the same way), and small enough that a typo fails at once instead of exhausting memory.
constexpr std::int64_t kMaxWaypoints = 10000000;  // 160 MB of table

std::string TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

/// "file:line: " for a node from a file, "--set key=value: " (or the option's own words, such
/// as "--policy greedy") for an override.
std::string Where(const toml::source_region& source) {
  const std::string path = source.path ? *source.path : std::string(kBaseName);
  if (path.starts_with("--")) return path + ": ";
  return path + ":" + std::to_string(source.begin.line) + ": ";
}

[[noreturn]] void Fail(const toml::node& node, const std::string& what) {
  throw ScenarioError(Where(node.source()) + what);
}

std::vector<std::string> SplitKey(std::string_view key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

/// Lays `overlay` over `base`: tables merge key by key, anything else replaces. Nodes are moved,
/// which keeps their source positions for messages.
void Merge(toml::table& base, toml::table&& overlay, const std::string& prefix) {
  for (auto&& [key, node] : overlay) {
    const std::string path = prefix + std::string(key.str());
    toml::node* existing = base.get(key.str());
    if (existing && existing->is_table()) {
      if (!node.is_table()) {
        Fail(node, "key '" + path + "' must be a table, not " + TypeName(node));
      }
      Merge(*existing->as_table(), std::move(*node.as_table()), path + ".");
    } else {
      base.insert_or_assign(key.str(), std::move(node));
    }
  }
}

toml::table ParseToml(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": syntax error: " << e.description();
    throw ScenarioError(msg.str());
  }
}

void ApplyOverride(toml::table& root, const ScenarioOverride& o) {
  const std::string source = o.origin.empty() ? std::string(kSetPrefix) + o.key + "=" + o.value : o.origin;
  const std::vector<std::string> parts = SplitKey(o.key);
  toml::table* table = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = table->get(parts[i]);
    if (next && next->is_array_of_tables()) {
      throw ScenarioError(source + ": '" + parts[i] + "' is a list of tables ([[" + parts[i] +
                          "]]) whose entries --set cannot reach; list them in a scenario file, or set the "
                          "whole list: --set '" + parts[i] + "=[{name = \"a\", ...}]'");
    }
    if (!next || !next->is_table()) {
      throw ScenarioError(source + ": unknown key '" + o.key + "'");
    }
    table = next->as_table();
  }
  // The value is one TOML value (a number, an array, a quoted string); anything that does not
  // parse as TOML is taken as a bare string, so `--set power.preset=zeng2019` needs no quotes.
  if (o.value.find_first_of("\r\n") != std::string::npos) {
    throw ScenarioError(source + ": the value must be on one line");
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.value, source);
  } catch (const toml::parse_error&) {
    // Not TOML: a bare string, as a TOML literal string, which holds no quote, no control
    // character and no invalid UTF-8.
    try {
      if (o.value.find('\'') == std::string::npos) parsed = toml::parse("v = '" + o.value + "'", source);
    } catch (const toml::parse_error&) {
    }
    if (parsed.empty()) {
      throw ScenarioError(source + ": the value is neither TOML nor a plain string (one without quotes or "
                                   "control characters)");
    }
  }
  toml::node& value = *parsed.get("v");
  const toml::node* existing = table->get(parts.back());
  if (existing && existing->is_table()) {
    // A table merges key by key, as from a file; anything else cannot replace one.
    if (!value.is_table()) Fail(value, "key '" + o.key + "' must be a table, not " + TypeName(value));
    Merge(*table->get(parts.back())->as_table(), std::move(*value.as_table()), o.key + ".");
    return;
  }
  table->insert_or_assign(parts.back(), std::move(value));
}

/// Reads typed values from the merged table, each checked against its key's declaration in the
/// schema (uavsim/engine/scenario_schema.h); any key the schema does not declare is unknown.
class Reader {
 public:
  explicit Reader(const toml::table& root) : root_(root) {
    for (const ScenarioTable& table : ScenarioSchema()) {
      for (const ScenarioKey& key : table.keys) known_.insert(std::string(key.name));
      if (table.list) lists_.insert(std::string(table.name));
    }
  }

  const toml::node* Find(std::string_view key) {
    Declared(key);
    const toml::node* node = &root_;
    for (const std::string& part : SplitKey(key)) {
      const toml::table* table = node->as_table();
      node = table ? table->get(part) : nullptr;
      if (!node) return nullptr;
    }
    return node;
  }

  const toml::node& Require(std::string_view key) {
    const toml::node* node = Find(key);
    if (!node) throw ScenarioError(std::string(kBaseName) + ": missing key '" + std::string(key) + "'");
    return *node;
  }

  double Number(std::string_view key) { return CheckedNumber(Require(key), std::string(key), Declared(key).range); }

  std::optional<double> OptionalNumber(std::string_view key) {
    const toml::node* node = Find(key);
    if (!node) return std::nullopt;
    return CheckedNumber(*node, std::string(key), Declared(key).range);
  }

  std::int64_t Integer(std::string_view key) {
    const toml::node& node = Require(key);
    if (!node.is_integer()) Fail(node, "key '" + std::string(key) + "' must be an integer, not " + TypeName(node));
    const std::int64_t v = node.as_integer()->get();
    const ScenarioKey& declared = Declared(key);
    if (v < declared.int_lo || v > declared.int_hi) {
      Fail(node, "key '" + std::string(key) + "' = " + std::to_string(v) + " is out of range; allowed: [" +
                     std::to_string(declared.int_lo) + ", " + std::to_string(declared.int_hi) + "]");
    }
    return v;
  }

  std::optional<std::int64_t> OptionalInteger(std::string_view key) {
    if (!Find(key)) return std::nullopt;
    return Integer(key);
  }

  bool Boolean(std::string_view key) {
    const toml::node& node = Require(key);
    if (!node.is_boolean()) Fail(node, "key '" + std::string(key) + "' must be true or false, not " + TypeName(node));
    return node.as_boolean()->get();
  }

  /// A string, one of the key's choices where it declares them.
  std::string String(std::string_view key) {
    const toml::node& node = Require(key);
    if (!node.is_string()) Fail(node, "key '" + std::string(key) + "' must be a string, not " + TypeName(node));
    std::string v = node.as_string()->get();
    const ScenarioKey& declared = Declared(key);
    if (declared.choices && !declared.OpenChoice(v)) {
      const std::vector<std::string> allowed = declared.choices();
      if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
        Fail(node, "key '" + std::string(key) + "' = '" + v + "' is not allowed; allowed: " + declared.ChoiceList());
      }
    }
    return v;
  }

  /// A fixed-length array of numbers.
  std::vector<double> Numbers(const toml::node& node, const std::string& key, size_t length,
                              const Range& range) {
    const toml::array* array = node.as_array();
    if (!array || array->size() != length) {
      Fail(node, "key '" + key + "' must be an array of " + std::to_string(length) + " numbers");
    }
    std::vector<double> values;
    for (const toml::node& element : *array) values.push_back(CheckedNumber(element, key, range));
    return values;
  }

  /// The array of numbers a kNumbers key declares.
  std::vector<double> Numbers(std::string_view key) {
    const ScenarioKey& declared = Declared(key);
    return Numbers(Require(key), std::string(key), static_cast<size_t>(declared.length), declared.range);
  }

  /// The array of strings a kStrings key declares: each one of its choices, each once.
  std::vector<std::string> Strings(std::string_view key) {
    const toml::node& node = Require(key);
    const toml::array* array = node.as_array();
    const ScenarioKey& declared = Declared(key);
    const std::string name(key);
    if (!array || array->empty()) Fail(node, "key '" + name + "' must be a non-empty array of strings");
    const std::vector<std::string> allowed = declared.choices();
    std::vector<std::string> values;
    for (const toml::node& element : *array) {
      if (!element.is_string()) Fail(element, "key '" + name + "' must hold strings, not " + TypeName(element));
      const std::string v = element.as_string()->get();
      if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
        Fail(element, "key '" + name + "' holds '" + v + "', which is not allowed; allowed: " + declared.ChoiceList());
      }
      if (std::find(values.begin(), values.end(), v) != values.end()) {
        Fail(element, "key '" + name + "' holds '" + v + "' twice");
      }
      values.push_back(v);
    }
    return values;
  }

  /// Three probabilities (default, smoke, fire) that sum to 1.
  world::StateDistribution Distribution(const toml::node& node, const std::string& key) {
    const std::vector<double> p = Numbers(node, key, world::kRegionStateCount, Range::Closed(0.0, 1.0));
    const double sum = p[0] + p[1] + p[2];
    if (std::abs(sum - 1.0) > 1e-9) {  // rounding of a hand-written row is far below 1e-9
      Fail(node, "key '" + key + "' must sum to 1 (default, smoke, fire), not " + ShortestText(sum));
    }
    return {p[0], p[1], p[2]};
  }

  Eigen::Vector3d Vector3(std::string_view key) {
    const std::vector<double> v = Numbers(key);
    return {v[0], v[1], v[2]};
  }

  /// An array of [x, y] points on the map.
  std::vector<Eigen::Vector2d> Points(const toml::node& node, const std::string& key, double map_size) {
    const toml::array* array = node.as_array();
    if (!array) Fail(node, "key '" + key + "' must be an array of [x, y] points, not " + TypeName(node));
    std::vector<Eigen::Vector2d> points;
    for (const toml::node& element : *array) {
      const std::vector<double> xy = Numbers(element, key, 2, Range::Closed(0.0, map_size));
      points.emplace_back(xy[0], xy[1]);
    }
    return points;
  }

  /// Throws for the first key in the table that the schema does not declare.
  void RejectUnknown() const { RejectUnknownIn(root_, ""); }

 private:
  /// Every key the loader reads is declared: reading one that is not is a bug of the loader.
  static const ScenarioKey& Declared(std::string_view key) {
    const ScenarioKey* declared = FindScenarioKey(key);
    if (!declared) throw std::logic_error("scenario key '" + std::string(key) + "' is read but not declared");
    return *declared;
  }

  double CheckedNumber(const toml::node& node, const std::string& key, const Range& range) {
    if (!node.is_number()) Fail(node, "key '" + key + "' must be a number, not " + TypeName(node));
    const double v = node.value<double>().value();
    if (!range.Contains(v)) {
      Fail(node, "key '" + key + "' = " + ShortestText(v) + " is out of range; allowed: " + range.str());
    }
    return v;
  }

  std::string KnownKeysUnder(const std::string& prefix) const {
    std::set<std::string> names;
    for (const std::string& k : known_) {
      if (k.starts_with(prefix)) {
        const std::string rest = k.substr(prefix.size());
        names.insert(rest.substr(0, rest.find('.')));
      }
    }
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return list;
  }

  void RejectUnknownIn(const toml::table& table, const std::string& prefix) const {
    for (auto&& [key, node] : table) {
      const std::string path = prefix + std::string(key.str());
      const bool known_leaf = known_.contains(path);
      const bool known_table =
          std::any_of(known_.begin(), known_.end(), [&](const std::string& k) { return k.starts_with(path + "."); });
      if (node.is_table() && known_table) {
        RejectUnknownIn(*node.as_table(), path + ".");
      } else if (lists_.contains(path) && node.is_array_of_tables()) {
        for (const toml::node& entry : *node.as_array()) RejectUnknownIn(*entry.as_table(), path + ".");
      } else if (!known_leaf) {
        const std::string parent = prefix.substr(0, prefix.empty() ? 0 : prefix.size() - 1);
        const std::string where = prefix.empty()           ? "at the top level"
                                  : lists_.contains(parent) ? "in [[" + parent + "]]"
                                                            : "in [" + parent + "]";
        Fail(node, "unknown key '" + path + "'; allowed " + where + ": " + KnownKeysUnder(prefix));
      }
    }
  }

  const toml::table& root_;
  std::set<std::string> known_;
  std::set<std::string> lists_;  ///< tables that are lists ([[name]])
};

/// The power parameters, and the node a failed consistency check should point at: the last
/// override given, or the preset.
vehicles::RotorPowerParams ReadPower(Reader& r, const toml::node*& blame) {
  blame = &r.Require("power.preset");
  vehicles::RotorPowerParams p = vehicles::RotorPowerPreset(r.String("power.preset"));
  // Each preset parameter may be overridden by its own key.
  const struct {
    const char* key;
    double* field;
  } overrides[] = {
      {"power.profile_drag_coeff", &p.profile_drag_coeff},
      {"power.air_density_kgpm3", &p.air_density_kgpm3},
      {"power.rotor_solidity", &p.rotor_solidity},
      {"power.rotor_disc_area_m2", &p.rotor_disc_area_m2},
      {"power.blade_angular_velocity_radps", &p.blade_angular_velocity_radps},
      {"power.rotor_radius_m", &p.rotor_radius_m},
      {"power.induced_power_factor", &p.induced_power_factor},
      {"power.fuselage_drag_ratio", &p.fuselage_drag_ratio},
      {"power.tip_speed_mps", &p.tip_speed_mps},
      {"power.weight_n", &p.weight_n},
  };
  for (const auto& o : overrides) {
    if (auto v = r.OptionalNumber(o.key)) {
      *o.field = *v;
      blame = r.Find(o.key);
    }
  }
  if (auto v0 = r.OptionalNumber("power.induced_velocity_mps")) {
    p.induced_velocity_rule = vehicles::InducedVelocityRule::kPrinted;
    p.induced_velocity_mps = *v0;
    blame = r.Find("power.induced_velocity_mps");
  }
  return p;
}

// The resolved scenario in TOML. toml++'s own formatter prints every float with 17 digits
// (17.399999999999999); this writer prints the shortest text that reads back to the same double,
// and keeps arrays on one line per row, so the file stays readable and still round-trips exactly.
void WriteValue(std::ostream& out, const toml::node& node) {
  if (const auto* v = node.as_floating_point()) {
    const double x = v->get();
    if (std::isnan(x)) {
      out << "nan";
    } else if (std::isinf(x)) {
      out << (x > 0 ? "inf" : "-inf");
    } else {
      char buf[64];
      const auto end = std::to_chars(buf, buf + sizeof(buf), x).ptr;
      const std::string text(buf, end);
      out << text << (text.find_first_of(".en") == std::string::npos ? ".0" : "");
    }
  } else if (const auto* a = node.as_array()) {
    const bool nested = !a->empty() && a->front().is_array() && a->front().as_array()->front().is_array();
    out << '[';
    for (size_t i = 0; i < a->size(); ++i) {
      if (nested) out << "\n  ";
      WriteValue(out, *a->get(i));
      if (i + 1 < a->size()) out << (nested ? "," : ", ");
    }
    out << (nested ? ",\n]" : "]");
  } else if (const auto* t = node.as_table()) {
    out << toml::toml_formatter{*t};  // inline tables do not occur in scenarios
  } else {
    node.visit([&out](const auto& leaf) { out << toml::toml_formatter{leaf}; });
  }
}

void WriteTable(std::ostream& out, const toml::table& table, const std::string& prefix) {
  for (auto&& [key, node] : table) {
    if (!node.is_table() && !(node.is_array_of_tables() && !node.as_array()->empty())) {
      out << key.str() << " = ";
      WriteValue(out, node);
      out << '\n';
    }
  }
  for (auto&& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    if (node.is_table()) {
      out << "\n[" << name << "]\n";
      WriteTable(out, *node.as_table(), name + ".");
    } else if (node.is_array_of_tables() && !node.as_array()->empty()) {
      for (const toml::node& entry : *node.as_array()) {
        out << "\n[[" << name << "]]\n";
        WriteTable(out, *entry.as_table(), name + ".");
      }
    }
  }
}

bool FromBase(const toml::node& node) {
  return node.source().path && *node.source().path == kBaseName;
}

/// fleet.waypoints_m as the paper gives it, or a generated table (docs/model.md section 2,
/// "Generated scenarios"). A generated fleet drops the base's table from `root`, so the resolved
/// scenario names the generator and its sizes, not the paper's table.
std::vector<std::vector<Eigen::Vector2d>> ReadTrajectories(Reader& r, toml::table& root,
                                                           const world::GridMap& map, std::uint64_t seed) {
  const world::Trajectory kind = world::TrajectoryFromName(r.String("fleet.trajectory"));
  const std::optional<std::int64_t> uavs = r.OptionalInteger("fleet.uavs");
  const std::optional<std::int64_t> epochs = r.OptionalInteger("fleet.epochs");
  const toml::node& table_node = r.Require("fleet.waypoints_m");
  if (kind != world::Trajectory::kTable) {
    if (!FromBase(table_node)) {
      Fail(table_node, "key 'fleet.waypoints_m' is only read with fleet.trajectory = 'table', not '" +
                           r.String("fleet.trajectory") + "'");
    }
    const toml::array* base_rows = table_node.as_array();
    const int m = static_cast<int>(uavs.value_or(static_cast<std::int64_t>(base_rows->front().as_array()->size())));
    const int k = static_cast<int>(epochs.value_or(static_cast<std::int64_t>(base_rows->size())));
    if (static_cast<std::int64_t>(m) * k > kMaxWaypoints) {
      Fail(*r.Find("fleet.trajectory"), "fleet.uavs x fleet.epochs = " + std::to_string(m) + " x " + std::to_string(k) +
                                            " waypoints; allowed: at most " + std::to_string(kMaxWaypoints));
    }
    toml::table& fleet = *root.get("fleet")->as_table();
    fleet.erase("waypoints_m");
    fleet.insert_or_assign("uavs", m);
    fleet.insert_or_assign("epochs", k);
    return world::GenerateWaypoints(kind, m, k, map, seed);
  }
  const toml::array* rows = table_node.as_array();
  if (!rows || rows->empty()) {
    Fail(table_node, "key 'fleet.waypoints_m' must be a non-empty array of rows of [x, y] points");
  }
  std::vector<std::vector<Eigen::Vector2d>> table;
  for (const toml::node& row : *rows) {
    table.push_back(r.Points(row, "fleet.waypoints_m", map.size_m));
    if (table.back().size() != table.front().size() || table.back().empty()) {
      Fail(row, "key 'fleet.waypoints_m': every row must list the same number (>= 1) of UAVs");
    }
  }
  // With a table the sizes are the table's; naming them is allowed when they agree.
  const auto check = [&](std::string_view key, const std::optional<std::int64_t>& given, size_t actual) {
    if (given && *given != static_cast<std::int64_t>(actual)) {
      Fail(*r.Find(key), "key '" + std::string(key) + "' = " + std::to_string(*given) + " disagrees with fleet.waypoints_m (" +
                             std::to_string(actual) + "); with fleet.trajectory = 'table' the table sets it");
    }
  };
  check("fleet.uavs", uavs, table.front().size());
  check("fleet.epochs", epochs, table.size());
  return table;
}

/// Altitude layers: at most fleet.layers of them, UAV j on layer j mod L (docs/model.md section 2,
/// "Altitude layers and separation").
void ReadAltitudeLayers(Reader& r, Scenario& s) {
  const double altitude = r.Number("fleet.altitude_m");
  const double spacing = r.Number("fleet.layer_spacing_m");
  const int max_layers = static_cast<int>(r.Integer("fleet.layers"));
  const int m = static_cast<int>(s.plan.waypoints_xy.front().size());
  const int layers = std::min(m, max_layers);
  s.airspace.layers = layers;
  s.airspace.layer_spacing_m = spacing;
  s.airspace.shared_layers = m > layers;
  const double lowest = altitude - 0.5 * (layers - 1) * spacing;
  if (!(lowest > 0.0)) {
    Fail(r.Require("fleet.altitude_m"),
         "fleet.altitude_m = " + ShortestText(altitude) + " with " + std::to_string(layers) +
             " layers of fleet.layer_spacing_m = " + ShortestText(spacing) + " puts the lowest layer at " +
             ShortestText(lowest) + " m, below the ground; allowed: altitude_m > (layers - 1) / 2 * layer_spacing_m = " +
             ShortestText(0.5 * (layers - 1) * spacing));
  }
  for (int j = 0; j < m; ++j) {
    s.plan.altitude_m.push_back(altitude + ((j % layers) - 0.5 * (layers - 1)) * spacing);
  }
}

/// towers.positions_m as given, or a generated layout over the area the trajectories cover.
std::vector<Eigen::Vector2d> ReadTowerPositions(Reader& r, toml::table& root, const world::GridMap& map,
                                                const std::vector<std::vector<Eigen::Vector2d>>& waypoints) {
  const world::TowerLayout layout = world::TowerLayoutFromName(r.String("towers.layout"));
  const std::optional<std::int64_t> count = r.OptionalInteger("towers.count");
  const toml::node& positions = r.Require("towers.positions_m");
  if (layout == world::TowerLayout::kPositions) {
    const std::vector<Eigen::Vector2d> xy = r.Points(positions, "towers.positions_m", map.size_m);
    if (count && *count != static_cast<std::int64_t>(xy.size())) {
      Fail(*r.Find("towers.count"), "key 'towers.count' = " + std::to_string(*count) +
                                        " disagrees with towers.positions_m (" + std::to_string(xy.size()) +
                                        "); with towers.layout = 'positions' the list sets it");
    }
    return xy;
  }
  if (!FromBase(positions)) {
    Fail(positions, "key 'towers.positions_m' is only read with towers.layout = 'positions', not '" +
                        r.String("towers.layout") + "'");
  }
  const int n = static_cast<int>(count.value_or(static_cast<std::int64_t>(positions.as_array()->size())));
  toml::table& towers = *root.get("towers")->as_table();
  towers.erase("positions_m");
  towers.insert_or_assign("count", n);
  // The area the trajectories cover, at least a region wide each way (a lawnmower of one epoch
  // covers a line), inside the map.
  auto [lo, hi] = world::CoveredArea(waypoints);
  const Eigen::Vector2d pad = ((Eigen::Vector2d::Constant(map.region_size_m()) - (hi - lo)) / 2).cwiseMax(0.0);
  lo = (lo - pad).cwiseMax(0.0);
  hi = (hi + pad).cwiseMin(map.size_m);
  return world::LayOutTowers(layout, n, lo, hi);
}

/// [scenario] and [simulation].
void ReadSimulation(Reader& r, Scenario& s) {
  s.name = r.String("scenario.name");
  if (s.name.empty() || s.name.find_first_not_of(
                            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") !=
                            std::string::npos) {
    Fail(r.Require("scenario.name"),
         "key 'scenario.name' = '" + s.name + "' is not allowed; allowed: letters, digits, '_', '.', '-'");
  }
  s.seed = static_cast<std::uint64_t>(r.Integer("scenario.seed"));

  SimulationSpec& sim = s.simulation;
  sim.physics_hz = static_cast<int>(r.Integer("simulation.physics_hz"));
  sim.control_hz = static_cast<int>(r.Integer("simulation.control_hz"));
  sim.telemetry_hz = static_cast<int>(r.Integer("simulation.telemetry_hz"));
  for (const char* key : {"simulation.control_hz", "simulation.telemetry_hz"}) {
    const int hz = static_cast<int>(r.Require(key).as_integer()->get());
    if (sim.physics_hz % hz != 0) {
      Fail(r.Require(key), std::string("key '") + key + "' = " + std::to_string(hz) +
                               " must divide simulation.physics_hz = " + std::to_string(sim.physics_hz));
    }
  }
  sim.gravity_mps2 = r.Number("simulation.gravity_mps2");
}

/// [map] and [fleet]: the map, the trajectories and their altitude layers.
void ReadFleet(Reader& r, toml::table& root, Scenario& s) {
  s.map.size_m = r.Number("map.size_m");
  s.map.regions_per_side = static_cast<int>(r.Integer("map.regions_per_side"));

  s.plan.epoch_s = r.Number("fleet.epoch_s");
  s.cruise_speed_mps = r.Number("fleet.cruise_speed_mps");
  s.eta_u = r.Number("fleet.eta_u");
  s.initial_soc = r.Number("fleet.initial_soc");
  s.plan.waypoints_xy = ReadTrajectories(r, root, s.map, s.seed);
  ReadAltitudeLayers(r, s);
}

/// [towers].
void ReadTowers(Reader& r, toml::table& root, Scenario& s) {
  world::TowerSpec tower;
  tower.height_m = r.Number("towers.height_m");
  tower.mast_width_m = r.Number("towers.mast_width_m");
  tower.panels = static_cast<int>(r.Integer("towers.panels"));
  tower.panel_size_m = r.Number("towers.panel_size_m");
  tower.tx_power_w = r.Number("towers.tx_power_w");
  tower.eta_t = r.Number("towers.eta_t");
  tower.upload_mbps = r.OptionalNumber("towers.upload_mbps");
  const std::vector<Eigen::Vector2d> tower_xy = ReadTowerPositions(r, root, s.map, s.plan.waypoints_xy);
  for (size_t i = 0; i < tower_xy.size(); ++i) {
    tower.id = static_cast<int>(i);
    tower.base_xy_m = tower_xy[i];
    s.towers.push_back(tower);
  }
}

/// The controller's loops must be stable at the control rate (docs/model.md section 4,
/// "Stability"): the innermost unstable one is named, with its gain's bound.
void CheckControllerStability(Reader& r, const Scenario& s) {
  const SimulationSpec& sim = s.simulation;
  const vehicles::StabilityCheck check =
      vehicles::CheckStability(s.controller, {sim.control_dt_s(), sim.physics_dt_s(), s.airframe.motor_time_constant_s});
  if (check.stable) return;
  const std::string gain(vehicles::GainName(check.loop));
  // Rounded down, so the bound printed is itself stable.
  const double unit = std::pow(10.0, std::floor(std::log10(check.bound)) - 3.0);
  std::string inner;
  for (int k = 0; k < static_cast<int>(check.loop); ++k) {
    const auto loop = static_cast<vehicles::Loop>(k);
    inner += (inner.empty() ? " (" : ", ") + std::string(vehicles::GainName(loop)) + " = " +
             ShortestText(r.Number("controller." + std::string(vehicles::GainName(loop))));
  }
  if (!inner.empty()) inner += ")";
  std::ostringstream msg;
  msg << "key 'controller." << gain << "' = " << ShortestText(check.gain)
      << " makes the flight controller unstable at the control rate of " << sim.control_hz
      << " Hz (a disturbance grows " << ShortestText(std::round(check.spectral_radius * 1e4) / 1e4)
      << "x a control tick): with the loops inside it as given" << inner << ", " << gain << " must be below "
      << ShortestText(std::floor(check.bound / unit) * unit) << " (docs/model.md section 4, \"Stability\")";
  Fail(r.Require("controller." + gain), msg.str());
}

/// [vehicle], [controller] and [power]: the airframe, its flight controller and its power model.
void ReadVehicle(Reader& r, Scenario& s) {
  const SimulationSpec& sim = s.simulation;
  vehicles::QuadrotorSpec& a = s.airframe;
  a.mass_kg = r.Number("vehicle.mass_kg");
  a.inertia_kgm2 = r.Vector3("vehicle.inertia_kgm2");
  a.collision_box_m = r.Vector3("vehicle.collision_box_m");
  a.arm_length_m = r.Number("vehicle.arm_length_m");
  a.thrust_coeff = r.Number("vehicle.thrust_coeff");
  a.torque_coeff = r.Number("vehicle.torque_coeff");
  a.max_rotor_speed_radps = r.Number("vehicle.max_rotor_speed_radps");
  a.motor_time_constant_s = r.Number("vehicle.motor_time_constant_s");
  a.drag_linear = r.Vector3("vehicle.drag_linear");
  a.drag_quadratic = r.Vector3("vehicle.drag_quadratic");
  s.drivetrain.efficiency = r.Number("vehicle.drivetrain_efficiency");
  s.drivetrain.payload_w = r.Number("vehicle.payload_w");
  const double weight = a.mass_kg * sim.gravity_mps2;
  if (!(a.max_total_thrust_n() >= 1.2 * weight)) {
    std::ostringstream msg;
    msg << "vehicle: the rotors give at most " << a.max_total_thrust_n() << " N, less than 1.2 m g = "
        << 1.2 * weight << " N (4 thrust_coeff max_rotor_speed_radps^2 must exceed it)";
    Fail(r.Require("vehicle.max_rotor_speed_radps"), msg.str());
  }

  vehicles::ControllerSpec& c = s.controller;
  c.position_gain = r.Number("controller.position_gain");
  c.velocity_gain = r.Number("controller.velocity_gain");
  c.velocity_integral_gain = r.Number("controller.velocity_integral_gain");
  c.attitude_gain = r.Number("controller.attitude_gain");
  c.rate_gain = r.Number("controller.rate_gain");
  c.max_climb_mps = r.Number("controller.max_climb_mps");
  c.max_accel_mps2 = r.Number("controller.max_accel_mps2");
  c.max_tilt_rad = r.Number("controller.max_tilt_deg") * std::numbers::pi / 180.0;
  c.max_rate_radps = r.Number("controller.max_rate_degps") * std::numbers::pi / 180.0;
  c.max_speed_mps = s.cruise_speed_mps;
  CheckControllerStability(r, s);

  const toml::node* power_blame = nullptr;
  s.power = ReadPower(r, power_blame);
  s.thrust_coupled_power = r.Boolean("power.thrust_coupled");
  try {
    const vehicles::RotorPowerModel check(s.power, weight);
  } catch (const std::invalid_argument& e) {
    Fail(*power_blame, e.what());
  }
}

/// [weather].
void ReadWeather(Reader& r, Scenario& s) {
  s.weather.wind_mps = r.Vector3("weather.wind_mps");
  s.weather.turbulence = world::TurbulenceFromName(r.String("weather.turbulence"));
  s.weather.gust_mps = r.Number("weather.gust_mps");
  s.weather.gust_interval_s = r.Number("weather.gust_interval_s");
  s.weather.gust_duration_s = r.Number("weather.gust_duration_s");
}

/// [events] and [content].
void ReadEvents(Reader& r, Scenario& s) {
  s.events.initial = r.Distribution(r.Require("events.initial"), "events.initial");
  const toml::node& transition = r.Require("events.transition");
  const toml::array* rows_from = transition.as_array();
  if (!rows_from || rows_from->size() != world::kRegionStateCount) {
    Fail(transition, "key 'events.transition' must be 3 rows (from default, smoke, fire) of 3 probabilities");
  }
  for (int from = 0; from < world::kRegionStateCount; ++from) {
    s.events.transition[from] = r.Distribution(*rows_from->get(from), "events.transition");
  }

  s.content.period_s = r.Number("content.period_s");
  const std::vector<double> frames = r.Numbers("content.frames");
  for (int k = 0; k < world::kRegionStateCount; ++k) {
    if (frames[k] != std::floor(frames[k])) Fail(r.Require("content.frames"), "key 'content.frames' must hold whole numbers");
    s.content.frames[k] = static_cast<int>(frames[k]);
  }
  s.content.bytes_per_frame = r.Number("content.bytes_per_frame");
}

/// [charging], [scheduler] and [battery].
void ReadCharging(Reader& r, Scenario& s) {
  const SimulationSpec& sim = s.simulation;
  s.charging.reserve_fraction = r.Number("charging.reserve_fraction");
  s.charging.approach_height_m = r.Number("charging.approach_height_m");
  s.charging.landing_speed_mps = r.Number("charging.landing_speed_mps");
  s.charging.return_margin_s = r.Number("charging.return_margin_s");
  s.charging.departure = scheduler::DepartureFromName(r.String("charging.departure"));

  s.scheduling.policy = r.String("scheduler.policy");
  if (IsPythonPolicy(s.scheduling.policy)) {
    if (const std::string problem = PythonPolicyFileProblem(s.scheduling.policy); !problem.empty()) {
      Fail(r.Require("scheduler.policy"), "key 'scheduler.policy' = '" + s.scheduling.policy + "': " + problem);
    }
  }
  s.scheduling.epsilon = r.OptionalNumber("scheduler.epsilon");
  s.scheduling.reward = scheduler::RewardFromName(r.String("scheduler.reward"));
  if (s.scheduling.policy == "exact" && !s.scheduling.epsilon) {
    Fail(r.Require("scheduler.policy"), "scheduler.policy 'exact' needs scheduler.epsilon (--epsilon E)");
  }
  s.scheduling.time_budget_s = r.Number("scheduler.time_budget_s");
  s.scheduling.flown_trips = r.String("scheduler.trip_model") == "flown";
  s.tower_record_period_s = r.Number("simulation.tower_record_period_s");

  const double epoch_ticks = s.plan.epoch_s * sim.physics_hz;
  if (std::abs(epoch_ticks - std::round(epoch_ticks)) > 1e-6) {
    Fail(r.Require("fleet.epoch_s"), "key 'fleet.epoch_s' = " + ShortestText(s.plan.epoch_s) +
                                         " must be a whole number of physics steps (1 / physics_hz)");
  }

  s.battery.model = vehicles::BatteryModelFromName(r.String("battery.model"));
  s.battery.capacity_mah = r.Number("battery.capacity_mah");
  s.battery.voltage_v = r.Number("battery.voltage_v");
  s.battery.avionics_w = r.Number("battery.avionics_w");
  s.battery.circuit.cells = static_cast<int>(r.Integer("battery.cells"));
  s.battery.circuit.r0_ohm = r.Number("battery.r0_ohm");
  s.battery.circuit.r1_ohm = r.Number("battery.r1_ohm");
  s.battery.circuit.c1_f = r.Number("battery.c1_f");
  s.battery.cutoff_v = r.Number("battery.cutoff_v");

  vehicles::ChargerSpec& charger = s.charging.charger;
  charger.profile = vehicles::ChargingProfileFromName(r.String("charging.profile"));
  charger.cc_current_a = r.Number("charging.cc_current_a");
  charger.cv_voltage_v = r.Number("charging.cv_voltage_v");
  charger.cutoff_current_a = r.Number("charging.cutoff_current_a");
  charger.half_power_offset_m = r.OptionalNumber("charging.half_power_offset_m");
  if (charger.profile == vehicles::ChargingProfile::kCccv && s.battery.model != vehicles::BatteryModel::kEcm) {
    Fail(r.Require("charging.profile"),
         "key 'charging.profile' = 'cccv' needs a battery with a voltage: set battery.model = 'ecm'");
  }
}

/// The UAVs a camera's `uavs` names: "all" (none listed) or ids of the fleet, each once.
std::vector<int> ReadSensorUavs(const toml::node& node, int fleet) {
  const std::string allowed = "allowed: \"all\", or an array of UAV ids 0 to " + std::to_string(fleet - 1);
  if (node.is_string()) {
    if (node.as_string()->get() != "all") Fail(node, "key 'sensors.uavs' = '" + node.as_string()->get() + "'; " + allowed);
    return {};
  }
  const toml::array* ids = node.as_array();
  if (!ids || ids->empty()) Fail(node, "key 'sensors.uavs' must be \"all\" or a non-empty array; " + allowed);
  std::vector<int> uavs;
  for (const toml::node& id : *ids) {
    const std::optional<std::int64_t> v = id.value_exact<std::int64_t>();
    if (!v || *v < 0 || *v >= fleet) {
      std::ostringstream text;
      WriteValue(text, id);
      Fail(id, "key 'sensors.uavs' holds " + text.str() + ", not a UAV of the fleet; " + allowed);
    }
    if (std::find(uavs.begin(), uavs.end(), *v) != uavs.end()) Fail(id, "key 'sensors.uavs' holds UAV " + std::to_string(*v) + " twice");
    uavs.push_back(static_cast<int>(*v));
  }
  return uavs;
}

/// One [[sensors]] entry, `wrapper` holding it as its "sensors" table.
sensors::Camera ReadCamera(const toml::table& wrapper, int fleet) {
  Reader r(wrapper);
  sensors::Camera c;
  c.name = r.String("sensors.name");
  if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                            std::string::npos) {
    Fail(r.Require("sensors.name"),
         "key 'sensors.name' = '" + c.name + "' is not allowed; allowed: letters, digits, '_', '-'");
  }
  c.uavs = ReadSensorUavs(r.Require("sensors.uavs"), fleet);
  // deg * pi / 180 gives -pi/2 exactly for -90 and CameraSpec's own 84 deg for 84.
  c.pitch_rad = r.Number("sensors.pitch_deg") * std::numbers::pi / 180;
  c.yaw_rad = r.Number("sensors.yaw_deg") * std::numbers::pi / 180;
  c.vertical_fov_rad = r.Number("sensors.fov_deg") * std::numbers::pi / 180;
  c.width = static_cast<int>(r.Integer("sensors.width"));
  c.height = static_cast<int>(r.Integer("sensors.height"));
  c.channels.clear();
  for (const std::string& name : r.Strings("sensors.outputs")) c.channels.push_back(*sensors::ChannelFromName(name));
  if (!c.Records(sensors::Channel::kRgb)) {
    Fail(r.Require("sensors.outputs"), "key 'sensors.outputs' of camera '" + c.name +
                                           "' must hold \"rgb\": the towers train on it and the dataset's files are it");
  }
  return c;
}

/// [[sensors]]: a list of cameras, each entry's missing keys filled from the schema's defaults
/// (the entry is left holding them all, so that the resolved scenario lists every key of every
/// camera); names unique.
void ReadSensors(toml::table& root, Scenario& s) {
  toml::node& node = *root.get("sensors");  // the base lists the paper's camera
  toml::array* list = node.as_array();
  if (list && list->empty()) Fail(node, "key 'sensors' lists no camera; allowed: one [[sensors]] table or more");
  if (!list || !list->is_array_of_tables()) {
    Fail(node, "key 'sensors' must be a list of tables ([[sensors]]), not " + TypeName(node));
  }
  const ScenarioTable& table = *std::find_if(ScenarioSchema().begin(), ScenarioSchema().end(),
                                             [](const ScenarioTable& t) { return t.name == "sensors"; });
  std::string defaults;
  for (const ScenarioKey& key : table.keys) {
    defaults += std::string(key.name.substr(table.name.size() + 1)) + " = " + std::string(key.default_toml) + "\n";
  }
  for (toml::node& element : *list) {
    // Nodes are moved, never copied, so that they keep their place in the file for messages.
    const toml::source_region header = element.source();
    toml::table entry = ParseToml(defaults, std::string(kBaseName));
    Merge(entry, std::move(*element.as_table()), "sensors.");
    toml::table wrapper;
    wrapper.insert("sensors", std::move(entry));
    sensors::Camera camera = ReadCamera(wrapper, s.uav_count());
    *element.as_table() = std::move(*wrapper.get("sensors")->as_table());
    for (const sensors::Camera& other : s.sensors) {
      if (other.name == camera.name) {
        throw ScenarioError(Where(header) + "two cameras are named '" + camera.name +
                            "'; each [[sensors]] needs a name of its own");
      }
    }
    s.sensors.push_back(std::move(camera));
  }
}

Scenario Build(toml::table& root) {
  Reader r(root);
  Scenario s;
  ReadSimulation(r, s);
  ReadFleet(r, root, s);
  ReadTowers(r, root, s);
  ReadVehicle(r, s);
  ReadWeather(r, s);
  ReadEvents(r, s);
  ReadCharging(r, s);
  ReadSensors(root, s);
  r.RejectUnknown();

  std::ostringstream resolved;
  resolved << "# Resolved scenario written by uavsim: `uavsim run <this file>` repeats the run.\n";
  WriteTable(resolved, root, "");
  s.resolved_toml = resolved.str();
  return s;
}

Scenario Load(std::optional<std::pair<std::string, std::string>> file,
              const std::vector<ScenarioOverride>& overrides) {
  toml::table root = ParseToml(PaperScenarioToml(), std::string(kBaseName));
  if (file) Merge(root, ParseToml(file->first, file->second), "");
  for (const ScenarioOverride& o : overrides) ApplyOverride(root, o);
  return Build(root);
}

}  // namespace

ScenarioOverride ParseOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set " + text + ": expected key=value, for example fleet.altitude_m=120");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Scenario LoadPaperScenario(const std::vector<ScenarioOverride>& overrides) {
  return Load(std::nullopt, overrides);
}

std::vector<std::string> BuiltinScenarioNames() { return {"paper", "city", "realistic"}; }

Scenario LoadBuiltinScenario(const std::string& name, const std::vector<ScenarioOverride>& overrides) {
  if (name == "paper") return LoadPaperScenario(overrides);
  if (name == "city") return Load(std::make_pair(std::string(assets::CityScenarioToml()), "city.toml (built-in)"), overrides);
  if (name == "realistic") {
    return Load(std::make_pair(std::string(assets::RealisticScenarioToml()), "realistic.toml (built-in)"), overrides);
  }
  std::string names;
  for (const std::string& n : BuiltinScenarioNames()) names += (names.empty() ? "" : ", ") + n;
  throw ScenarioError("no built-in scenario '" + name + "'; built-in: " + names);
}

Scenario LoadScenarioArgument(const std::string& arg, const std::vector<ScenarioOverride>& overrides) {
  if (arg.empty()) return LoadPaperScenario(overrides);
  const auto names = BuiltinScenarioNames();
  if (std::find(names.begin(), names.end(), arg) != names.end() && !std::filesystem::exists(arg)) {
    return LoadBuiltinScenario(arg, overrides);
  }
  return LoadScenarioFile(arg, overrides);
}

Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<ScenarioOverride>& overrides) {
  return Load(std::make_pair(text, source_name), overrides);
}

Scenario LoadScenarioFile(const std::filesystem::path& path,
                          const std::vector<ScenarioOverride>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path.string() + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadScenarioText(text.str(), path.string(), overrides);
}

}  // namespace uavsim::engine
