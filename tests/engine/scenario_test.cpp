// The strict scenario loader: the embedded paper scenario, scenario text laid over it, `--set`
// overrides, and the messages for each kind of bad input (file, line, key, type, allowed range).
#include "uavsim/engine/scenario.h"

#include <cstddef>
#include <functional>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/scenario_errors.h"

namespace uavsim::engine {
namespace {

using testing::ErrorOf;
using testing::ExpectMentions;

std::string TextError(const std::string& text, const std::string& source,
                      const std::vector<ScenarioOverride>& overrides = {}) {
  return ErrorOf([&] { LoadScenarioText(text, source, overrides); });
}

std::string SetError(const std::string& set) {
  return ErrorOf([&] { LoadPaperScenario({ParseOverride(set)}); });
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// ---------------------------------------------------------------------------------------------
// The paper scenario.

TEST(PaperScenario, HasThePapersFleetTowersAndTiming) {
  const Scenario s = LoadPaperScenario();
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.uav_count(), 10);
  EXPECT_EQ(s.plan.epochs(), 10);
  // Every coordinate is a multiple of 1/8 m, exact in binary: compared exactly.
  const double quincunx[5][2] = {
      {312.5, 312.5}, {937.5, 312.5}, {625.0, 625.0}, {312.5, 937.5}, {937.5, 937.5}};
  ASSERT_EQ(s.towers.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE("tower " + std::to_string(i));
    EXPECT_EQ(s.towers[i].id, i);
    EXPECT_EQ(s.towers[i].base_xy_m.x(), quincunx[i][0]);
    EXPECT_EQ(s.towers[i].base_xy_m.y(), quincunx[i][1]);
  }
  EXPECT_EQ(s.plan.epoch_s, 600.0);
  EXPECT_EQ(s.plan.duration_s(), 6000.0);
  EXPECT_EQ(s.cruise_speed_mps, 20.0);
  EXPECT_EQ(s.controller.max_speed_mps, 20.0);  // the controller is capped at the cruise speed
  EXPECT_EQ(s.map.size_m, 1250.0);
  EXPECT_EQ(s.map.regions_per_side, 10);
  EXPECT_EQ(s.simulation.physics_hz, 240);
  EXPECT_EQ(s.simulation.control_hz, 48);
  EXPECT_EQ(s.simulation.telemetry_hz, 1);
  EXPECT_EQ(s.airframe.mass_kg, 1.375);
  EXPECT_EQ(s.power.preset, "default");
  EXPECT_FALSE(s.thrust_coupled_power);
}

TEST(PaperScenario, BatteryHolds5870MahAt17Point4Volts) {
  const Scenario s = LoadPaperScenario();
  EXPECT_EQ(s.battery.capacity_mah, 5870.0);
  EXPECT_EQ(s.battery.voltage_v, 17.4);
  // 1 J: the header comment quotes 367,697 J, rounded from 367,696.8 J.
  EXPECT_NEAR(s.battery.capacity_j(), 367697.0, 1.0);
  // 1e-6 J: the same product in another order differs only by rounding (~1e-10 J).
  EXPECT_NEAR(s.battery.capacity_j(), 5870.0 * 3.6 * 17.4, 1e-6);
}

TEST(PaperScenario, WaypointsAreThePrintedTable) {
  const Scenario s = LoadPaperScenario();
  ASSERT_EQ(s.plan.waypoints_xy.size(), 10u);
  for (const auto& row : s.plan.waypoints_xy) ASSERT_EQ(row.size(), 10u);
  // Integers in the table: exact comparisons.
  EXPECT_EQ(s.plan.waypoints_xy[0][0].x(), 125.0);
  EXPECT_EQ(s.plan.waypoints_xy[0][0].y(), 1075.0);
  // Row 4 (40 min), UAV 1 of the paper: x = 120 as printed (not the 125 grid of its neighbours).
  EXPECT_EQ(s.plan.waypoints_xy[3][0].x(), 120.0);
  EXPECT_EQ(s.plan.waypoints_xy[3][0].y(), 650.0);
  EXPECT_EQ(s.plan.waypoints_xy[9][9].x(), 200.0);
  EXPECT_EQ(s.plan.waypoints_xy[9][9].y(), 300.0);
}

TEST(PaperScenario, AltitudeLayersAreDistinctAndAverage100m) {
  const Scenario s = LoadPaperScenario();
  ASSERT_EQ(s.plan.altitude_m.size(), 10u);
  const std::set<double> layers(s.plan.altitude_m.begin(), s.plan.altitude_m.end());
  EXPECT_EQ(layers.size(), 10u);
  // 1e-9 m: ten sums of exactly representable layer heights, only rounding to absorb.
  EXPECT_NEAR(Mean(s.plan.altitude_m), 100.0, 1e-9);
  // h_j = h + (j - (M - 1) / 2) s with s = 2 m: ids 0..9 at 91, 93, ..., 109 m (docs/model.md,
  // waypoints and epochs), exact in binary.
  for (int j = 0; j < 10; ++j) EXPECT_EQ(s.plan.altitude_m[j], 91.0 + 2.0 * j) << "UAV " << j;
}

// ---------------------------------------------------------------------------------------------
// Bad scenario text: file, line and key in every message.

TEST(ScenarioErrors, UnknownKeyNamesSourceLineAndFullKey) {
  const std::string message = TextError(
      "[fleet]\n"
      "cruise_speed_mps = 20.0\n"
      "cruise_sped_mps = 30.0\n",
      "my.toml");
  ExpectMentions(message, {"my.toml:3:", "unknown key", "'fleet.cruise_sped_mps'"});
  // The message also lists what is allowed there.
  ExpectMentions(message, {"cruise_speed_mps", "altitude_m"});
}

TEST(ScenarioErrors, UnknownTableNamesSourceLineAndTable) {
  const std::string message = TextError(
      "[fleet]\n"
      "altitude_m = 90.0\n"
      "\n"
      "[climate]\n"
      "wind_mps = 3.0\n",
      "my.toml");
  ExpectMentions(message, {"my.toml:4:", "unknown key", "'climate'", "fleet", "simulation"});
}

TEST(ScenarioErrors, UnknownNestedTableIsRejected) {
  const std::string message = TextError("[fleet.extra]\nx = 1\n", "nested.toml");
  ExpectMentions(message, {"nested.toml:1:", "unknown key", "'fleet.extra'"});
}

TEST(ScenarioErrors, StringWhereANumberIsExpected) {
  const std::string message = TextError("[fleet]\ncruise_speed_mps = \"fast\"\n", "type.toml");
  ExpectMentions(message, {"type.toml:2:", "'fleet.cruise_speed_mps'", "a number", "a string"});
}

TEST(ScenarioErrors, FloatWhereAnIntegerIsExpected) {
  const std::string message = TextError("[simulation]\nphysics_hz = 240.5\n", "type.toml");
  ExpectMentions(message, {"type.toml:2:", "'simulation.physics_hz'", "an integer",
                           "a floating-point number"});
}

TEST(ScenarioErrors, NumberWhereABooleanIsExpected) {
  const std::string message = TextError("\n\n[power]\nthrust_coupled = 1\n", "type.toml");
  ExpectMentions(message,
                 {"type.toml:4:", "'power.thrust_coupled'", "true or false", "an integer"});
}

TEST(ScenarioErrors, ValueWhereATableIsExpected) {
  const std::string message = TextError("fleet = 3\n", "type.toml");
  ExpectMentions(message, {"type.toml:1:", "'fleet'", "a table", "an integer"});
}

TEST(ScenarioErrors, SyntaxErrorNamesFileAndLine) {
  const std::string message = TextError(
      "[fleet]\n"
      "altitude_m = 90.0\n"
      "cruise_speed_mps = = 3\n",
      "broken.toml");
  ExpectMentions(message, {"broken.toml:3:", "syntax error"});
}

TEST(ScenarioErrors, DuplicateKeyIsASyntaxError) {
  const std::string message =
      TextError("[fleet]\naltitude_m = 90.0\naltitude_m = 95.0\n", "dup.toml");
  ExpectMentions(message, {"dup.toml:3:", "syntax error"});
}

TEST(ScenarioErrors, OutOfRangeNamesTheValueAndTheAllowedRange) {
  const std::string message = TextError("\n[fleet]\ncruise_speed_mps = -3\n", "range.toml");
  ExpectMentions(message,
                 {"range.toml:3:", "'fleet.cruise_speed_mps' = -3", "out of range", "(0, 100]"});
}

TEST(ScenarioErrors, OutOfRangeIntegerNamesTheClosedRange) {
  const std::string message = TextError("[simulation]\nphysics_hz = 5\n", "range.toml");
  ExpectMentions(message, {"range.toml:2:", "'simulation.physics_hz' = 5", "[10, 100000]"});
}

TEST(ScenarioErrors, NanIsOutOfRange) {
  const std::string message = TextError("[fleet]\nepoch_s = nan\n", "range.toml");
  ExpectMentions(message, {"range.toml:2:", "'fleet.epoch_s' = nan", "(0, 1e+06]"});
}

TEST(ScenarioErrors, PresetOutsideTheListNamesTheAllowedPresets) {
  const std::string message = TextError("[power]\npreset = \"zeng\"\n", "preset.toml");
  ExpectMentions(message,
                 {"preset.toml:2:", "'power.preset' = 'zeng'", "default, paper-printed, zeng2019"});
}

TEST(ScenarioErrors, DepartureOutsideTheListNamesTheAllowedRules) {
  const std::string message = TextError("[charging]\ndeparture = \"later\"\n", "trip.toml");
  ExpectMentions(message, {"trip.toml:2:", "'charging.departure' = 'later'", "in_time, when_full"});
}

TEST(ScenarioErrors, BatteryModelAndChargingProfileOutsideTheListsNameTheAllowed) {
  ExpectMentions(TextError("[battery]\nmodel = \"lead\"\n", "b.toml"), {"b.toml:2:", "'battery.model' = 'lead'", "ideal, ecm"});
  ExpectMentions(TextError("[charging]\nprofile = \"pulse\"\n", "c.toml"),
                 {"c.toml:2:", "'charging.profile' = 'pulse'", "constant, cccv"});
}

TEST(ScenarioErrors, UnstableGainsNameTheInnermostUnstableLoopAndItsBound) {
  // The bounds of docs/model.md section 4, "Stability", at the paper's rates.
  ExpectMentions(SetError("controller.rate_gain=150"),
                 {"'controller.rate_gain' = 150", "48 Hz", "rate_gain must be below 139.1"});
  // A rate loop stable on its own can leave the attitude loop around it unstable.
  ExpectMentions(SetError("controller.rate_gain=120"),
                 {"'controller.attitude_gain' = 6", "(rate_gain = 120)", "attitude_gain must be below 3.674"});
  ExpectMentions(SetError("controller.position_gain=5"),
                 {"'controller.position_gain' = 5", "position_gain must be below 4.824"});
  // Just inside the bounds loads, with the gains given.
  EXPECT_EQ(LoadPaperScenario({{"controller.rate_gain", "100"}}).controller.rate_gain, 100.0);
  EXPECT_EQ(LoadPaperScenario({{"controller.position_gain", "4.8"}}).controller.position_gain, 4.8);
  // A faster control rate holds a faster rate loop.
  const Scenario fast = LoadPaperScenario({{"controller.rate_gain", "150"}, {"simulation.control_hz", "240"}});
  EXPECT_EQ(fast.controller.rate_gain, 150.0);
  EXPECT_EQ(fast.simulation.control_hz, 240);
}

TEST(ScenarioErrors, ASetValueWithAControlCharacterIsBadInput) {
  // Found by the scenario fuzzer (fuzz/regressions/scenario/): the bare-string reading of a
  // value that is not TOML threw the TOML parser's own error past the loader.
  ExpectMentions(SetError(std::string("controller.rate_gain=\x01x")),
                 {"--set controller.rate_gain=", "neither TOML nor a plain string"});
  ExpectMentions(SetError("power.preset=\xff"), {"neither TOML nor a plain string"});
}

TEST(ScenarioErrors, CcCvNeedsABatteryWithAVoltage) {
  ExpectMentions(SetError("charging.profile=cccv"), {"'charging.profile' = 'cccv'", "battery.model = 'ecm'"});
  const Scenario s = LoadPaperScenario({{"charging.profile", "cccv"}, {"battery.model", "ecm"}});
  EXPECT_EQ(s.charging.charger.profile, vehicles::ChargingProfile::kCccv);
  EXPECT_EQ(s.battery.model, vehicles::BatteryModel::kEcm);
  EXPECT_NEAR(s.battery.capacity_j(), 321553.07, 0.01);
}

TEST(ScenarioErrors, ControlRateThatDoesNotDividePhysicsRateNamesBoth) {
  const std::string message = TextError("[simulation]\ncontrol_hz = 50\n", "rate.toml");
  ExpectMentions(message,
                 {"rate.toml:2:", "'simulation.control_hz' = 50", "divide", "physics_hz = 240"});
  // The same through --set, and telemetry_hz obeys the same rule.
  ExpectMentions(SetError("simulation.control_hz=50"),
                 {"--set simulation.control_hz=50", "50", "240"});
  ExpectMentions(SetError("simulation.telemetry_hz=7"), {"'simulation.telemetry_hz' = 7", "240"});
  // A divisor is fine: 60 divides 240.
  EXPECT_EQ(LoadPaperScenario({ParseOverride("simulation.control_hz=60")}).simulation.control_hz,
            60);
}

TEST(ScenarioErrors, WaypointOutsideTheMapIsRejected) {
  const std::string message = TextError(
      "[fleet]\n"
      "waypoints_m = [\n"
      "  [[100, 100], [200, 200]],\n"
      "  [[1300, 100], [200, 200]],\n"
      "]\n",
      "plan.toml");
  ExpectMentions(message, {"plan.toml:4:", "'fleet.waypoints_m' = 1300", "[0, 1250]"});
  ExpectMentions(SetError("fleet.waypoints_m=[[[100, -1]]]"),
                 {"'fleet.waypoints_m' = -1", "[0, 1250]"});
}

TEST(ScenarioErrors, RowsOfDifferentLengthAreRejected) {
  const std::string message = TextError(
      "[fleet]\n"
      "waypoints_m = [\n"
      "  [[100, 100], [200, 200]],\n"
      "  [[100, 100]],\n"
      "]\n",
      "plan.toml");
  ExpectMentions(message, {"plan.toml:4:", "'fleet.waypoints_m'", "same number"});
}

TEST(ScenarioErrors, WaypointThatIsNotAPairIsRejected) {
  const std::string message = TextError("[fleet]\nwaypoints_m = [[[100, 100, 5]]]\n", "plan.toml");
  ExpectMentions(message, {"plan.toml:2:", "'fleet.waypoints_m'", "array of 2 numbers"});
}

TEST(ScenarioErrors, PowerDerivedParameterCheckNamesTheParameter) {
  // R = 0.5 m makes pi R^2 = 0.785 m^2, far from the preset's A = 0.503 m^2.
  const std::string message = SetError("power.rotor_radius_m=0.5");
  ExpectMentions(message, {"--set power.rotor_radius_m=0.5", "rotor_disc_area_m2", "pi R^2"});
}

TEST(ScenarioErrors, TooLittleThrustIsRejected) {
  // 4 * 1e-5 * 500^2 = 10 N of thrust cannot lift 1.2 m g = 16.2 N.
  const std::string message = SetError("vehicle.max_rotor_speed_radps=500");
  ExpectMentions(message, {"--set vehicle.max_rotor_speed_radps=500", "1.2 m g"});
}

TEST(ScenarioErrors, MissingFileIsReported) {
  const std::string message =
      ErrorOf([] { LoadScenarioFile("/nonexistent/uavsim/scenario.toml"); });
  ExpectMentions(message, {"/nonexistent/uavsim/scenario.toml", "cannot open"});
}

// ---------------------------------------------------------------------------------------------
// --set overrides.

TEST(ParseOverride, SplitsAtTheFirstEquals) {
  const ScenarioOverride o = ParseOverride("fleet.altitude_m=120");
  EXPECT_EQ(o.key, "fleet.altitude_m");
  EXPECT_EQ(o.value, "120");
  const ScenarioOverride with_equals = ParseOverride("scenario.name=a=b");
  EXPECT_EQ(with_equals.key, "scenario.name");
  EXPECT_EQ(with_equals.value, "a=b");
}

TEST(ParseOverride, MissingEqualsOrKeyThrows) {
  ExpectMentions(ErrorOf([] { ParseOverride("fleet.altitude_m"); }),
                 {"--set fleet.altitude_m", "key=value"});
  ExpectMentions(ErrorOf([] { ParseOverride("=120"); }), {"--set =120", "key=value"});
}

TEST(Overrides, ChangeTheValue) {
  const Scenario s = LoadPaperScenario({ParseOverride("fleet.altitude_m=120")});
  // 1e-9 m: rounding of the ten layer heights only.
  EXPECT_NEAR(Mean(s.plan.altitude_m), 120.0, 1e-9);
  EXPECT_NE(s.resolved_toml, LoadPaperScenario().resolved_toml);
}

TEST(Overrides, LaterOverrideWins) {
  const Scenario s = LoadPaperScenario(
      {ParseOverride("fleet.cruise_speed_mps=12"), ParseOverride("fleet.cruise_speed_mps=15")});
  EXPECT_EQ(s.cruise_speed_mps, 15.0);
}

TEST(Overrides, OverrideIsLaidOverTheFile) {
  const Scenario s = LoadScenarioText("[fleet]\ncruise_speed_mps = 12.0\n", "file.toml",
                                      {ParseOverride("fleet.cruise_speed_mps=15")});
  EXPECT_EQ(s.cruise_speed_mps, 15.0);
}

TEST(Overrides, BareStringNeedsNoQuotes) {
  const Scenario s = LoadPaperScenario({ParseOverride("power.preset=zeng2019")});
  EXPECT_EQ(s.power.preset, "zeng2019");
  EXPECT_EQ(s.power.weight_n, 20.0);  // zeng2019 fixes W = 20 N
  // A bare string with a hyphen is not TOML either, and still works; quoted TOML works too.
  EXPECT_EQ(LoadPaperScenario({ParseOverride("power.preset=paper-printed")}).power.preset,
            "paper-printed");
  EXPECT_EQ(LoadPaperScenario({ParseOverride("power.preset=\"zeng2019\"")}).power.preset,
            "zeng2019");
}

TEST(Overrides, TomlArrayValue) {
  const Scenario s = LoadPaperScenario({ParseOverride("towers.positions_m=[[100, 200]]")});
  ASSERT_EQ(s.towers.size(), 1u);
  EXPECT_EQ(s.towers[0].base_xy_m.x(), 100.0);
  EXPECT_EQ(s.towers[0].base_xy_m.y(), 200.0);
}

TEST(Overrides, UnknownKeyNamesSet) {
  ExpectMentions(SetError("fleet.altitud_m=120"),
                 {"--set fleet.altitud_m=120", "unknown key", "'fleet.altitud_m'"});
  ExpectMentions(SetError("climate.wind_mps=3"),
                 {"--set climate.wind_mps=3", "unknown key", "'climate.wind_mps'"});
  ExpectMentions(SetError("weather.wind_mps=3"), {"--set weather.wind_mps=3", "must be an array of 3 numbers"});
  ExpectMentions(SetError("fleet.altitude_m.x=3"), {"--set fleet.altitude_m.x=3", "unknown key"});
}

TEST(Overrides, TypeErrorNamesSetKeyAndType) {
  ExpectMentions(SetError("fleet.altitude_m=high"),
                 {"--set fleet.altitude_m=high", "'fleet.altitude_m'", "a number", "a string"});
  ExpectMentions(SetError("simulation.physics_hz=240.5"),
                 {"--set simulation.physics_hz=240.5", "'simulation.physics_hz'", "an integer",
                  "a floating-point number"});
}

TEST(Overrides, OutOfRangeNamesSetValueAndRange) {
  ExpectMentions(SetError("fleet.cruise_speed_mps=-3"),
                 {"--set fleet.cruise_speed_mps=-3", "'fleet.cruise_speed_mps' = -3", "(0, 100]"});
}

TEST(Overrides, InfinityIsOutOfRange) {
  ExpectMentions(SetError("power.induced_power_factor=inf"),
                 {"'power.induced_power_factor' = inf", "out of range", "[0, inf)"});
}

TEST(Overrides, ValueJustPastTheBoundPrintsInFull) {
  // Shortest round-trip text: 100.0000001 must not print as 100, which would look allowed.
  ExpectMentions(SetError("fleet.cruise_speed_mps=100.0000001"), {"= 100.0000001 is out of range"});
}

TEST(Overrides, AScalarCannotReplaceATable) {
  ExpectMentions(SetError("fleet=1"), {"--set fleet=1", "'fleet' must be a table", "an integer"});
}

TEST(Overrides, AnInlineTableMergesIntoTheTable) {
  const Scenario s = LoadPaperScenario({ParseOverride("fleet={altitude_m=120}")});
  EXPECT_EQ(s.cruise_speed_mps, 20.0);  // the rest of [fleet] is kept
  double mean = 0.0;
  for (double h : s.plan.altitude_m) mean += h / s.plan.altitude_m.size();
  EXPECT_NEAR(mean, 120.0, 1e-9);  // layers are symmetric about the altitude
}

TEST(Overrides, AValueOnSeveralLinesIsRejected) {
  ExpectMentions(SetError("fleet.altitude_m=120\nbogus=3"), {"one line"});
}

TEST(Overrides, AltitudeBelowTheLayersNamesBothKeys) {
  ExpectMentions(SetError("fleet.altitude_m=1"),
                 {"--set fleet.altitude_m=1", "fleet.altitude_m = 1", "fleet.layer_spacing_m = 2",
                  "below the ground"});
}

// ---------------------------------------------------------------------------------------------
// Partial files and the resolved scenario.

TEST(PartialScenario, OverridesOnlyItsKeys) {
  const Scenario paper = LoadPaperScenario();
  const Scenario s = LoadScenarioText(
      "[fleet]\n"
      "cruise_speed_mps = 15.0\n"
      "\n"
      "[battery]\n"
      "voltage_v = 22.2\n",
      "partial.toml");
  EXPECT_EQ(s.cruise_speed_mps, 15.0);
  EXPECT_EQ(s.controller.max_speed_mps, 15.0);
  EXPECT_EQ(s.battery.voltage_v, 22.2);
  // Untouched keys, in the same tables and in others, keep the paper's values.
  EXPECT_EQ(s.battery.capacity_mah, paper.battery.capacity_mah);
  EXPECT_EQ(s.plan.epoch_s, paper.plan.epoch_s);
  EXPECT_EQ(s.plan.waypoints_xy, paper.plan.waypoints_xy);
  EXPECT_EQ(s.plan.altitude_m, paper.plan.altitude_m);
  EXPECT_EQ(s.towers.size(), paper.towers.size());
  EXPECT_EQ(s.simulation.physics_hz, paper.simulation.physics_hz);
  EXPECT_EQ(s.airframe.mass_kg, paper.airframe.mass_kg);
  EXPECT_EQ(s.power.preset, paper.power.preset);
  // Everything else: the resolved scenarios differ in exactly the two lines the file set.
  const std::vector<std::string> a = Lines(paper.resolved_toml);
  const std::vector<std::string> b = Lines(s.resolved_toml);
  ASSERT_EQ(a.size(), b.size());
  std::set<std::string> changed;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) changed.insert(a[i] + " -> " + b[i]);
  }
  EXPECT_EQ(changed, (std::set<std::string>{"cruise_speed_mps = 20.0 -> cruise_speed_mps = 15.0",
                                            "voltage_v = 17.4 -> voltage_v = 22.2"}));
}

TEST(PartialScenario, EmptyTextIsThePaperScenario) {
  EXPECT_EQ(LoadScenarioText("", "empty.toml").resolved_toml, LoadPaperScenario().resolved_toml);
}

TEST(ResolvedToml, RoundTrips) {
  const Scenario paper = LoadPaperScenario();
  const Scenario again = LoadScenarioText(paper.resolved_toml, "resolved.toml");
  EXPECT_EQ(again.resolved_toml, paper.resolved_toml);
  EXPECT_EQ(again.plan.waypoints_xy, paper.plan.waypoints_xy);
  EXPECT_EQ(again.battery.capacity_j(), paper.battery.capacity_j());
  EXPECT_EQ(again.simulation.gravity_mps2, paper.simulation.gravity_mps2);
}

TEST(ResolvedToml, RoundTripKeepsTheOverride) {
  const Scenario changed = LoadPaperScenario(
      {ParseOverride("fleet.altitude_m=120"), ParseOverride("simulation.gravity_mps2=9.81")});
  const Scenario again = LoadScenarioText(changed.resolved_toml, "resolved.toml");
  EXPECT_EQ(again.resolved_toml, changed.resolved_toml);
  EXPECT_NE(again.resolved_toml, LoadPaperScenario().resolved_toml);
  // 1e-9 m: rounding of the ten layer heights only.
  EXPECT_NEAR(Mean(again.plan.altitude_m), 120.0, 1e-9);
  EXPECT_EQ(again.simulation.gravity_mps2, 9.81);  // the shortest text reads back exactly
}

TEST(ResolvedToml, FloatsArePrintedShortest) {
  // toml++'s own formatter would print 17.399999999999999.
  const std::string resolved = LoadPaperScenario().resolved_toml;
  EXPECT_NE(resolved.find("voltage_v = 17.4\n"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("17.399999"), std::string::npos) << resolved;
}

}  // namespace
}  // namespace uavsim::engine
