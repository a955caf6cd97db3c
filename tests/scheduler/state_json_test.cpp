// The state and decision JSON of docs/scheduler.md section 1.1: strict reading with the field path
// in every error, and exact round trips.
#include "uavsim/scheduler/state_json.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "scheduler_fixtures.h"

namespace uavsim::scheduler {
namespace {

// The example of docs/scheduler.md section 1.1, without the two optional arrays.
const char* const kDesignExample =
    R"({"epoch_s": 600, "cruise_speed_mps": 20, "reserve_fraction": 0.05,
   "power": {"hover_w": 128.92, "cruise_w": 168.56},
   "towers": [{"id": 0, "panel_xyz": [312.5, 312.5, 30.1], "panels": 1, "data_frames": 120,
               "tx_power_w": 150, "eta_t": 0.9}],
   "uavs": [{"id": 0, "xyz": [125, 1075, 100], "next_waypoint_xyz": [625, 1075, 100],
             "energy_j": 300000, "capacity_j": 367697, "eta_u": 0.9, "buffer_frames": 40,
             "alive": true}]})";

// The example with `from` replaced by `to` (which must occur once).
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = kDesignExample;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    StateFromJson(text);
  } catch (const StateError& e) {
    return e.what();
  }
  return "";
}

TEST(StateFromJson, ReadsTheDesignExample) {
  const State s = StateFromJson(kDesignExample);
  EXPECT_EQ(s.epoch_s, 600.0);
  EXPECT_EQ(s.power.cruise_w, 168.56);
  ASSERT_EQ(s.towers.size(), 1u);
  EXPECT_EQ(s.towers[0].panel_xyz, Eigen::Vector3d(312.5, 312.5, 30.1));
  EXPECT_EQ(s.towers[0].data_frames, 120.0);
  ASSERT_EQ(s.uavs.size(), 1u);
  EXPECT_EQ(s.uavs[0].energy_j, 300'000.0);
  EXPECT_TRUE(s.uavs[0].alive);
  EXPECT_TRUE(s.uavs[0].later_waypoints_xyz.empty());
  EXPECT_EQ(s.departure, Departure::kInTime);  // the default when the field is absent
}

TEST(StateFromJson, DepartureIsReadWrittenWhenNotTheDefaultAndChecked) {
  const State s = StateFromJson(Edited(R"("reserve_fraction": 0.05,)", R"("reserve_fraction": 0.05, "departure": "when_full",)"));
  EXPECT_EQ(s.departure, Departure::kWhenFull);
  EXPECT_NE(StateToJson(s).find(R"("departure": "when_full")"), std::string::npos) << StateToJson(s);
  EXPECT_EQ(StateFromJson(StateToJson(s)).departure, Departure::kWhenFull);
  const std::string error = ErrorOf(Edited(R"("reserve_fraction": 0.05,)", R"("reserve_fraction": 0.05, "departure": "later",)"));
  EXPECT_NE(error.find("departure = \"later\""), std::string::npos) << error;
  EXPECT_NE(error.find("in_time"), std::string::npos) << error;
}

TEST(StateFromJson, MalformedJsonGivesTheParserPosition) {
  const std::string message = ErrorOf("{\"epoch_s\": 600,\n \"power\": }");
  EXPECT_NE(message.find("state JSON: "), std::string::npos) << message;
  EXPECT_NE(message.find("line 2, column 11"), std::string::npos) << message;
  EXPECT_NE(ErrorOf(Edited("600", "1e400")).find("number overflow"), std::string::npos);
}

TEST(StateFromJson, InconsistentValuesNameTheField) {
  EXPECT_EQ(ErrorOf(Edited("\"energy_j\": 300000", "\"energy_j\": -5")),
            "uavs[0].energy_j = -5: must be in [0, capacity_j = 367697]");
  EXPECT_EQ(ErrorOf(Edited("\"energy_j\": 300000", "\"energy_j\": 400000")),
            "uavs[0].energy_j = 400000: must be in [0, capacity_j = 367697]");
  EXPECT_EQ(ErrorOf(Edited("\"towers\": [{\"id\": 0", "\"towers\": [{\"id\": -3")),
            "towers[0].id = -3: must be a non-negative integer");
  EXPECT_EQ(ErrorOf(Edited("\"panels\": 1", "\"panels\": 0")),
            "towers[0].panels = 0: must be >= 1");
}

TEST(StateFromJson, StructureErrorsNameTheField) {
  EXPECT_EQ(ErrorOf(Edited(",\n             \"alive\": true", "")),
            "uavs[0]: missing field \"alive\"");
  EXPECT_EQ(ErrorOf(Edited("\"buffer_frames\"", "\"bufer_frames\"")),
            "uavs[0].bufer_frames: unknown field; allowed: id, xyz, next_waypoint_xyz, energy_j, "
            "capacity_j, eta_u, buffer_frames, alive, later_waypoints_xyz, "
            "expected_frames_per_epoch");
  EXPECT_EQ(ErrorOf(Edited("\"panels\": 1", "\"panels\": 1.5")),
            "towers[0].panels: expected an integer, got 1.5");
  EXPECT_EQ(ErrorOf(Edited("true", "\"yes\"")),
            "uavs[0].alive: expected true or false, got string");
  EXPECT_EQ(ErrorOf(Edited("[125, 1075, 100]", "[125, 1075]")),
            "uavs[0].xyz: expected an array [x, y, z], got array");
  EXPECT_EQ(ErrorOf(Edited("\"eta_t\": 0.9", "\"eta_t\": 0.9, \"eta_t\": 0.8")),
            "towers[0].eta_t: duplicate key");
  EXPECT_EQ(ErrorOf("[1, 2]"), "state: expected an object, got array");
  EXPECT_EQ(ErrorOf(Edited("\"panels\": 1", "\"panels\": 99999999999")),
            "towers[0].panels = 99999999999: out of the integer range");
}

// Field-by-field equality, exact: the JSON must carry every bit.
void ExpectSame(const State& a, const State& b) {
  EXPECT_EQ(a.epoch_s, b.epoch_s);
  EXPECT_EQ(a.cruise_speed_mps, b.cruise_speed_mps);
  EXPECT_EQ(a.reserve_fraction, b.reserve_fraction);
  EXPECT_EQ(a.departure, b.departure);
  EXPECT_EQ(a.power.hover_w, b.power.hover_w);
  EXPECT_EQ(a.power.cruise_w, b.power.cruise_w);
  EXPECT_EQ(a.power.wind_xy_mps, b.power.wind_xy_mps);
  EXPECT_EQ(a.power.by_airspeed_w, b.power.by_airspeed_w);
  EXPECT_EQ(a.power.max_airspeed_mps, b.power.max_airspeed_mps);
  EXPECT_EQ(a.trip_overhead_s, b.trip_overhead_s);
  EXPECT_EQ(a.charge_limit_w, b.charge_limit_w);
  ASSERT_EQ(a.towers.size(), b.towers.size());
  for (std::size_t i = 0; i < a.towers.size(); ++i) {
    EXPECT_EQ(a.towers[i].id, b.towers[i].id);
    EXPECT_EQ(a.towers[i].panel_xyz, b.towers[i].panel_xyz);
    EXPECT_EQ(a.towers[i].panels, b.towers[i].panels);
    EXPECT_EQ(a.towers[i].data_frames, b.towers[i].data_frames);
    EXPECT_EQ(a.towers[i].tx_power_w, b.towers[i].tx_power_w);
    EXPECT_EQ(a.towers[i].eta_t, b.towers[i].eta_t);
  }
  ASSERT_EQ(a.uavs.size(), b.uavs.size());
  for (std::size_t j = 0; j < a.uavs.size(); ++j) {
    const UavSnapshot& u = a.uavs[j];
    const UavSnapshot& v = b.uavs[j];
    EXPECT_EQ(u.id, v.id);
    EXPECT_EQ(u.xyz, v.xyz);
    EXPECT_EQ(u.next_waypoint_xyz, v.next_waypoint_xyz);
    EXPECT_EQ(u.energy_j, v.energy_j);
    EXPECT_EQ(u.capacity_j, v.capacity_j);
    EXPECT_EQ(u.eta_u, v.eta_u);
    EXPECT_EQ(u.buffer_frames, v.buffer_frames);
    EXPECT_EQ(u.alive, v.alive);
    EXPECT_EQ(u.later_waypoints_xyz, v.later_waypoints_xyz);
    EXPECT_EQ(u.expected_frames_per_epoch, v.expected_frames_per_epoch);
  }
}

TEST(StateToJson, RoundTripsExactly) {
  std::mt19937_64 rng(42);
  for (int k = 0; k < 20; ++k) {
    const State s = testing::RandomSmallState(rng, 6, 4);  // random doubles, dead UAVs
    ExpectSame(StateFromJson(StateToJson(s)), s);
  }
  const State paper = testing::PaperEpochOneState(3);  // with the optional arrays
  ExpectSame(StateFromJson(StateToJson(paper)), paper);
  // The wind, the flown trip's overhead and the charge limit (docs/scheduler.md section 3).
  State flown = paper;
  flown.power.wind_xy_mps = {4.0, 2.0 / 3.0};
  flown.power.by_airspeed_w = {128.92, 127.1, 125.0 / 3.0};
  flown.power.max_airspeed_mps = 32.47;
  flown.trip_overhead_s = 31.4;
  flown.charge_limit_w = {88.1, 90.0, 0.1 / 3.0};
  ExpectSame(StateFromJson(StateToJson(flown)), flown);
  // A wind without the curve it needs is refused.
  flown.power.by_airspeed_w.clear();
  EXPECT_THROW(StateToJson(flown), StateError);
}

TEST(StateToJson, WritesTheDesignFieldsInOrder) {
  // Every key of the example, each found after the one before it (docs/scheduler.md section 1.1).
  const std::string text = StateToJson(StateFromJson(kDesignExample));
  std::istringstream keys(
      "epoch_s cruise_speed_mps reserve_fraction power hover_w cruise_w towers id panel_xyz panels "
      "data_frames tx_power_w eta_t uavs id xyz next_waypoint_xyz energy_j capacity_j eta_u "
      "buffer_frames alive");
  std::size_t at = 0;
  for (std::string key; keys >> key;) {
    const std::size_t found = text.find("\"" + key + "\":", at);
    ASSERT_NE(found, std::string::npos) << key << " after offset " << at << " in\n" << text;
    at = found + 1;
  }
  EXPECT_EQ(text.find("later_waypoints_xyz"), std::string::npos);  // empty: left out
  EXPECT_EQ(text.find("expected_frames_per_epoch"), std::string::npos);
}

TEST(DecisionToJson, TheDesignAnswerFormat) {
  Decision d;
  d.matching = {{0, 0}, {3, 2}};
  d.reward = 0.75;
  d.r_data = 0.5;
  d.r_power = 1.0;
  d.solver = "anytime";
  d.upper_bound = 1.0;
  d.gap = 0.25;
  d.nodes = 1234;
  EXPECT_EQ(DecisionToJson(d),
            R"({"matching":[{"uav":0,"tower":0},{"uav":3,"tower":2}],"reward":0.75,)"
            R"("r_data":0.5,"r_power":1.0,"solver":"anytime","upper_bound":1.0,"gap":0.25,)"
            R"("nodes":1234})");
}

TEST(DecisionToJson, NothingProvenIsNull) {
  Decision d;
  d.solver = "rule";
  EXPECT_EQ(DecisionToJson(d),
            R"({"matching":[],"reward":0.0,"r_data":0.0,"r_power":0.0,"solver":"rule",)"
            R"("upper_bound":null,"gap":null,"nodes":0})");
}

}  // namespace
}  // namespace uavsim::scheduler
