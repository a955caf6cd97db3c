#include "uavsim/scheduler/state_json.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "field_error.h"

namespace uavsim::scheduler {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// "a" + "b" -> "a.b"; the root's fields have no prefix.
std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string Join(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// Parses `text`, rejecting a key repeated within one object (nlohmann keeps the last silently).
// The callback tracks the path of the object being read, for the message.
Json ParseStrict(const std::string& text) {
  struct Frame {
    std::string path;
    bool array = false;
    std::size_t index = 0;  // arrays: elements read so far
    std::string key;        // objects: the key being read
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  const auto child_path = [&]() -> std::string {
    if (stack.empty()) return "";
    const Frame& parent = stack.back();
    return parent.array ? Join(parent.path, parent.index) : Join(parent.path, parent.key);
  };
  const auto element_done = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  const Json::parser_callback_t track = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        stack.push_back({child_path(), event == Json::parse_event_t::array_start, 0, "", {}});
        break;
      case Json::parse_event_t::key: {
        Frame& object = stack.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second) {
          throw StateError(Join(object.path, object.key) + ": duplicate key");
        }
        break;
      }
      case Json::parse_event_t::value:
        element_done();
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        stack.pop_back();
        element_done();
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, track);
  } catch (const Json::exception& e) {
    // parse_error carries "line L, column C"; out_of_range (a number too large) its text.
    throw StateError(std::string("state JSON: ") + e.what());
  }
}

[[noreturn]] void ThrowType(const std::string& path, const std::string& expected, const Json& got) {
  const std::string what = got.is_number() ? got.dump() : got.type_name();
  throw StateError(path + ": expected " + expected + ", got " + what);
}

// Checks that `object` (at `path`) is an object with all of `required` and nothing outside
// `required` and `optional`.
void ExpectFields(const Json& object, const std::string& path,
                  std::initializer_list<const char*> required,
                  std::initializer_list<const char*> optional = {}) {
  if (!object.is_object()) ThrowType(path.empty() ? "state" : path, "an object", object);
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const char* name : required) known = known || key == name;
    for (const char* name : optional) known = known || key == name;
    if (!known) {
      std::string allowed;
      for (const char* name : required)
        allowed += (allowed.empty() ? "" : ", ") + std::string(name);
      for (const char* name : optional) allowed += ", " + std::string(name);
      throw StateError(Join(path, key) + ": unknown field; allowed: " + allowed);
    }
  }
  for (const char* name : required) {
    if (!object.contains(name)) {
      throw StateError((path.empty() ? "state" : path) + ": missing field \"" + name + "\"");
    }
  }
}

double ReadNumber(const Json& value, const std::string& path) {
  if (!value.is_number()) ThrowType(path, "a number", value);
  return value.get<double>();
}

int ReadInteger(const Json& value, const std::string& path) {
  if (!value.is_number_integer()) ThrowType(path, "an integer", value);
  // Unsigned JSON integers are those above INT64_MAX or plain non-negative ones: compare in the
  // type the value is stored in.
  const bool in_range = value.is_number_unsigned()
                            ? value.get<std::uint64_t>() <=
                                  static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                            : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                  value.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!in_range) ThrowFieldError(path, value.dump(), "out of the integer range");
  return value.get<int>();
}

bool ReadBool(const Json& value, const std::string& path) {
  if (!value.is_boolean()) ThrowType(path, "true or false", value);
  return value.get<bool>();
}

const Json& ReadArray(const Json& value, const std::string& path) {
  if (!value.is_array()) ThrowType(path, "an array", value);
  return value;
}

Eigen::Vector3d ReadPoint(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 3) ThrowType(path, "an array [x, y, z]", value);
  return {ReadNumber(value[0], Join(path, 0)), ReadNumber(value[1], Join(path, 1)),
          ReadNumber(value[2], Join(path, 2))};
}

TowerSnapshot ReadTower(const Json& json, const std::string& path) {
  ExpectFields(json, path, {"id", "panel_xyz", "panels", "data_frames", "tx_power_w", "eta_t"});
  TowerSnapshot t;
  t.id = ReadInteger(json["id"], Join(path, "id"));
  t.panel_xyz = ReadPoint(json["panel_xyz"], Join(path, "panel_xyz"));
  t.panels = ReadInteger(json["panels"], Join(path, "panels"));
  t.data_frames = ReadNumber(json["data_frames"], Join(path, "data_frames"));
  t.tx_power_w = ReadNumber(json["tx_power_w"], Join(path, "tx_power_w"));
  t.eta_t = ReadNumber(json["eta_t"], Join(path, "eta_t"));
  return t;
}

UavSnapshot ReadUav(const Json& json, const std::string& path) {
  ExpectFields(json, path,
               {"id", "xyz", "next_waypoint_xyz", "energy_j", "capacity_j", "eta_u",
                "buffer_frames", "alive"},
               {"later_waypoints_xyz", "expected_frames_per_epoch"});
  UavSnapshot u;
  u.id = ReadInteger(json["id"], Join(path, "id"));
  u.xyz = ReadPoint(json["xyz"], Join(path, "xyz"));
  u.next_waypoint_xyz = ReadPoint(json["next_waypoint_xyz"], Join(path, "next_waypoint_xyz"));
  u.energy_j = ReadNumber(json["energy_j"], Join(path, "energy_j"));
  u.capacity_j = ReadNumber(json["capacity_j"], Join(path, "capacity_j"));
  u.eta_u = ReadNumber(json["eta_u"], Join(path, "eta_u"));
  u.buffer_frames = ReadNumber(json["buffer_frames"], Join(path, "buffer_frames"));
  u.alive = ReadBool(json["alive"], Join(path, "alive"));
  if (json.contains("later_waypoints_xyz")) {
    const std::string later = Join(path, "later_waypoints_xyz");
    const Json& points = ReadArray(json["later_waypoints_xyz"], later);
    for (std::size_t k = 0; k < points.size(); ++k) {
      u.later_waypoints_xyz.push_back(ReadPoint(points[k], Join(later, k)));
    }
  }
  if (json.contains("expected_frames_per_epoch")) {
    const std::string frames = Join(path, "expected_frames_per_epoch");
    const Json& values = ReadArray(json["expected_frames_per_epoch"], frames);
    for (std::size_t k = 0; k < values.size(); ++k) {
      u.expected_frames_per_epoch.push_back(ReadNumber(values[k], Join(frames, k)));
    }
  }
  return u;
}

Departure ReadDeparture(const Json& value) {
  if (!value.is_string()) throw StateError("departure = " + value.dump() + ": must be one of " + AllowedText(DepartureNames()));
  return DepartureFromName(value.get<std::string>());
}

OrderedJson PointJson(const Eigen::Vector3d& xyz) {
  return {xyz.x(), xyz.y(), xyz.z()};
}

}  // namespace

State StateFromJson(const std::string& text) {
  const Json root = ParseStrict(text);
  ExpectFields(root, "",
               {"epoch_s", "cruise_speed_mps", "reserve_fraction", "power", "towers", "uavs"},
               {"departure", "trip_overhead_s", "charge_limit_w"});
  State state;
  state.epoch_s = ReadNumber(root["epoch_s"], "epoch_s");
  state.cruise_speed_mps = ReadNumber(root["cruise_speed_mps"], "cruise_speed_mps");
  state.reserve_fraction = ReadNumber(root["reserve_fraction"], "reserve_fraction");
  if (root.contains("departure")) state.departure = ReadDeparture(root["departure"]);
  if (root.contains("trip_overhead_s")) state.trip_overhead_s = ReadNumber(root["trip_overhead_s"], "trip_overhead_s");
  if (root.contains("charge_limit_w")) {
    const Json& curve = ReadArray(root["charge_limit_w"], "charge_limit_w");
    for (std::size_t k = 0; k < curve.size(); ++k) state.charge_limit_w.push_back(ReadNumber(curve[k], Join("charge_limit_w", k)));
  }
  const Json& power = root["power"];
  ExpectFields(power, "power", {"hover_w", "cruise_w"}, {"wind_xy_mps", "by_airspeed_w", "max_airspeed_mps"});
  state.power.hover_w = ReadNumber(power["hover_w"], "power.hover_w");
  state.power.cruise_w = ReadNumber(power["cruise_w"], "power.cruise_w");
  if (power.contains("wind_xy_mps")) {
    const Json& wind = power["wind_xy_mps"];
    if (!wind.is_array() || wind.size() != 2) ThrowType("power.wind_xy_mps", "an array [x, y]", wind);
    state.power.wind_xy_mps = {ReadNumber(wind[0], "power.wind_xy_mps[0]"), ReadNumber(wind[1], "power.wind_xy_mps[1]")};
  }
  if (power.contains("by_airspeed_w")) {
    const Json& curve = ReadArray(power["by_airspeed_w"], "power.by_airspeed_w");
    for (std::size_t k = 0; k < curve.size(); ++k) {
      state.power.by_airspeed_w.push_back(ReadNumber(curve[k], Join("power.by_airspeed_w", k)));
    }
  }
  if (power.contains("max_airspeed_mps")) {
    state.power.max_airspeed_mps = ReadNumber(power["max_airspeed_mps"], "power.max_airspeed_mps");
  }
  const Json& towers = ReadArray(root["towers"], "towers");
  for (std::size_t i = 0; i < towers.size(); ++i) {
    state.towers.push_back(ReadTower(towers[i], Join("towers", i)));
  }
  const Json& uavs = ReadArray(root["uavs"], "uavs");
  for (std::size_t j = 0; j < uavs.size(); ++j) {
    state.uavs.push_back(ReadUav(uavs[j], Join("uavs", j)));
  }
  ValidateState(state);
  return state;
}

std::string StateToJson(const State& state, int indent) {
  ValidateState(state);  // what is written must read back
  OrderedJson root;
  root["epoch_s"] = state.epoch_s;
  root["cruise_speed_mps"] = state.cruise_speed_mps;
  root["reserve_fraction"] = state.reserve_fraction;
  if (state.departure != Departure::kInTime) root["departure"] = DepartureName(state.departure);
  if (state.trip_overhead_s != 0.0) root["trip_overhead_s"] = state.trip_overhead_s;
  if (!state.charge_limit_w.empty()) root["charge_limit_w"] = state.charge_limit_w;
  root["power"] = {{"hover_w", state.power.hover_w}, {"cruise_w", state.power.cruise_w}};
  if (!state.power.still_air()) {
    root["power"]["wind_xy_mps"] = {state.power.wind_xy_mps.x(), state.power.wind_xy_mps.y()};
    root["power"]["by_airspeed_w"] = state.power.by_airspeed_w;
    root["power"]["max_airspeed_mps"] = state.power.max_airspeed_mps;
  }
  root["towers"] = OrderedJson::array();
  for (const TowerSnapshot& t : state.towers) {
    OrderedJson tower;
    tower["id"] = t.id;
    tower["panel_xyz"] = PointJson(t.panel_xyz);
    tower["panels"] = t.panels;
    tower["data_frames"] = t.data_frames;
    tower["tx_power_w"] = t.tx_power_w;
    tower["eta_t"] = t.eta_t;
    root["towers"].push_back(tower);
  }
  root["uavs"] = OrderedJson::array();
  for (const UavSnapshot& u : state.uavs) {
    OrderedJson uav;
    uav["id"] = u.id;
    uav["xyz"] = PointJson(u.xyz);
    uav["next_waypoint_xyz"] = PointJson(u.next_waypoint_xyz);
    uav["energy_j"] = u.energy_j;
    uav["capacity_j"] = u.capacity_j;
    uav["eta_u"] = u.eta_u;
    uav["buffer_frames"] = u.buffer_frames;
    uav["alive"] = u.alive;
    if (!u.later_waypoints_xyz.empty()) {
      OrderedJson& later = uav["later_waypoints_xyz"] = OrderedJson::array();
      for (const Eigen::Vector3d& xyz : u.later_waypoints_xyz) later.push_back(PointJson(xyz));
    }
    if (!u.expected_frames_per_epoch.empty()) {
      uav["expected_frames_per_epoch"] = u.expected_frames_per_epoch;
    }
    root["uavs"].push_back(uav);
  }
  return root.dump(indent) + "\n";
}

namespace {

OrderedJson DecisionJson(const Decision& decision) {
  OrderedJson root;
  root["matching"] = OrderedJson::array();
  for (const Assignment& a : decision.matching) {
    OrderedJson entry;
    entry["uav"] = a.uav;
    entry["tower"] = a.tower;
    root["matching"].push_back(entry);
  }
  root["reward"] = decision.reward;
  root["r_data"] = decision.r_data;
  root["r_power"] = decision.r_power;
  root["solver"] = decision.solver;
  // JSON has no NaN: nothing proven is null.
  const auto number_or_null = [](double value) {
    return std::isnan(value) ? OrderedJson(nullptr) : OrderedJson(value);
  };
  root["upper_bound"] = number_or_null(decision.upper_bound);
  root["gap"] = number_or_null(decision.gap);
  root["nodes"] = decision.nodes;
  return root;
}

}  // namespace

std::string DecisionToJson(const Decision& decision) {
  return DecisionJson(decision).dump();
}

std::string DecisionToJson(const Decision& decision, double wall_s) {
  OrderedJson root = DecisionJson(decision);
  root["wall_s"] = wall_s;
  return root.dump();
}

}  // namespace uavsim::scheduler
