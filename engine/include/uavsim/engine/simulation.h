// The simulation clock and step order. One physics tick:
//   1. at an epoch boundary: regions change state, the policy decides a matching of UAVs to
//      tower panels, and matched UAVs start their charging trips;
//   2. on a control tick, every flying UAV's controller turns its target (its waypoint, or the
//      next point of its charging trip, steered aside by the separation rule where UAVs share
//      layers) into rotor commands, and surveying UAVs capture content;
//      a UAV on a panel takes off when its departure time comes;
//   3. every UAV's rotors advance their motor lag and give a wrench, applied to its body;
//   4. Bullet takes one fixed step;
//   5. every UAV reads its new state back: propulsion power from the horizontal speed drains the
//      battery (an empty battery stops the motors; an ECM battery at its reserve or cut-off starts
//      an emergency landing), a UAV on a panel charges and uploads, a descending UAV that touches
//      its panel lands, a contact while falling ends the UAV, and a non-finite or runaway state is
//      recorded as a numerical fault.
// In a large fleet the per-UAV work of steps 2, 3 and 5 runs on several threads, and what it does
// to shared state is done after it in id order: the same bits as one thread (docs/model.md
// section 7, "Cost at scale").
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/separation.h"
#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/state.h"
#include "uavsim/vehicles/battery.h"
#include "uavsim/vehicles/body_state.h"
#include "uavsim/vehicles/flight_controller.h"
#include "uavsim/vehicles/quadrotor.h"
#include "uavsim/vehicles/rotor_power_model.h"
#include "uavsim/world/content.h"
#include "uavsim/world/region_events.h"
#include "uavsim/world/weather.h"

namespace uavsim::engine {

class ForkJoin;
class PhysicsWorld;

enum class FlightMode {
  kSurvey,    ///< on its own trajectory: flying to or hovering at its waypoint
  kTransit,   ///< flying to or from a tower
  kLanded,    ///< on a panel, motors stopped, battery full
  kCharging,  ///< on a panel, charging
  kFalling,   ///< battery empty, motors stopped, airborne
  kDead,      ///< on the ground after a fall, or removed after a numerical fault
  kEmergency, ///< the ECM battery at its reserve or cut-off: descending to land where it is
  kGrounded,  ///< landed where it was after an emergency, motors stopped, out of service
};
std::string_view ModeName(FlightMode mode);
/// Whether a UAV in `mode` is alive: neither falling nor dead.
bool Alive(FlightMode mode);
/// Whether a UAV in `mode` can be scheduled: alive and not down after an emergency.
bool InService(FlightMode mode);

/// Why a UAV died (docs/model.md section 7, "Deaths").
enum class DeathCause : std::uint8_t {
  kNone,
  kBattery,          ///< its battery emptied in flight and it fell to the ground
  kCollision,        ///< it fell onto a tower or another UAV
  kGroundImpact,     ///< it struck the ground under power
  kNumericalFault,   ///< its state went non-finite or ran away (numerical_faults)
  kUnstableControl,  ///< its attitude error grew beyond what a stable loop shows
};
inline constexpr DeathCause kDeathCauses[] = {DeathCause::kBattery, DeathCause::kCollision, DeathCause::kGroundImpact,
                                              DeathCause::kNumericalFault, DeathCause::kUnstableControl};
/// As summary.json writes it: "battery", "collision", "ground_impact", ...
std::string_view DeathCauseName(DeathCause cause);

/// Where a UAV is in its charging trip.
enum class TripPhase {
  kNone,        ///< not on a trip
  kLifting,     ///< straight up off the panel it left at the decision, before flying outbound
  kOutbound,    ///< to the approach point above its panel
  kDescending,  ///< straight down onto the panel at the landing speed
  kOnPanel,     ///< landed: uploads on arrival, charges until departure
  kClimbing,    ///< straight up to the approach point
  kReturning,   ///< to its waypoint
};

struct ChargingTrip {
  TripPhase phase = TripPhase::kNone;
  int tower = -1;
  int panel = -1;
  double depart_s = 0.0;  ///< take-off time, set on landing [s]
  Eigen::Vector3d lift_to_W = Eigen::Vector3d::Zero();  ///< kLifting's end: above the panel left [m]
  int epoch = -1;  ///< the epoch whose decision started the trip, or kept the UAV on its panel
  double coupling = 1.0;  ///< on the panel: the share of its power received, by the landing offset
  bool charged = false;   ///< on the panel: charging has ended (full, or the CC-CV cut-off)
};

/// Evolving state of one UAV, copyable.
struct UavState {
  int id = 0;
  vehicles::BodyState body;
  vehicles::Battery battery;
  vehicles::ControllerState control;
  FlightMode mode = FlightMode::kSurvey;
  ChargingTrip trip;
  double power_w = 0.0;        ///< the battery's power in flight, last step: the drivetrain's draw for the rotors [W]
  double thrust_n = 0.0;       ///< total rotor thrust in the last step [N]
  double distance_m = 0.0;     ///< path flown [m]
  double death_time_s = -1.0;  ///< when it became dead, or -1
  DeathCause death_cause = DeathCause::kNone;
  std::string struck;          ///< a death by impact: what it struck, "ground", "tower 2" or "uav 5"
  double impact_speed_mps = 0.0;  ///< a death by impact: its speed before the step that struck [m/s]
  double pre_step_speed_mps = 0.0;  ///< its speed before the last physics step [m/s]
  double charged_j = 0.0;      ///< energy received from panels [J]
  int charging_sessions = 0;   ///< landings on a panel
  bool films = true;           ///< carries a camera ([[sensors]]): only then it captures contents
  int region = -1;             ///< region being surveyed, -1 when none
  double last_content_s = 0.0; ///< time of its last content [s]
  std::vector<int> buffer;     ///< ids of the contents on board
  int buffer_frames = 0;       ///< frames of those contents
  double uploaded_bytes = 0.0; ///< on a panel with a timed link: sent of the first content on board [B]
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  ///< the wind at the UAV in the last step [m/s]
  double progress_check_s = -1.0;  ///< when its distance to its target was last checked, or -1 [s]
  double progress_distance_m = 0.0;  ///< that distance [m]
  bool stalled = false;             ///< making no way to its target, reported once (HeadwindStall)
  Eigen::Vector2d emergency_xy_m = Eigen::Vector2d::Zero();  ///< where an emergency landing comes down
};

/// Evolving state of one tower.
struct TowerState {
  int id = 0;
  int frames = 0;               ///< d_i, frames received
  int contents = 0;             ///< contents received
  std::vector<int> panel_uav;   ///< UAV on (or bound for) each panel, -1 if free
};

/// A state that went non-finite or ran away, caught and handled by taking the UAV out.
struct NumericalFault {
  double t_s = 0.0;
  int uav = 0;
  std::string what;
};

/// A UAV that makes no way to a target it flies to: a headwind beyond what it can fly against
/// (docs/model.md section 10, "Wind").
struct HeadwindStall {
  double t_s = 0.0;
  int uav = 0;
  double distance_m = 0.0;  ///< from its target, horizontally [m]
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  ///< the wind it met [m/s]
};

/// What an epoch's decision predicted a UAV's energy would be at the epoch's end, against what
/// the flight left it (docs/scheduler.md section 3, "How close the prediction comes").
struct PredictionError {
  int epoch = 0;  ///< 0-based
  int uav = 0;
  bool scheduled = false;  ///< the decision sent it to a tower
  double predicted_j = 0.0;
  double realised_j = 0.0;
  double capacity_j = 0.0;
  double fraction() const { return (predicted_j - realised_j) / capacity_j; }
};

/// Two UAVs touching: recorded when the contact begins.
struct UavCollision {
  double t_s = 0.0;
  int uav_a = 0;
  int uav_b = 0;
  double last_contact_s = 0.0;  ///< contacts within a second of each other are one collision
};

/// One epoch's decision, with the state it was taken in.
struct DecisionRecord {
  int epoch = 0;  ///< 0-based
  double t_s = 0.0;
  scheduler::State state;
  scheduler::Decision decision;
  double wall_s = 0.0;  ///< wall time the policy took to decide [s]
};

class Simulation;
/// The dead by cause, most first: "4 unstable_control, 1 battery"; empty when none died.
std::string DeathsText(const Simulation& sim);

class Simulation {
 public:
  /// `threads` share each step's per-UAV work and Bullet's per-body passes (docs/model.md section
  /// 7, "Cost at scale"); 0 picks one for small fleets, and for large ones the cores, used while
  /// sharing makes the run faster. Every count gives the same bits.
  explicit Simulation(const Scenario& scenario, int threads = 0);
  /// The same, deciding every epoch with `policy` instead of the scenario's (null: no charging, as
  /// "none"): a policy from outside the scheduler, such as one written in Python (docs/python.md).
  Simulation(const Scenario& scenario, std::unique_ptr<scheduler::Policy> policy, int threads = 0);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one physics tick.
  void Step();
  /// Steps until the clock reaches `t_s` (rounded down to whole ticks: TickAt).
  void RunUntil(double t_s);
  /// The tick at which the clock reaches `t_s`, rounded down to whole ticks.
  std::int64_t TickAt(double t_s) const;

  double time_s() const { return static_cast<double>(tick_) / scenario_.simulation.physics_hz; }
  std::int64_t tick() const { return tick_; }
  /// True right after a step that lands on a telemetry sample time (and at t = 0).
  bool TelemetryDue() const { return tick_ % telemetry_every_ == 0; }

  const Scenario& scenario() const { return scenario_; }
  const vehicles::RotorPowerModel& power_model() const { return power_model_; }
  const std::vector<UavState>& uavs() const { return uavs_; }
  const std::vector<TowerState>& towers() const { return towers_; }
  const std::vector<world::Content>& contents() const { return contents_; }
  const std::vector<DecisionRecord>& decisions() const { return decisions_; }
  /// Region states of every epoch that has begun: region_history()[k][r].
  const std::vector<std::vector<world::RegionState>>& region_history() const { return region_history_; }
  /// Region states now: the current epoch's, or before the first step the first epoch's.
  const std::vector<world::RegionState>& region_states() const { return events_.states(); }
  /// The normalized objective (epsilon 0.5) of the realized state at the end of each epoch.
  const std::vector<double>& epoch_objectives() const { return epoch_objectives_; }
  int uavs_alive() const;
  /// UAVs dead of `cause`.
  int deaths(DeathCause cause) const;
  /// Earliest death, or a negative value if every UAV lives.
  double first_death_s() const;
  const std::vector<UavCollision>& uav_collisions() const { return collisions_; }
  const std::vector<NumericalFault>& numerical_faults() const { return faults_; }
  /// Emergency landings begun: ECM batteries that reached their reserve or cut-off in flight.
  int emergency_landings() const { return emergency_landings_; }
  /// Every UAV alive through an epoch, that epoch's prediction of its energy against the flight's.
  const std::vector<PredictionError>& prediction_errors() const { return prediction_errors_; }
  /// UAVs that made no way to their target for 30 s, each once until it makes way again.
  const std::vector<HeadwindStall>& headwind_stalls() const { return stalls_; }
  /// Conflicts the separation rule resolved, summed over control ticks (a pair in conflict for a
  /// second at 48 Hz counts 48); 0 when every UAV has a layer of its own.
  std::int64_t separation_conflicts() const { return separation_conflicts_; }

  /// The scheduler's snapshot for 0-based epoch `epoch`, taken now.
  scheduler::State Snapshot(int epoch) const;

  /// Whether the next Step begins an epoch, whose decision the policy then takes.
  bool EpochDue() const;
  /// Begins the epoch that is due (EpochDue must hold), as the next Step would: its regions
  /// change and every panel is freed. Returns the state its decision is taken in, which the next
  /// Step gives the policy: so a caller sees the state before the policy decides (the Python
  /// scheduling environment, docs/python.md). Calling it again before that Step returns the same.
  const scheduler::State& BeginDueEpoch();

 private:
  friend class SimulationTestHook;  ///< reaches in to inject faults (tests/support/simulation_hook.h)

  /// The due epoch's start up to its decision: regions, panels and the state, into pending_.
  void OpenEpoch(int epoch);
  /// The pending epoch's decision by the policy, and the trips it starts.
  void DecideEpoch();
  void ScoreEpoch(int epoch);
  void ControlTick();
  /// This control tick's steering of each UAV, or null when UAVs do not share layers.
  const std::vector<Eigen::Vector2d>* SeparationSteering();
  vehicles::FlightTarget TripTarget(UavState& uav, int epoch);
  void Survey(UavState& uav);
  int SurveyedRegion(const UavState& uav) const;
  /// What a UAV's update after a physics step leaves to be done on shared state, in id order.
  enum class Settlement : std::uint8_t {
    kNone,
    kNonFiniteState,
    kRunawayState,
    kBatteryEmpty,
    kEmergency,  ///< the battery at its reserve or cut-off: land where it is
    kLand,
    kGroundLanding,  ///< an emergency descent touched down
    kKill,
  };
  /// The update of `uav`'s own state after a physics step; safe on any thread, for any UAV at once.
  Settlement AfterStep(UavState& uav);
  Settlement ContactSettlement(const UavState& uav) const;
  /// The rest of AfterStep: faults, panels, uploads and the physics world's bodies.
  void Settle(UavState& uav, Settlement settlement);
  void Land(UavState& uav);
  /// The content `id` reaches the tower `tower`.
  void Deliver(TowerState& tower, int id);
  /// One step of a landed UAV's timed upload (towers.upload_mbps): contents reach the tower one
  /// by one as their bytes are sent.
  void Upload(UavState& uav);
  /// Once a second: records the UAVs that make no way to their targets (HeadwindStall).
  void CheckProgress();
  /// The scheduler's power figures: at hover and cruise, and in a wind by airspeed.
  scheduler::PowerFigures PowerFiguresOf() const;
  /// The flown trip's time beyond its straight legs and the panel (scheduler.trip_model "flown").
  double TripOverheadS() const;
  /// The flown trip's charge limit by stored-energy fraction; empty for the constant profile.
  std::vector<double> ChargeLimitCurve() const;
  /// The target of an emergency descent: straight down, the last metres at the landing speed.
  vehicles::FlightTarget EmergencyTarget(const UavState& uav) const;
  /// When a UAV that is on its panel now takes off, by `charging.departure`.
  double DepartureTime(const UavState& uav) const;
  /// Gives UAV `uav_id` a panel of tower `tower` for a trip decided at an epoch boundary.
  void StartTrip(int uav_id, int tower);
  /// Whether a UAV on its panel takes off at this control tick (`charging.departure`).
  bool LeavesPanel(const UavState& uav) const;
  void TakeOff(UavState& uav);
  void ReleasePanel(UavState& uav);
  void Kill(UavState& uav, DeathCause cause);
  /// A contact that ends the UAV: a fall ends on what it struck, a powered UAV on the ground.
  void KillByContact(UavState& uav);
  Eigen::Vector3d PanelTop(const ChargingTrip& trip) const;
  Eigen::Vector3d ApproachPoint(const UavState& uav) const;
  double ReturnFlightTime(const UavState& uav, int epoch) const;
  double ExpectedFrames(int uav, int epoch, int now_epoch, const Eigen::Vector3d& from) const;

  Scenario scenario_;
  vehicles::RotorPowerModel power_model_;
  vehicles::FlightController controller_;
  std::unique_ptr<ForkJoin> parallel_;  ///< before physics_, which uses it
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<scheduler::Policy> policy_;  ///< null for "none"
  world::RegionEvents events_;
  std::vector<UavState> uavs_;
  std::vector<vehicles::RotorSet> rotors_;
  std::vector<vehicles::FlightTarget> targets_;  ///< this control tick's, by UAV id
  std::vector<Settlement> settlements_;           ///< this step's, by UAV id
  std::vector<TowerState> towers_;
  std::vector<world::Content> contents_;
  std::vector<DecisionRecord> decisions_;
  std::optional<DecisionRecord> pending_;  ///< the begun epoch's, until its decision is taken
  std::vector<std::vector<world::RegionState>> region_history_;
  std::vector<double> epoch_objectives_;
  std::vector<NumericalFault> faults_;
  std::int64_t tick_ = 0;
  int control_every_ = 1;
  int telemetry_every_ = 1;
  std::int64_t epoch_every_ = 1;
  std::vector<UavCollision> collisions_;
  Separation separation_;
  std::vector<SeparationInput> separation_input_;
  std::int64_t separation_conflicts_ = 0;
  double unstable_attitude_error_rad_ = 0.0;  ///< beyond it a loop is diverging (Stability)
  int emergency_landings_ = 0;
  std::vector<world::WindSampler> winds_;  ///< by UAV id; empty in still air
  std::vector<HeadwindStall> stalls_;
  std::vector<PredictionError> prediction_errors_;
  // The scheduler's constants of the scenario, in every snapshot: its power figures and, for the
  // flown trip, its overhead and charge limit (empty and 0 for the paper's trip).
  scheduler::PowerFigures power_figures_;
  double trip_overhead_s_ = 0.0;
  std::vector<double> charge_limit_w_;
};

}  // namespace uavsim::engine
