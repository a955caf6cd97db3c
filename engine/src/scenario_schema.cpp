#include "uavsim/engine/scenario_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"
#include "uavsim/sensors/camera.h"
#include "uavsim/vehicles/battery.h"
#include "uavsim/vehicles/charger.h"
#include "uavsim/vehicles/rotor_power_model.h"
#include "uavsim/world/generators.h"
#include "uavsim/world/weather.h"

namespace uavsim::engine {
namespace {

constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Sizes a scenario may ask for: far beyond city scale, and small enough that a typo such as
// fleet.uavs = 1e9 fails at once instead of exhausting memory.
constexpr std::int64_t kMaxUavs = 100000;
constexpr std::int64_t kMaxEpochs = 100000;
constexpr std::int64_t kMaxTowers = 10000;

std::string JoinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

// Key builders, so that each declaration below reads as one line of the reference.
ScenarioKey Integer(std::string_view name, std::int64_t lo, std::int64_t hi, std::string_view unit,
                    std::string_view default_toml, std::string_view doc) {
  return {.name = name,
          .kind = KeyKind::kInteger,
          .unit = unit,
          .default_toml = default_toml,
          .doc = doc,
          .int_lo = lo,
          .int_hi = hi};
}

ScenarioKey Number(std::string_view name, Range range, std::string_view unit,
                   std::string_view default_toml, std::string_view doc) {
  return {.name = name,
          .kind = KeyKind::kNumber,
          .unit = unit,
          .default_toml = default_toml,
          .doc = doc,
          .range = range};
}

ScenarioKey Numbers(std::string_view name, int length, Range range, std::string_view unit,
                    std::string_view default_toml, std::string_view doc) {
  return {.name = name,
          .kind = KeyKind::kNumbers,
          .unit = unit,
          .default_toml = default_toml,
          .doc = doc,
          .range = range,
          .length = length};
}

ScenarioKey Choice(std::string_view name, std::function<std::vector<std::string>()> choices,
                   std::string_view default_toml, std::string_view doc) {
  return {.name = name,
          .kind = KeyKind::kString,
          .unit = "",
          .default_toml = default_toml,
          .doc = doc,
          .choices = std::move(choices)};
}

ScenarioKey Other(std::string_view name, KeyKind kind, std::string_view unit, std::string_view also,
                  std::string_view default_toml, std::string_view doc) {
  return {.name = name,
          .kind = kind,
          .unit = unit,
          .default_toml = default_toml,
          .doc = doc,
          .also = also};
}

/// `key` with what else the loader checks, in words.
ScenarioKey Also(ScenarioKey key, std::string_view also) {
  key.also = also;
  return key;
}

/// A kOther `key` whose value is `type`, in words.
ScenarioKey Typed(ScenarioKey key, std::string_view type) {
  key.other_type = type;
  return key;
}

/// A policy `key` that also takes a Python file (docs/python.md, "Python policies").
ScenarioKey PythonPolicies(ScenarioKey key) {
  key.open_choice = "py:FILE.py";
  return key;
}

std::vector<std::string> TripModelNames() { return {"paper", "flown"}; }

std::vector<std::string> SchedulerPolicies() {
  std::vector<std::string> names = scheduler::PolicyNames();
  names.insert(names.begin(), "none");
  return names;
}

// The paper's Table "Waypoints of UAVs", values as printed.
constexpr std::string_view kPaperWaypoints = R"([
  #  UAV 1         UAV 2         UAV 3        UAV 4        UAV 5        UAV 6         UAV 7         UAV 8        UAV 9         UAV 10
  [[125, 1075], [375, 1175], [275, 800], [625, 475], [100, 100], [625, 225],  [550, 1075], [475, 800], [150, 825],  [650, 1200]],  # 10 min
  [[625, 1075], [200, 1075], [175, 625], [575, 250], [150, 200], [125, 225],  [625, 900],  [575, 625], [175, 1025], [600, 1100]],  # 20 min
  [[625, 650],  [125, 900],  [275, 425], [375, 150], [200, 300], [125, 625],  [625, 650],  [475, 425], [375, 1100], [550, 1100]],  # 30 min
  [[120, 650],  [125, 650],  [475, 425], [175, 250], [250, 400], [625, 625],  [625, 400],  [275, 425], [575, 1025], [500, 900]],   # 40 min
  [[120, 225],  [125, 400],  [575, 625], [150, 475], [300, 500], [625, 1075], [550, 225],  [175, 625], [625, 825],  [450, 800]],   # 50 min
  [[625, 225],  [200, 225],  [475, 800], [375, 650], [350, 600], [125, 1075], [375, 150],  [275, 800], [375, 650],  [400, 700]],   # 60 min
  [[125, 225],  [375, 150],  [275, 800], [625, 825], [400, 700], [625, 1075], [200, 225],  [475, 800], [150, 475],  [350, 600]],   # 70 min
  [[125, 650],  [550, 225],  [175, 625], [575, 1025],[450, 800], [625, 650],  [125, 400],  [575, 625], [175, 250],  [300, 500]],   # 80 min
  [[625, 650],  [625, 400],  [275, 425], [375, 1100],[500, 900], [125, 650],  [125, 650],  [475, 425], [375, 150],  [250, 400]],   # 90 min
  [[625, 1075], [625, 650],  [475, 425], [175, 1025],[550, 1000],[125, 225],  [125, 900],  [275, 425], [575, 250],  [200, 300]],   # 100 min
])";

constexpr std::string_view kPaperTransition = R"([
  [0.85, 0.10, 0.05],  # from default
  [0.40, 0.45, 0.15],  # from smoke
  [0.30, 0.20, 0.50],  # from fire
])";

ScenarioTable TableScenario() {
  return {"scenario",
          "",
          {
              Other("scenario.name", KeyKind::kString, "", "letters, digits, '_', '.', '-'",
                    R"("paper")", "names the run folder runs/<name>-<policy>-seed<seed>"),
              Integer("scenario.seed", 0, kMaxSeed, "", "1",
                      "seed of every random draw (region events, generators)"),
          }};
}

ScenarioTable TableSimulation() {
  return {
      "simulation",
      "",
      {
          Integer("simulation.physics_hz", 10, 100000, "Hz", "240",
                  "fixed physics step 1/physics_hz, stepped explicitly (no hidden accumulator)"),
          Also(Integer("simulation.control_hz", 1, 100000, "Hz", "48", "flight-controller rate"),
               "must divide physics_hz"),
          Also(Integer("simulation.telemetry_hz", 1, 100000, "Hz", "1",
                       "telemetry.csv rows per UAV per simulated second"),
               "must divide physics_hz"),
          Number("simulation.tower_record_period_s", Range::Positive(1e6), "s", "10.0",
                 "towers.csv: every tower's data this often"),
          Number("simulation.gravity_mps2", Range::Positive(100.0), "m/s^2", "9.80665",
                 "gravitational acceleration"),
      }};
}

ScenarioTable TableMap() {
  return {"map",
          "",
          {
              Number("map.size_m", Range::Positive(1e6), "m", "1250.0", "side of the square map"),
              Integer("map.regions_per_side", 1, 1000, "", "10",
                      "the map's grid: regions_per_side^2 square regions"),
          }};
}

ScenarioTable TableTowers() {
  return {
      "towers",
      "N = 5 towers in a quincunx, one charging panel each (H_i = 1). layout \"grid\" or \"hex\" "
      "spreads\n"
      "towers.count of them over the area the trajectories cover instead.",
      {
          Choice("towers.layout", world::TowerLayoutNames, R"("positions")",
                 "where the towers stand: positions_m, or generated"),
          Other("towers.positions_m", KeyKind::kOther, "m",
                "[x, y] points on the map; only with layout 'positions'",
                "[[312.5, 312.5], [937.5, 312.5], [625.0, 625.0], [312.5, 937.5], [937.5, 937.5]]",
                "tower bases"),
          Integer("towers.count", 1, kMaxTowers, "", "",
                  "towers a generated layout places (default: 5)"),
          Number("towers.height_m", Range::Positive(1000.0), "m", "30.0", "top of the mast"),
          Number("towers.mast_width_m", Range::Positive(100.0), "m", "2.0",
                 "side of the square mast"),
          Integer("towers.panels", 1, 16, "", "1",
                  "charging panels a tower (H_i), stacked on the mast"),
          Number("towers.panel_size_m", Range::Positive(50.0), "m", "1.5",
                 "side of a square panel"),
          Number("towers.tx_power_w", Range::NonNegative(1e6), "W", "150.0",
                 "P_tx,i: a panel's transmitted power"),
          Number("towers.eta_t", Range::Fraction(), "", "0.9",
                 "eta_T,i: the tower-side charging efficiency"),
          Number("towers.upload_mbps", Range::Positive(1e6), "Mbit/s", "",
                 "a panel's link: a landed UAV uploads for bytes / rate (default: at once)"),
      }};
}

ScenarioTable TableFleet() {
  return {
      "fleet",
      "",
      {
          Number("fleet.epoch_s", Range::Positive(1e6), "s", "600.0",
                 "u: one row of the waypoint table per epoch; a whole number of physics steps"),
          Number("fleet.cruise_speed_mps", Range::Positive(100.0), "m/s", "20.0", "v"),
          Number("fleet.altitude_m", Range::Positive(10000.0), "m", "100.0",
                 "h (the paper gives none); 84 deg FoV surveys r = h tan(42 deg) = 90 m"),
          Number("fleet.layer_spacing_m", Range::NonNegative(100.0), "m", "2.0",
                 "UAV j flies layer j mod L at h + (j mod L - (L - 1) / 2) * spacing"),
          Also(Integer("fleet.layers", 1, 1000, "", "21",
                       "at most this many altitude layers (L = min(M, layers)): 40 m; the paper's "
                       "10 have one each"),
               "the lowest layer above the ground"),
          Number("fleet.eta_u", Range::Fraction(), "", "0.9",
                 "eta_U,j: the UAV-side charging efficiency"),
          Number("fleet.initial_soc", Range::Fraction(), "", "1.0",
                 "state of charge every UAV starts with"),
          Choice("fleet.trajectory", world::TrajectoryNames, R"("table")",
                 "the waypoint table, or a generator (docs/model.md section 2)"),
          Integer("fleet.uavs", 1, kMaxUavs, "", "",
                  "M for a generated trajectory (default: the table's 10)"),
          Integer("fleet.epochs", 1, kMaxEpochs, "", "",
                  "epochs for a generated trajectory (default: the table's 10)"),
          Other("fleet.waypoints_m", KeyKind::kOther, "m",
                "rows of [x, y] points, one a UAV, on the map; only with trajectory 'table'",
                kPaperWaypoints,
                "waypoints_m[k][j]: UAV j's (x, y) in epoch k + 1; UAVs start airborne at row 1"),
      }};
}

ScenarioTable TableVehicle() {
  return {
      "vehicle",
      "Rigid body of the seed's W = 1,375 g (DJI Phantom 4 Pro class), X configuration.",
      {
          Number("vehicle.mass_kg", Range::Positive(1000.0), "kg", "1.375", "rigid-body mass"),
          Numbers("vehicle.inertia_kgm2", 3, Range::Positive(1000.0), "kg m^2",
                  "[0.0140, 0.0140, 0.0250]", "principal inertia, body axes"),
          Numbers("vehicle.collision_box_m", 3, Range::Positive(10.0), "m", "[0.35, 0.35, 0.12]",
                  "hull extents"),
          Number("vehicle.arm_length_m", Range::Positive(5.0), "m", "0.175",
                 "centre to motor: 350 mm motor-to-motor"),
          Number("vehicle.thrust_coeff", Range::Positive(1.0), "N/(rad/s)^2", "1.0e-5",
                 "k_f: hover at 581 rad/s"),
          Number("vehicle.torque_coeff", Range::Positive(1.0), "N m/(rad/s)^2", "1.6e-7", "k_m"),
          Also(Number("vehicle.max_rotor_speed_radps", Range::Positive(1e5), "rad/s", "1000.0",
                      "40 N total thrust, a thrust-to-weight ratio of 3"),
               "4 thrust_coeff max_rotor_speed_radps^2 >= 1.2 mass_kg gravity_mps2"),
          Number("vehicle.motor_time_constant_s", Range::NonNegative(10.0), "s", "0.03",
                 "first-order rotor lag"),
          Numbers("vehicle.drag_linear", 3, Range::NonNegative(1000.0), "N s/m",
                  "[0.03, 0.03, 0.05]", "linear drag per world axis"),
          Numbers("vehicle.drag_quadratic", 3, Range::NonNegative(1000.0), "N s^2/m^2",
                  "[0.008, 0.008, 0.02]", "quadratic drag per world axis: 3.8 N at 20 m/s"),
          Number("vehicle.drivetrain_efficiency", Range::Fraction(), "", "1.0",
                 "motor x ESC x propeller: the battery gives P / efficiency for rotor power P"),
          Number("vehicle.payload_w", Range::NonNegative(1e4), "W", "0.0",
                 "avionics, payload and camera drawn in flight, beside the rotors"),
      }};
}

ScenarioTable TableController() {
  return {"controller",
          "",
          {
              Number("controller.position_gain", Range::Positive(1e4), "1/s", "0.8",
                     "position error to velocity"),
              Number("controller.velocity_gain", Range::Positive(1e4), "1/s", "2.0",
                     "velocity error to acceleration"),
              Number("controller.velocity_integral_gain", Range::NonNegative(1e4), "1/s^2", "0.4",
                     "integral of the velocity error"),
              Number("controller.attitude_gain", Range::Positive(1e4), "1/s", "6.0",
                     "attitude error to body rate"),
              Number("controller.rate_gain", Range::Positive(1e6), "1/s", "18.0",
                     "body-rate error to angular acceleration"),
              Number("controller.max_climb_mps", Range::Positive(100.0), "m/s", "5.0",
                     "largest vertical speed"),
              Number("controller.max_accel_mps2", Range::Positive(100.0), "m/s^2", "4.0",
                     "largest horizontal acceleration"),
              Number("controller.max_tilt_deg", Range{0.0, 80.0, false, true}, "deg", "35.0",
                     "largest tilt"),
              Number("controller.max_rate_degps", Range::Positive(1e4), "deg/s", "200.0",
                     "largest body rate"),
          }};
}

ScenarioTable TablePower() {
  const Range positive = Range::Positive();
  return {
      "power",
      "Rotary-wing power model (paper section II-D) fed with the simulated horizontal speed every "
      "physics\n"
      "tick. Presets: \"default\" (printed table, W = m g, v_0 derived), \"paper-printed\" (v_0 = "
      "4.03 as\n"
      "printed), \"zeng2019\" (W = 20 N, v_0 = 4.03). Any parameter of the preset can be "
      "overridden with its\n"
      "own key; derived parameters are checked when the scenario loads.",
      {
          Also(Choice("power.preset", vehicles::RotorPowerPresetNames, R"("default")",
                      "the parameter set"),
               "the derived parameters consistent"),
          Other("power.thrust_coupled", KeyKind::kBoolean, "", "", "false",
                "true: the actual rotor thrust replaces W, so climbs cost what they should"),
          Number("power.profile_drag_coeff", positive, "", "", "delta: overrides the preset's"),
          Number("power.air_density_kgpm3", positive, "kg/m^3", "", "rho: overrides the preset's"),
          Number("power.rotor_solidity", positive, "", "", "s: overrides the preset's"),
          Number("power.rotor_disc_area_m2", positive, "m^2", "", "A: overrides the preset's"),
          Number("power.blade_angular_velocity_radps", positive, "rad/s", "",
                 "Omega: overrides the preset's"),
          Number("power.rotor_radius_m", positive, "m", "", "R: overrides the preset's"),
          Number("power.induced_power_factor", Range::NonNegative(), "", "",
                 "k: overrides the preset's"),
          Number("power.fuselage_drag_ratio", positive, "", "", "d_0: overrides the preset's"),
          Number("power.tip_speed_mps", positive, "m/s", "", "U_tip: overrides the preset's"),
          Number("power.weight_n", positive, "N", "", "W: overrides the preset's"),
          Number("power.induced_velocity_mps", positive, "m/s", "",
                 "v_0 as given instead of derived from W, rho and A"),
      }};
}

ScenarioTable TableBattery() {
  return {"battery",
          "model \"ideal\" is the paper's energy store at a constant voltage; \"ecm\" an equivalent circuit of\n"
          "cells LiPo cells in series (docs/model.md section 6): Chen and Rincon-Mora's open-circuit voltage,\n"
          "r0_ohm in series and one RC pair, a UAV landing where it is at its reserve or the cut-off.",
          {
              Choice("battery.model", vehicles::BatteryModelNames, R"("ideal")", "the battery model"),
              Number("battery.capacity_mah", Range::Positive(1e7), "mAh", "5870.0",
                     "ideal: 5,870 mAh x 17.4 V = 367,697 J; ecm: 321,553 J (89.3 Wh) in 4 cells"),
              Number("battery.voltage_v", Range::Positive(1000.0), "V", "17.4",
                     "the ideal model's constant voltage"),
              Number("battery.avionics_w", Range::NonNegative(1e4), "W", "0.0",
                     "drawn while landed with motors stopped"),
              Integer("battery.cells", 1, 100, "", "4", "ecm: cells in series"),
              Number("battery.r0_ohm", Range::Positive(100.0), "ohm", "0.0431",
                     "ecm: the pack's series resistance"),
              Number("battery.r1_ohm", Range::Positive(100.0), "ohm", "0.0559",
                     "ecm: the RC pair's resistance"),
              Number("battery.c1_f", Range::Positive(1e7), "F", "2344.0",
                     "ecm: the RC pair's capacitance (R1 C1 = 131 s)"),
              Number("battery.cutoff_v", Range::Positive(1000.0), "V", "13.2",
                     "ecm: below this under load a UAV lands where it is (3.3 V a cell)"),
          }};
}

ScenarioTable TableWeather() {
  return {"weather",
          "Still air by default (the paper). A mean wind, Dryden turbulence after MIL-F-8785C and discrete\n"
          "\"1 - cosine\" gusts, each UAV meeting its own seeded sample (docs/model.md section 10, \"Wind\").",
          {
              Numbers("weather.wind_mps", 3, Range::Closed(-100.0, 100.0), "m/s", "[0.0, 0.0, 0.0]",
                      "the mean wind, world frame (x east, y north, z up)"),
              Choice("weather.turbulence", world::TurbulenceNames, R"("none")",
                     "Dryden severity: W20 = 15, 30, 45 knots for light, moderate, severe"),
              Number("weather.gust_mps", Range::NonNegative(100.0), "m/s", "0.0",
                     "a gust's peak, horizontal, in a random heading; 0: no gusts"),
              Number("weather.gust_interval_s", Range::Positive(1e6), "s", "300.0",
                     "mean time between a UAV's gusts (Poisson arrivals)"),
              Number("weather.gust_duration_s", Range::Positive(1000.0), "s", "4.0",
                     "a gust's length, up to its peak and back"),
          }};
}

ScenarioTable TableEvents() {
  return {"events",
          "Every region is default, smoke or fire (paper section II-A: damage events i.i.d. over "
          "the regions).\n"
          "Initial states are drawn i.i.d.; at each epoch boundary each region moves by this "
          "Markov chain.",
          {
              Also(Numbers("events.initial", 3, Range::Closed(0.0, 1.0), "", "[0.6, 0.25, 0.15]",
                           "P(default), P(smoke), P(fire)"),
                   "sum to 1"),
              Other("events.transition", KeyKind::kOther, "",
                    "3 rows (from default, smoke, fire) of 3 probabilities that sum to 1",
                    kPaperTransition, "the Markov chain of a region's state, epoch to epoch"),
          }};
}

ScenarioTable TableContent() {
  return {
      "content",
      "A UAV generates a content on entering a region it surveys and again every period_s over it.",
      {
          Number("content.period_s", Range::Positive(1e6), "s", "60.0",
                 "a content's period over one region"),
          Also(Numbers("content.frames", 3, Range::Closed(0, 1000), "", "[2, 4, 8]",
                       "frames per content over a default, smoke, fire region"),
               "whole numbers"),
          Number("content.bytes_per_frame", Range::NonNegative(1e9), "B", "150528",
                 "one 224 x 224 RGB frame"),
      }};
}

ScenarioKey Strings(std::string_view name, std::function<std::vector<std::string>()> choices,
                    std::string_view also, std::string_view default_toml, std::string_view doc) {
  return {.name = name,
          .kind = KeyKind::kStrings,
          .unit = "",
          .default_toml = default_toml,
          .doc = doc,
          .choices = std::move(choices),
          .also = also};
}

ScenarioTable TableSensors() {
  return {"sensors",
          "The cameras the UAVs carry, one [[sensors]] table each (docs/rendering.md, \"Sensors\"):\n"
          "every capture is rendered by each camera its UAV carries, and a UAV that carries none\n"
          "captures nothing. The paper's UAVs carry one: a nadir RGB camera.",
          {
              Other("sensors.name", KeyKind::kString, "", "letters, digits, '_' and '-'; unique", R"("nadir")",
                    "names the camera's frames (when there are several) and its manifest lines"),
              Typed(Other("sensors.uavs", KeyKind::kOther, "", "\"all\", or an array of UAV ids of the fleet",
                          R"("all")", "the UAVs that carry it"),
                    "string or array"),
              Number("sensors.pitch_deg", Range::Closed(-90.0, 90.0), "deg", "-90.0",
                     "gimbal pitch from the horizontal, negative down: -90 looks straight down"),
              Number("sensors.yaw_deg", Range::Closed(-180.0, 180.0), "deg", "0.0",
                     "gimbal yaw from the UAV's heading, positive to the left"),
              Number("sensors.fov_deg", Range{0.0, 170.0, false, true}, "deg", "84.0",
                     "vertical field of view (the Phantom 4 Pro's 84 deg)"),
              Integer("sensors.width", 8, 4096, "px", "224", "image width"),
              Integer("sensors.height", 8, 4096, "px", "224", "image height"),
              Strings("sensors.outputs", sensors::ChannelNames, "must hold rgb", R"(["rgb"])",
                      "the channels its frames hold: rgb, and depth and segmentation beside them"),
          },
          true};
}

ScenarioTable TableCharging() {
  return {"charging",
          "",
          {
              Number("charging.reserve_fraction", Range::Closed(0.0, 1.0), "", "0.05",
                     "f_res: a trip must leave this share of the capacity on arrival"),
              Number("charging.approach_height_m", Range::Positive(1000.0), "m", "10.0",
                     "vertical descent onto the panel from this height above it"),
              Number("charging.landing_speed_mps", Range::Positive(10.0), "m/s", "1.0",
                     "descent speed onto the panel"),
              Number("charging.return_margin_s", Range::NonNegative(1e5), "s", "15.0",
                     "take off this much earlier than the estimated return flight needs"),
              Choice("charging.departure", scheduler::DepartureNames, R"("in_time")",
                     "in_time: back at the waypoint by the epoch's end; when_full: stay until full "
                     "or the epoch ends"),
              Also(Choice("charging.profile", vehicles::ChargingProfileNames, R"("constant")",
                          "constant: the panel's power to full; cccv: constant current, then voltage"),
                   "cccv needs battery.model 'ecm'"),
              Number("charging.cc_current_a", Range::Positive(1e4), "A", "5.87",
                     "cccv: the constant current (1 C)"),
              Number("charging.cv_voltage_v", Range::Positive(1000.0), "V", "16.4",
                     "cccv: the knee, the voltage then held (4.1 V a cell)"),
              Number("charging.cutoff_current_a", Range::Positive(1e4), "A", "0.29",
                     "cccv: charging ends below this current (C / 20)"),
              Number("charging.half_power_offset_m", Range::Positive(100.0), "m", "",
                     "the coupling halves at this offset from the panel's centre (default: none)"),
          }};
}

ScenarioTable TableScheduler() {
  return {"scheduler",
          "",
          {
              PythonPolicies(Also(Choice("scheduler.policy", SchedulerPolicies, R"("proposed")",
                                         "who decides the charging trips (docs/scheduler.md)"),
                                  "'exact' needs epsilon; FILE.py must define decide(state)")),
              Choice("scheduler.reward", scheduler::RewardNames, R"("normalized")",
                     "the reward the policy optimizes (docs/scheduler.md section 4)"),
              Number("scheduler.time_budget_s", Range::Positive(3600.0), "s", "1.0",
                     "a decision's wall time, as a deterministic work limit (docs/scheduler.md)"),
              Number("scheduler.epsilon", Range::Closed(0.0, 1.0), "", "",
                     "weight on R_data (default: the policy's own)"),
              Choice("scheduler.trip_model", TripModelNames, R"("paper")",
                     "paper: the printed trip; flown: with the trip's overhead and the charger's limit"),
          }};
}

std::vector<ScenarioTable> Declare() {
  return {TableScenario(), TableSimulation(), TableMap(),      TableTowers(),  TableFleet(),
          TableVehicle(),  TableController(), TablePower(),    TableBattery(), TableWeather(), TableEvents(),
          TableContent(),  TableSensors(),    TableCharging(), TableScheduler()};
}

/// `text` on one line, for a table.
std::string OneLine(std::string_view text) {
  std::string out(text);
  std::replace(out.begin(), out.end(), '\n', ' ');
  return out;
}

/// `text` as one cell of a Markdown table: one line, and neither a column bar nor a tag.
std::string MarkdownCell(std::string_view text) {
  std::string escaped;
  for (char c : OneLine(text)) {
    if (c == '|') {
      escaped += "\\|";
    } else if (c == '<') {
      escaped += "&lt;";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

std::string TypeText(const ScenarioKey& key) {
  switch (key.kind) {
    case KeyKind::kInteger:
      return "integer";
    case KeyKind::kNumber:
      return "number";
    case KeyKind::kBoolean:
      return "boolean";
    case KeyKind::kString:
      return "string";
    case KeyKind::kNumbers:
      return std::to_string(key.length) + " numbers";
    case KeyKind::kStrings:
      return "array of strings";
    case KeyKind::kOther:
      return std::string(key.other_type);
  }
  return "";
}

/// A default as the reference shows it: the TOML on one line, or a pointer to the file for a table.
std::string DefaultText(const ScenarioKey& key) {
  if (key.default_toml.empty()) return "(optional)";
  // The paper's tables would fill the column: they are in the file itself.
  constexpr size_t kLongest = 40;
  if (key.default_toml.size() > kLongest) return "the paper's: assets/scenarios/paper.toml";
  return std::string(key.default_toml);
}

}  // namespace

bool Range::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lo_closed ? x >= lo : x > lo;
  const bool below = hi_closed ? x <= hi : x < hi;
  return above && below;
}

std::string Range::str() const {
  std::ostringstream out;
  auto bound = [&out](double v) {
    if (std::isinf(v)) {
      out << (v > 0 ? "inf" : "-inf");
    } else {
      out << ShortestText(v);
    }
  };
  out << (lo_closed && !std::isinf(lo) ? '[' : '(');
  bound(lo);
  out << ", ";
  bound(hi);
  out << (hi_closed && !std::isinf(hi) ? ']' : ')');
  return out.str();
}

std::string ShortestText(double x) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof(buf), x).ptr;
  return std::string(buf, end);
}

std::string ScenarioKey::ChoiceList() const {
  if (!choices) return "";
  return JoinNames(choices()) + (open_choice.empty() ? "" : ", " + std::string(open_choice));
}

bool ScenarioKey::OpenChoice(std::string_view value) const {
  const std::size_t colon = open_choice.find(':');
  return colon != std::string_view::npos && value.substr(0, colon + 1) == open_choice.substr(0, colon + 1);
}

std::string ScenarioKey::Allowed() const {
  std::string text;
  switch (kind) {
    case KeyKind::kInteger:
      text = "[" + std::to_string(int_lo) + ", " + std::to_string(int_hi) + "]";
      break;
    case KeyKind::kNumber:
    case KeyKind::kNumbers:
      text = range.lo == -kInf && range.hi == kInf ? "" : range.str();
      break;
    case KeyKind::kBoolean:
      text = "true, false";
      break;
    case KeyKind::kString:
    case KeyKind::kStrings:
      text = ChoiceList();
      break;
    case KeyKind::kOther:
      break;
  }
  if (!also.empty()) text += (text.empty() ? "" : "; ") + std::string(also);
  return text;
}

const std::vector<ScenarioTable>& ScenarioSchema() {
  static const std::vector<ScenarioTable> schema = Declare();
  return schema;
}

const ScenarioKey* FindScenarioKey(std::string_view name) {
  for (const ScenarioTable& table : ScenarioSchema()) {
    for (const ScenarioKey& key : table.keys) {
      if (key.name == name) return &key;
    }
  }
  return nullptr;
}

std::string PaperScenarioToml() {
  std::ostringstream out;
  out << "# The paper's scenario: Park et al., \"Workload-Aware Scheduling using Markov Decision "
         "Process for\n"
         "# Infrastructure-Assisted Learning-Based Multi-UAV Surveillance Networks\" (IEEE "
         "Access), section IV-A.\n"
         "#\n"
         "# This is the base of every scenario: a scenario file or `--set key=value` only changes "
         "the keys it\n"
         "# names. Written by `uavsim scenario --base` from the schema "
         "(engine/src/scenario_schema.cpp);\n"
         "# docs/scenario-keys.md lists every key with its unit and allowed values, and "
         "docs/model.md\n"
         "# explains every value that the paper does not give.\n";
  for (const ScenarioTable& table : ScenarioSchema()) {
    out << (table.list ? "\n[[" : "\n[") << table.name << (table.list ? "]]\n" : "]\n");
    std::istringstream doc{std::string(table.doc)};
    for (std::string line; std::getline(doc, line);) out << "# " << line << '\n';
    for (const ScenarioKey& key : table.keys) {
      if (key.default_toml.empty()) continue;
      const std::string_view leaf = key.name.substr(table.name.size() + 1);
      std::string comment(key.doc);
      if (!key.unit.empty()) comment += " [" + std::string(key.unit) + "]";
      if (key.default_toml.find('\n') != std::string_view::npos) {
        out << "# " << comment << '\n' << leaf << " = " << key.default_toml << '\n';
      } else {
        out << leaf << " = " << key.default_toml << "  # " << comment << '\n';
      }
    }
  }
  return out.str();
}

std::string ScenarioKeysMarkdown() {
  std::ostringstream out;
  out << "# Scenario keys\n\n"
         "Every key a scenario file or `--set key=value` may set, generated by `uavsim scenario "
         "--keys\n"
         "--markdown` from the schema (`engine/src/scenario_schema.cpp`); a test fails when this "
         "file is\n"
         "not current. The defaults are the paper scenario's (`assets/scenarios/paper.toml`, "
         "written by\n"
         "`uavsim scenario --base`); an optional key has none. docs/model.md explains the "
         "values.\n";
  for (const ScenarioTable& table : ScenarioSchema()) {
    out << (table.list ? "\n## [[" : "\n## [") << table.name << (table.list ? "]]\n\n" : "]\n\n");
    if (!table.doc.empty()) out << MarkdownCell(table.doc) << "\n\n";
    out << "| key | type | unit | default | allowed | what it sets |\n|---|---|---|---|---|---|\n";
    for (const ScenarioKey& key : table.keys) {
      out << "| `" << key.name.substr(table.name.size() + 1) << "` | " << TypeText(key) << " | "
          << MarkdownCell(key.unit) << " | " << MarkdownCell(DefaultText(key)) << " | "
          << MarkdownCell(key.Allowed()) << " | " << MarkdownCell(key.doc) << " |\n";
    }
  }
  return out.str();
}

std::string ScenarioKeysText() {
  std::vector<std::vector<std::string>> rows{
      {"key", "type", "unit", "default", "allowed", "what it sets"}};
  for (const ScenarioTable& table : ScenarioSchema()) {
    for (const ScenarioKey& key : table.keys) {
      rows.push_back({std::string(key.name), TypeText(key), std::string(key.unit), DefaultText(key),
                      key.Allowed(), OneLine(key.doc)});
    }
  }
  std::vector<size_t> width(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (size_t c = 0; c + 1 < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::ostringstream out;
  for (const auto& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      out << row[c];
      if (c + 1 < row.size()) out << std::string(width[c] - row[c].size() + 2, ' ');
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace uavsim::engine
