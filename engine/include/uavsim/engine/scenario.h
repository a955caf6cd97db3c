// A scenario: everything constant about a run, loaded strictly from TOML.
//
// The embedded paper scenario (assets/scenarios/paper.toml) is the base: a scenario file and any
// `--set key=value` overrides are laid over it, so every key has exactly one default. Loading
// fails with ScenarioError naming the file, line and key (unknown key, wrong type, syntax error)
// or the value and its allowed range.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"
#include "uavsim/sensors/camera.h"
#include "uavsim/vehicles/battery.h"
#include "uavsim/vehicles/charger.h"
#include "uavsim/vehicles/drivetrain.h"
#include "uavsim/vehicles/flight_controller.h"
#include "uavsim/vehicles/quadrotor.h"
#include "uavsim/vehicles/rotor_power_model.h"
#include "uavsim/world/content.h"
#include "uavsim/world/flight_plan.h"
#include "uavsim/world/grid_map.h"
#include "uavsim/world/region_events.h"
#include "uavsim/world/tower.h"
#include "uavsim/world/weather.h"

namespace uavsim::engine {

/// Bad scenario input. The message says what was wrong, where, and what is allowed.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimulationSpec {
  int physics_hz = 0;       ///< physics steps per simulated second
  int control_hz = 0;       ///< controller ticks per second; divides physics_hz
  int telemetry_hz = 0;     ///< telemetry rows per UAV per second; divides physics_hz
  double gravity_mps2 = 0;  ///< [m/s^2]

  double physics_dt_s() const { return 1.0 / physics_hz; }
  double control_dt_s() const { return 1.0 / control_hz; }
};

/// How a matched UAV flies its charging trip (docs/model.md section 8, "Charging trips").
struct ChargingSpec {
  double reserve_fraction = 0.0;   ///< f_res: a trip must leave this share of the capacity
  double approach_height_m = 0.0;  ///< the vertical descent onto the panel starts this high above it
  double landing_speed_mps = 0.0;  ///< descent speed of that last stretch
  double return_margin_s = 0.0;    ///< take-off this much earlier than the estimated return needs
  scheduler::Departure departure = scheduler::Departure::kInTime;  ///< when a UAV leaves its panel
  vehicles::ChargerSpec charger;   ///< what the panel puts into the battery (section 8, "Charging profiles")
};

/// Which policy schedules the UAVs, and with which reward.
struct SchedulingSpec {
  std::string policy;                  ///< "none" or a scheduler::PolicyNames() entry
  std::optional<double> epsilon;       ///< weight on R_data; absent: the policy's own
  scheduler::RewardKind reward = scheduler::RewardKind::kNormalized;
  double time_budget_s = 0.0;          ///< wall time a decision may take, as a work limit [s]
  /// The prediction's trip: false, the paper's; true, with the trip's overhead and the charger's
  /// limit (docs/scheduler.md section 3, "The flown trip").
  bool flown_trips = false;
};

/// The fleet's airspace (docs/model.md section 2, "Altitude layers and separation").
struct AirspaceSpec {
  int layers = 0;                ///< altitude layers in use, min(M, fleet.layers)
  double layer_spacing_m = 0.0;  ///< between neighbouring layers
  /// UAVs share layers (M > layers): trips approach their panel at the panel's own height and the
  /// separation rule keeps flying UAVs apart. False when every UAV has a layer of its own (the
  /// paper), which keeps those UAVs' flights as they were.
  bool shared_layers = false;
};

struct Scenario {
  std::string name;
  std::uint64_t seed = 0;
  SimulationSpec simulation;
  world::GridMap map;
  std::vector<world::TowerSpec> towers;
  world::FlightPlan plan;
  AirspaceSpec airspace;
  double cruise_speed_mps = 0.0;  ///< v
  double eta_u = 0.0;             ///< UAV-side charging efficiency eta_U,j
  double initial_soc = 1.0;       ///< state of charge every UAV starts with
  vehicles::QuadrotorSpec airframe;
  vehicles::ControllerSpec controller;
  vehicles::RotorPowerParams power;
  bool thrust_coupled_power = false;
  vehicles::Drivetrain drivetrain;  ///< what the battery gives for the rotors' power
  vehicles::BatterySpec battery;
  world::WeatherSpec weather;  ///< still air unless [weather] says otherwise
  world::RegionEventSpec events;
  world::ContentSpec content;
  /// The cameras the UAVs carry ([[sensors]]); every UAV carries the first of the paper's.
  std::vector<sensors::Camera> sensors;
  ChargingSpec charging;
  SchedulingSpec scheduling;
  double tower_record_period_s = 0.0;  ///< towers.csv sample period [s]

  /// The merged TOML (base, file, overrides) as loaded: enough to repeat the run.
  std::string resolved_toml;

  int uav_count() const { return plan.uavs(); }
};

/// One `--set key=value` override; `key` is dotted (`fleet.altitude_m`), `value` TOML or a bare
/// string.
struct ScenarioOverride {
  std::string key;
  std::string value;
  std::string origin = {};  ///< how messages name it; empty: "--set key=value"
};

/// Parses "key=value" as given on the command line. Throws ScenarioError when '=' is missing.
ScenarioOverride ParseOverride(const std::string& text);

/// Loads the paper scenario with `overrides` laid over it.
Scenario LoadPaperScenario(const std::vector<ScenarioOverride>& overrides = {});

/// Loads `path` laid over the paper scenario, then `overrides`.
Scenario LoadScenarioFile(const std::filesystem::path& path,
                          const std::vector<ScenarioOverride>& overrides = {});

/// The scenarios compiled into the program, by the name `uavsim run NAME` knows them: "paper" (the
/// base), "city" (assets/scenarios/city.toml: 1,000 UAVs, 100 towers) and "realistic"
/// (assets/scenarios/realistic.toml: the paper's with a LiPo pack, CC-CV, a drivetrain and wind).
std::vector<std::string> BuiltinScenarioNames();

/// Loads the built-in scenario `name` (a BuiltinScenarioNames() entry) with `overrides`. Throws
/// ScenarioError naming the built-in names for any other name.
Scenario LoadBuiltinScenario(const std::string& name, const std::vector<ScenarioOverride>& overrides = {});

/// What `uavsim run ARG` loads: the paper scenario for an empty `arg`, the built-in scenario of
/// that name unless a file of that name exists, else the file `arg`.
Scenario LoadScenarioArgument(const std::string& arg, const std::vector<ScenarioOverride>& overrides = {});

/// Loads scenario text (named `source_name` in messages) laid over the paper scenario.
Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<ScenarioOverride>& overrides = {});

}  // namespace uavsim::engine
