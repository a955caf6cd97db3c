#include "uavsim/engine/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "uavsim/engine/fork_join.h"
#include "uavsim/engine/physics_world.h"
#include "uavsim/engine/python_policy.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/reward.h"

namespace uavsim::engine {
namespace {

// Beyond these a state is not flight but a numerical blow-up: five times the tilt-limited top
// speed of any preset airframe, and a spin of 16 revolutions per second.
constexpr double kRunawaySpeedMps = 150.0;
constexpr double kRunawayRateRadps = 100.0;
// A trip point counts as reached within this distance and below this speed: tight enough that
// the vertical descent starts over the middle of a 1.5 m panel.
constexpr double kTripPointReachedM = 0.5;
constexpr double kTripPointSettledMps = 0.5;
// The last stretch of a descent onto a panel, flown at the landing speed [m].
constexpr double kFinalDescentM = 3.0;
// A returning UAV is back on its trajectory within this distance of its waypoint.
constexpr double kRejoinedM = 2.0;
// With charging.departure = "when_full", a tower's panels empty this far apart before the epoch's
// end, panel by panel, so UAVs on neighbouring panels never take off together (docs/model.md
// section 8, "Charging trips").
constexpr double kPanelStaggerS = 5.0;
// Region borders: a UAV hovering on a border jitters across it by millimetres; it must be this
// far into the next region before it counts as having entered it.
constexpr double kRegionHysteresisM = 1.0;
// A UAV farther than this from its target that closes less than kStallProgressM of it in
// kStallWindowS is stalled by a headwind (docs/model.md section 10, "Wind").
constexpr double kStallFarM = 20.0;
constexpr double kStallProgressM = 5.0;
constexpr double kStallWindowS = 30.0;
// Two UAVs apart this long after touching make a new collision when they touch again [s].
constexpr double kCollisionApartS = 1.0;
// The weight and reward of the objective every run reports, whatever its policy optimizes.
constexpr double kObjectiveEpsilon = 0.5;

// Fleets from this size up may share each step's per-UAV work between threads, where that pays;
// below it a loop costs less than handing half of it to another core (docs/model.md section 7,
// "Cost at scale").
constexpr int kParallelFromUavs = 200;
// At most this many threads: Bullet's serial part of a step bounds what more would bring.
constexpr unsigned kMaxThreads = 4;
// UAVs per range of a parallel loop: microseconds of work against a claim's fraction of one.
constexpr int kUavsPerRange = 32;

std::unique_ptr<ForkJoin> MakeForkJoin(const Scenario& s, int threads) {
  if (threads > 0) return std::make_unique<ForkJoin>(threads);
  if (s.uav_count() < kParallelFromUavs) return std::make_unique<ForkJoin>(1);
  return std::make_unique<ForkJoin>(static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, kMaxThreads)),
                                    ForkJoin::Sharing::kWherePays);
}

/// f(uav) for every UAV, split over `parallel`'s threads: f must touch nothing but that UAV.
template <class F>
void ForEachUav(ForkJoin& parallel, std::vector<UavState>& uavs, const F& f) {
  parallel.For(static_cast<int>(uavs.size()), kUavsPerRange, [&](int begin, int end) {
    for (int j = begin; j < end; ++j) f(uavs[j]);
  });
}

/// Whether an ECM battery has reached its reserve (charging.reserve_fraction of its capacity) or,
/// under load, its cut-off voltage: the UAV lands where it is. The paper's ideal store flies on
/// to empty (docs/model.md section 6, "Emergency landing").
bool AtReserve(const Scenario& s, const vehicles::Battery& b) {
  if (s.battery.model != vehicles::BatteryModel::kEcm) return false;
  return b.voltage_v < s.battery.cutoff_v || b.state_of_charge() <= s.charging.reserve_fraction;
}

bool Finite(const vehicles::BodyState& s) {
  return s.p_W.allFinite() && s.v_W.allFinite() && s.q_WB.coeffs().allFinite() && s.w_B.allFinite();
}

bool MotorsRunning(FlightMode mode) {
  return mode == FlightMode::kSurvey || mode == FlightMode::kTransit || mode == FlightMode::kEmergency;
}

std::unique_ptr<scheduler::Policy> MakeRunPolicy(const Scenario& s) {
  if (s.scheduling.policy == "none") return nullptr;
  return MakeAnyPolicy(s.scheduling.policy, s.scheduling.epsilon.value_or(scheduler::kPolicyDefaultEpsilon),
                       s.scheduling.reward, s.seed, s.scheduling.time_budget_s);
}

}  // namespace

bool Alive(FlightMode mode) { return mode != FlightMode::kDead && mode != FlightMode::kFalling; }

bool InService(FlightMode mode) {
  return Alive(mode) && mode != FlightMode::kEmergency && mode != FlightMode::kGrounded;
}

std::string_view DeathCauseName(DeathCause cause) {
  switch (cause) {
    case DeathCause::kNone: return "none";
    case DeathCause::kBattery: return "battery";
    case DeathCause::kCollision: return "collision";
    case DeathCause::kGroundImpact: return "ground_impact";
    case DeathCause::kNumericalFault: return "numerical_fault";
    case DeathCause::kUnstableControl: return "unstable_control";
  }
  return "?";
}

std::string_view ModeName(FlightMode mode) {
  switch (mode) {
    case FlightMode::kSurvey: return "survey";
    case FlightMode::kTransit: return "transit";
    case FlightMode::kLanded: return "landed";
    case FlightMode::kCharging: return "charging";
    case FlightMode::kFalling: return "falling";
    case FlightMode::kDead: return "dead";
    case FlightMode::kEmergency: return "emergency";
    case FlightMode::kGrounded: return "grounded";
  }
  return "?";
}

Simulation::Simulation(const Scenario& scenario, int threads)
    : Simulation(scenario, MakeRunPolicy(scenario), threads) {}

Simulation::Simulation(const Scenario& scenario, std::unique_ptr<scheduler::Policy> policy, int threads)
    : scenario_(scenario),
      power_model_(scenario.power, scenario.airframe.mass_kg * scenario.simulation.gravity_mps2),
      controller_(scenario.controller, scenario.airframe, scenario.simulation.gravity_mps2,
                  scenario.simulation.control_dt_s()),
      parallel_(MakeForkJoin(scenario, threads)),
      physics_(std::make_unique<PhysicsWorld>(scenario.simulation.gravity_mps2,
                                              scenario.simulation.physics_dt_s(), scenario.map,
                                              scenario.towers, parallel_.get())),
      policy_(std::move(policy)),
      events_(scenario.events, scenario.map.region_count(), scenario.seed) {
  const SimulationSpec& sim = scenario.simulation;
  control_every_ = sim.physics_hz / sim.control_hz;
  // A stable loop's attitude error is at most the largest step of its command, a reversal from one
  // tilt limit to the other, overshot by a degree; beyond that and a margin the loop is diverging
  // (docs/model.md section 4, "Stability").
  constexpr double kDeg = std::numbers::pi / 180.0;
  unstable_attitude_error_rad_ = std::max(90.0 * kDeg, 2.0 * scenario.controller.max_tilt_rad + 10.0 * kDeg);
  separation_ = Separation({.call_dt_s = sim.control_dt_s()});
  telemetry_every_ = sim.physics_hz / sim.telemetry_hz;
  epoch_every_ = std::llround(scenario.plan.epoch_s * sim.physics_hz);
  const double hover_speed = controller_.HoverRotorSpeed();
  for (int j = 0; j < scenario.uav_count(); ++j) {
    // UAVs start airborne at their first waypoint, rotors at hover speed, charged to initial_soc.
    UavState uav;
    uav.id = j;
    uav.films = !sensors::CamerasOf(scenario.sensors, j).empty();
    uav.body.p_W = scenario.plan.Waypoint(0, j);
    uav.battery = vehicles::Battery::At(scenario.battery, scenario.initial_soc);
    physics_->AddQuadrotor(scenario.airframe, uav.body);
    rotors_.emplace_back(scenario.airframe, sim.physics_dt_s());
    rotors_.back().SetSpeeds({hover_speed, hover_speed, hover_speed, hover_speed});
    uav.thrust_n = rotors_.back().TotalThrust();
    uavs_.push_back(uav);
  }
  if (!scenario.weather.calm()) {
    for (const UavState& uav : uavs_) winds_.emplace_back(scenario.weather, scenario.seed, uav.id);
  }
  // The epoch model's constants, handed to every snapshot.
  power_figures_ = PowerFiguresOf();
  if (scenario.scheduling.flown_trips) {
    trip_overhead_s_ = TripOverheadS();
    charge_limit_w_ = ChargeLimitCurve();
  }
  targets_.resize(uavs_.size());
  settlements_.resize(uavs_.size(), Settlement::kNone);
  for (const world::TowerSpec& t : scenario.towers) {
    towers_.push_back({t.id, 0, 0, std::vector<int>(t.panels, -1)});
  }
}

Simulation::~Simulation() = default;

int Simulation::uavs_alive() const {
  int alive = 0;
  for (const UavState& u : uavs_) alive += u.mode != FlightMode::kDead;
  return alive;
}

int Simulation::deaths(DeathCause cause) const {
  return static_cast<int>(
      std::count_if(uavs_.begin(), uavs_.end(), [cause](const UavState& u) { return u.death_cause == cause; }));
}

std::string DeathsText(const Simulation& sim) {
  std::vector<std::pair<int, DeathCause>> counts;
  for (const DeathCause cause : kDeathCauses) {
    if (const int n = sim.deaths(cause)) counts.emplace_back(-n, cause);
  }
  std::stable_sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string text;
  for (const auto& [n, cause] : counts) {
    text += (text.empty() ? "" : ", ") + std::to_string(-n) + " " + std::string(DeathCauseName(cause));
  }
  return text;
}

double Simulation::first_death_s() const {
  double first = -1.0;
  for (const UavState& u : uavs_) {
    if (u.death_time_s >= 0.0 && (first < 0.0 || u.death_time_s < first)) first = u.death_time_s;
  }
  return first;
}

// --- Epochs and scheduling ------------------------------------------------------------------

double Simulation::ExpectedFrames(int uav, int epoch, int now_epoch, const Eigen::Vector3d& from) const {
  // Over its waypoint a UAV makes one content on arrival and one every period until the epoch
  // ends; each has the frames of the region's state, whose distribution the event chain forecasts.
  // A UAV without a camera makes none.
  if (!uavs_[static_cast<size_t>(uav)].films) return 0.0;
  const Eigen::Vector3d w = scenario_.plan.Waypoint(epoch, uav);
  const int region = scenario_.map.RegionAt(w.head<2>());
  if (region < 0) return 0.0;
  const double hover_s = std::max(scenario_.plan.epoch_s - (w - from).norm() / scenario_.cruise_speed_mps, 0.0);
  const double contents = 1.0 + std::floor(hover_s / scenario_.content.period_s);
  const world::StateDistribution p = events_.Forecast(region, epoch - now_epoch);
  double frames = 0.0;
  for (int s = 0; s < world::kRegionStateCount; ++s) frames += p[s] * scenario_.content.frames[s];
  return contents * frames;
}

scheduler::PowerFigures Simulation::PowerFiguresOf() const {
  const auto stored_w = [this](double rotor_w) {
    return scenario_.battery.StoredPower(scenario_.drivetrain.Electrical(rotor_w));
  };
  scheduler::PowerFigures p;
  p.hover_w = stored_w(power_model_.HoverPower());
  p.cruise_w = stored_w(power_model_.Power(scenario_.cruise_speed_mps));
  p.wind_xy_mps = scenario_.weather.wind_mps.head<2>();
  if (p.still_air()) return p;
  // The fastest level flight through the air: where the drag takes all the horizontal force the
  // tilt limit leaves, c2 V^2 + c1 V = m g tan(tilt).
  const vehicles::QuadrotorSpec& a = scenario_.airframe;
  const double force = a.mass_kg * scenario_.simulation.gravity_mps2 * std::tan(scenario_.controller.max_tilt_rad);
  const double c1 = a.drag_linear.x(), c2 = a.drag_quadratic.x();
  p.max_airspeed_mps = c2 > 0.0 ? (std::sqrt(c1 * c1 + 4.0 * c2 * force) - c1) / (2.0 * c2) : force / c1;
  for (int v = 0; v <= static_cast<int>(std::ceil(p.max_airspeed_mps)); ++v) {
    p.by_airspeed_w.push_back(stored_w(power_model_.Power(v)));
  }
  return p;
}

double Simulation::TripOverheadS() const {
  // Beyond its straight legs a trip brakes to the approach point and after the panel accelerates
  // away (v / a_max each), descends the approach height (the last 3 m at the landing speed),
  // climbs it again, and leaves its panel the return margin early (docs/scheduler.md section 3).
  const ChargingSpec& c = scenario_.charging;
  const vehicles::ControllerSpec& k = scenario_.controller;
  const double braking_s = 2.0 * scenario_.cruise_speed_mps / k.max_accel_mps2;
  const double descent_s = (c.approach_height_m - kFinalDescentM) / k.max_climb_mps + kFinalDescentM / c.landing_speed_mps;
  const double climb_s = c.approach_height_m / k.max_climb_mps;
  const double margin_s = c.departure == scheduler::Departure::kInTime ? c.return_margin_s : 0.0;
  return braking_s + descent_s + climb_s + margin_s;
}

std::vector<double> Simulation::ChargeLimitCurve() const {
  // CC-CV on the ECM, steadily: the current is the CC limit, or what holds the terminals at the
  // knee with the RC pair settled, OCV + I (R0 + R1) = V_cv, and none below the cut-off; the
  // store gains OCV I. The constant profile takes the panel's power whole: no limit.
  const vehicles::BatterySpec& b = scenario_.battery;
  const vehicles::ChargerSpec& c = scenario_.charging.charger;
  if (b.model != vehicles::BatteryModel::kEcm || c.profile != vehicles::ChargingProfile::kCccv) return {};
  constexpr int kPoints = 21;
  std::vector<double> limit;
  for (int k = 0; k < kPoints; ++k) {
    // The state of charge that stores this fraction of the capacity, by bisection.
    const double target = b.capacity_j() * k / (kPoints - 1);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) (b.EnergyAt(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
    const double ocv = b.circuit.Ocv(0.5 * (lo + hi));
    const double by_voltage = (c.cv_voltage_v - ocv) / (b.circuit.r0_ohm + b.circuit.r1_ohm);
    const double current = std::min(c.cc_current_a, by_voltage);
    limit.push_back(by_voltage < c.cc_current_a && current < c.cutoff_current_a ? 0.0 : ocv * std::max(current, 0.0));
  }
  return limit;
}

scheduler::State Simulation::Snapshot(int epoch) const {
  scheduler::State state;
  state.epoch_s = scenario_.plan.epoch_s;
  state.cruise_speed_mps = scenario_.cruise_speed_mps;
  state.reserve_fraction = scenario_.charging.reserve_fraction;
  state.departure = scenario_.charging.departure;
  state.power = power_figures_;
  state.trip_overhead_s = trip_overhead_s_;
  state.charge_limit_w = charge_limit_w_;
  for (size_t i = 0; i < towers_.size(); ++i) {
    const world::TowerSpec& spec = scenario_.towers[i];
    scheduler::TowerSnapshot t;
    t.id = spec.id;
    t.panel_xyz = {spec.base_xy_m.x(), spec.base_xy_m.y(), spec.PanelTop(0).z()};
    t.panels = spec.panels;
    t.data_frames = towers_[i].frames;
    t.tx_power_w = spec.tx_power_w;
    t.eta_t = spec.eta_t;
    state.towers.push_back(t);
  }
  const int epochs = scenario_.plan.epochs();
  for (const UavState& u : uavs_) {
    scheduler::UavSnapshot s;
    s.id = u.id;
    s.xyz = u.body.p_W;
    s.next_waypoint_xyz = scenario_.plan.Waypoint(std::min(epoch, epochs - 1), u.id);
    s.energy_j = u.battery.energy_j;
    s.capacity_j = u.battery.capacity_j;
    s.eta_u = scenario_.eta_u;
    s.buffer_frames = u.buffer_frames;
    s.alive = InService(u.mode);
    Eigen::Vector3d from = u.body.p_W;
    for (int k = epoch; k < epochs; ++k) {
      if (k > epoch) s.later_waypoints_xyz.push_back(scenario_.plan.Waypoint(k, u.id));
      s.expected_frames_per_epoch.push_back(ExpectedFrames(u.id, k, epoch, from));
      from = scenario_.plan.Waypoint(k, u.id);
    }
    state.uavs.push_back(s);
  }
  return state;
}

bool Simulation::EpochDue() const {
  return tick_ % epoch_every_ == 0 && tick_ / epoch_every_ < scenario_.plan.epochs();
}

const scheduler::State& Simulation::BeginDueEpoch() {
  if (!EpochDue()) throw std::logic_error("BeginDueEpoch: no epoch begins at the next step");
  if (!pending_) OpenEpoch(static_cast<int>(tick_ / epoch_every_));
  return pending_->state;
}

void Simulation::OpenEpoch(int epoch) {
  if (epoch > 0) events_.Advance();
  region_history_.push_back(events_.states());
  // Every panel is free for the new decision. Trips should end within their epoch; one that is
  // late ends here: one not yet landed turns back to its trajectory, a returning UAV's way back is
  // now its survey leg, a climbing one flies on without holding its panel, and a UAV still on its
  // panel takes off unless the decision sends it to the same tower (below).
  for (UavState& uav : uavs_) {
    ReleasePanel(uav);
    if (uav.trip.phase != TripPhase::kNone && uav.trip.phase != TripPhase::kOnPanel &&
        uav.trip.phase != TripPhase::kClimbing) {
      uav.trip = {};
      uav.mode = FlightMode::kSurvey;
    }
  }

  pending_.emplace();
  pending_->epoch = epoch;
  pending_->t_s = time_s();
  pending_->state = Snapshot(epoch);
}

void Simulation::DecideEpoch() {
  DecisionRecord record = std::move(*pending_);
  pending_.reset();
  const int epoch = record.epoch;
  if (policy_) {
    // Timed for the record only: the decision itself depends on the state alone.
    const auto start = std::chrono::steady_clock::now();
    record.decision = policy_->Decide(record.state);
    record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } else {
    const scheduler::RewardTerms r = scheduler::Reward(
        record.state, scheduler::Predict(record.state, {}), kObjectiveEpsilon, scheduler::RewardKind::kNormalized);
    record.decision.reward = r.reward;
    record.decision.r_data = r.r_data;
    record.decision.r_power = r.r_power;
    record.decision.solver = "none";
  }
  // A UAV on a panel of the tower it is matched to again keeps its panel and stays; any other on
  // a panel takes off, and if it is matched elsewhere it first lifts straight up off its panel, so
  // it never flies across the neighbouring panels at their height.
  std::vector<const scheduler::Assignment*> moving;
  for (const scheduler::Assignment& a : record.decision.matching) {
    UavState& uav = uavs_[a.uav];
    if (uav.trip.phase == TripPhase::kOnPanel && uav.trip.tower == a.tower) {
      towers_[a.tower].panel_uav[uav.trip.panel] = uav.id;
      uav.trip.depart_s = DepartureTime(uav);
      uav.trip.epoch = epoch;
    } else {
      moving.push_back(&a);
    }
  }
  for (UavState& uav : uavs_) {
    if (uav.trip.phase == TripPhase::kOnPanel && towers_[uav.trip.tower].panel_uav[uav.trip.panel] != uav.id) {
      TakeOff(uav);
    }
  }
  for (const scheduler::Assignment* a : moving) StartTrip(a->uav, a->tower);
  decisions_.push_back(std::move(record));
}

void Simulation::StartTrip(int uav_id, int tower_id) {
  UavState& uav = uavs_[uav_id];
  TowerState& tower = towers_[tower_id];
  const auto free_panel = std::find(tower.panel_uav.begin(), tower.panel_uav.end(), -1);
  // The matching respects panel counts, and every panel was freed or kept by its UAV.
  if (free_panel == tower.panel_uav.end()) throw std::logic_error("scheduler over-filled a tower");
  *free_panel = uav.id;
  const bool lifting = uav.trip.phase == TripPhase::kClimbing;
  const Eigen::Vector3d lift_to = lifting ? ApproachPoint(uav) : Eigen::Vector3d::Zero();
  uav.trip = {lifting ? TripPhase::kLifting : TripPhase::kOutbound, tower_id,
              static_cast<int>(free_panel - tower.panel_uav.begin()), 0.0, lift_to,
              scenario_.plan.EpochAt(time_s())};
  uav.mode = FlightMode::kTransit;
  uav.region = -1;
}

// --- Control ---------------------------------------------------------------------------------

Eigen::Vector3d Simulation::PanelTop(const ChargingTrip& trip) const {
  return scenario_.towers[trip.tower].PanelTop(trip.panel);
}

Eigen::Vector3d Simulation::ApproachPoint(const UavState& uav) const {
  // With a layer each, a UAV approaches at its own height, its survey layer's offset above the
  // lowest layer, so two trips crossing on their way to or from towers never share an altitude;
  // all of them stay below the survey layers, so no trip crosses a surveying UAV's altitude near a
  // tower. With shared layers, two UAVs bound for one tower may share a layer but never a panel,
  // so each panel has its own approach height, a layer spacing above the previous panel's
  // (docs/model.md section 2, "Altitude layers and separation").
  double offset_m = 0.0;
  if (scenario_.airspace.shared_layers) {
    offset_m = uav.trip.panel * scenario_.airspace.layer_spacing_m;
  } else {
    const std::vector<double>& layers = scenario_.plan.altitude_m;
    offset_m = layers[uav.id] - *std::min_element(layers.begin(), layers.end());
  }
  return PanelTop(uav.trip) + Eigen::Vector3d(0, 0, scenario_.charging.approach_height_m + offset_m);
}

double Simulation::ReturnFlightTime(const UavState& uav, int epoch) const {
  // Climb to the approach point, then fly to the waypoint: horizontally at cruise speed plus the
  // time lost accelerating and braking (v / a_max), or climbing, whichever takes longer.
  const vehicles::ControllerSpec& c = scenario_.controller;
  const Eigen::Vector3d approach = ApproachPoint(uav);
  const Eigen::Vector3d w = scenario_.plan.Waypoint(epoch, uav.id);
  const double climb_s = (approach.z() - PanelTop(uav.trip).z()) / c.max_climb_mps;
  const double cruise_s = std::max((w - approach).head<2>().norm() / scenario_.cruise_speed_mps +
                                       scenario_.cruise_speed_mps / c.max_accel_mps2,
                                   std::abs(w.z() - approach.z()) / c.max_climb_mps);
  return climb_s + cruise_s + scenario_.charging.return_margin_s;
}

vehicles::FlightTarget Simulation::TripTarget(UavState& uav, int epoch) {
  vehicles::FlightTarget target;
  const Eigen::Vector3d waypoint = scenario_.plan.Waypoint(epoch, uav.id);
  if (uav.trip.phase == TripPhase::kNone) {
    target.position_W = waypoint;
    return target;
  }
  const Eigen::Vector3d panel = PanelTop(uav.trip);
  const Eigen::Vector3d approach = ApproachPoint(uav);
  const bool at_approach = (uav.body.p_W - approach).norm() < kTripPointReachedM &&
                           uav.body.v_W.norm() < kTripPointSettledMps;
  switch (uav.trip.phase) {
    case TripPhase::kLifting:
      if ((uav.body.p_W - uav.trip.lift_to_W).norm() < kTripPointReachedM) uav.trip.phase = TripPhase::kOutbound;
      break;
    case TripPhase::kOutbound:
      if (at_approach) uav.trip.phase = TripPhase::kDescending;
      break;
    case TripPhase::kClimbing:
      if (at_approach) {
        ReleasePanel(uav);
        // A way back that starts in a later epoch than the trip's is that epoch's survey leg.
        if (epoch > uav.trip.epoch) {
          uav.trip = {};
          uav.mode = FlightMode::kSurvey;
        } else {
          uav.trip.phase = TripPhase::kReturning;
        }
      }
      break;
    case TripPhase::kReturning:
      if ((uav.body.p_W - waypoint).norm() < kRejoinedM) {
        uav.trip = {};
        uav.mode = FlightMode::kSurvey;
      }
      break;
    default:
      break;
  }
  switch (uav.trip.phase) {
    case TripPhase::kLifting:
      target.position_W = uav.trip.lift_to_W;
      break;
    case TripPhase::kOutbound:
    case TripPhase::kClimbing:
      target.position_W = approach;
      break;
    case TripPhase::kDescending:
      // Aim below the surface so the descent speed holds until the hull touches the panel; the
      // last few metres at the landing speed.
      target.position_W = panel - Eigen::Vector3d(0, 0, 1.0);
      if (uav.body.p_W.z() - panel.z() < kFinalDescentM) {
        target.max_vertical_mps = scenario_.charging.landing_speed_mps;
      }
      break;
    default:
      target.position_W = waypoint;
  }
  return target;
}

int Simulation::SurveyedRegion(const UavState& uav) const {
  const Eigen::Vector2d xy = uav.body.p_W.head<2>();
  const int region = scenario_.map.RegionAt(xy);
  if (uav.region < 0 || region == uav.region) return region;
  const Eigen::Vector2d centre = scenario_.map.RegionCentre(uav.region);
  const double half = 0.5 * scenario_.map.region_size_m() + kRegionHysteresisM;
  const bool still_near = std::abs(xy.x() - centre.x()) <= half && std::abs(xy.y() - centre.y()) <= half;
  return still_near ? uav.region : region;
}

void Simulation::Survey(UavState& uav) {
  const double t = time_s();
  const int region = SurveyedRegion(uav);
  const bool entered = region != uav.region;
  uav.region = region;
  if (region < 0 || !uav.films) return;
  if (!entered && t - uav.last_content_s < scenario_.content.period_s - 1e-9) return;
  world::Content c;
  c.id = static_cast<int>(contents_.size());
  c.uav = uav.id;
  c.region = region;
  c.state = events_.state(region);
  c.t_s = t;
  c.frames = scenario_.content.frames[static_cast<int>(c.state)];
  c.p_W = uav.body.p_W;
  c.q_WB = uav.body.q_WB;
  contents_.push_back(c);
  uav.buffer.push_back(c.id);
  uav.buffer_frames += c.frames;
  uav.last_content_s = t;
}

const std::vector<Eigen::Vector2d>* Simulation::SeparationSteering() {
  if (!scenario_.airspace.shared_layers) return nullptr;
  separation_input_.resize(uavs_.size());
  for (const UavState& uav : uavs_) {
    // A UAV on the vertical leg above its panel keeps its column: the others steer around it.
    const bool vertical_leg = uav.trip.phase == TripPhase::kDescending || uav.trip.phase == TripPhase::kClimbing ||
                              uav.mode == FlightMode::kEmergency;
    separation_input_[uav.id] = {uav.body.p_W, uav.body.v_W, MotorsRunning(uav.mode), !vertical_leg};
  }
  const std::vector<Eigen::Vector2d>& steer = separation_.Steer(separation_input_);
  separation_conflicts_ += separation_.conflicts();
  return &steer;
}

void Simulation::ControlTick() {
  const int epoch = scenario_.plan.EpochAt(time_s());
  const std::vector<Eigen::Vector2d>* steer = SeparationSteering();
  // Take-offs and trip targets touch panels and the physics world, and captures append contents:
  // both in id order. Between them each controller reads and writes its own UAV only, on any
  // thread. A trip target leaves the motors as they were, so the same UAVs fly in all three loops.
  for (UavState& uav : uavs_) {
    if (uav.trip.phase == TripPhase::kOnPanel && LeavesPanel(uav)) TakeOff(uav);
    if (!MotorsRunning(uav.mode)) continue;
    targets_[uav.id] = uav.mode == FlightMode::kEmergency ? EmergencyTarget(uav) : TripTarget(uav, epoch);
    if (steer) targets_[uav.id].steer_W = (*steer)[uav.id];
  }
  ForEachUav(*parallel_, uavs_, [this](UavState& uav) {
    if (MotorsRunning(uav.mode)) rotors_[uav.id].Command(controller_.Update(targets_[uav.id], uav.body, uav.control));
  });

  for (UavState& uav : uavs_) {
    // A loop that diverges in flight: the UAV is out of control, and is written off where it is
    // (docs/model.md section 4, "Stability").
    if (MotorsRunning(uav.mode) && uav.control.attitude_error_rad > unstable_attitude_error_rad_) {
      Kill(uav, DeathCause::kUnstableControl);
    } else if (uav.mode == FlightMode::kSurvey) {
      Survey(uav);
    }
  }
}

// --- Physics step ----------------------------------------------------------------------------

void Simulation::Step() {
  if (EpochDue()) {
    BeginDueEpoch();
    DecideEpoch();
  }
  if (tick_ % control_every_ == 0) ControlTick();
  // A UAV's rotors and wrench touch its own rotor set and body only.
  // A UAV's wind, rotors and wrench touch its own sampler, rotor set and body only. The wind
  // blows on UAVs in the air, one on a panel or on the ground is sheltered, and it is sampled at
  // the control rate: the turbulence's shortest time scale, L_w / V, is seconds (docs/model.md
  // section 10, "Wind").
  const bool wind_tick = !winds_.empty() && tick_ % control_every_ == 0;
  ForEachUav(*parallel_, uavs_, [this, wind_tick](UavState& uav) {
    if (!physics_->HasBody(uav.id)) return;
    if (!MotorsRunning(uav.mode) && uav.mode != FlightMode::kFalling) {
      uav.wind_W.setZero();
    } else if (wind_tick) {
      uav.wind_W = winds_[uav.id].Step(scenario_.simulation.control_dt_s(), uav.body.p_W.z(),
                                       (uav.body.v_W - uav.wind_W).norm());
    }
    physics_->ApplyWrench(uav.id, rotors_[uav.id].Step(uav.body, uav.wind_W));
  });
  physics_->Step();
  ++tick_;
  for (const std::pair<int, int>& pair : physics_->NewUavCollisions()) {
    // Bodies resting on each other make and break contact every few steps: one collision per
    // pair until they have been apart for a second.
    const auto [a, b] = pair;
    const auto same_pair = [&pair](const UavCollision& c) { return c.uav_a == pair.first && c.uav_b == pair.second; };
    const auto last = std::find_if(collisions_.rbegin(), collisions_.rend(), same_pair);
    if (last == collisions_.rend() || time_s() - last->last_contact_s > kCollisionApartS) {
      collisions_.push_back({time_s(), a, b, time_s()});
    } else {
      last->last_contact_s = time_s();
    }
  }
  // Each UAV's own update on any thread, then what touches shared state (faults, panels, towers,
  // contents, the physics world) in id order: the order a serial loop gives it.
  ForEachUav(*parallel_, uavs_, [this](UavState& uav) {
    settlements_[uav.id] = physics_->HasBody(uav.id) ? AfterStep(uav) : Settlement::kNone;
  });
  for (UavState& uav : uavs_) {
    if (settlements_[uav.id] != Settlement::kNone) Settle(uav, settlements_[uav.id]);
    if (uav.trip.phase == TripPhase::kOnPanel && !uav.buffer.empty()) Upload(uav);
  }
  if (tick_ % scenario_.simulation.physics_hz == 0) CheckProgress();
  if (tick_ % epoch_every_ == 0 && tick_ / epoch_every_ <= scenario_.plan.epochs()) {
    ScoreEpoch(static_cast<int>(tick_ / epoch_every_) - 1);
  }
}

void Simulation::CheckProgress() {
  const double t = time_s();
  for (UavState& uav : uavs_) {
    const bool flying_to = uav.mode == FlightMode::kSurvey || uav.mode == FlightMode::kTransit;
    const double d = (targets_[uav.id].position_W - uav.body.p_W).head<2>().norm();
    if (!flying_to || d < kStallFarM) {
      uav.progress_check_s = -1.0;
      uav.stalled = false;
      continue;
    }
    if (uav.progress_check_s < 0.0) {
      uav.progress_check_s = t;
      uav.progress_distance_m = d;
    } else if (t - uav.progress_check_s >= kStallWindowS) {
      const bool made_way = d < uav.progress_distance_m - kStallProgressM;
      if (!made_way && !uav.stalled) stalls_.push_back({t, uav.id, d, uav.wind_W});
      uav.stalled = !made_way;
      uav.progress_check_s = t;
      uav.progress_distance_m = d;
    }
  }
}

void Simulation::ScoreEpoch(int epoch) {
  // The common objective of the realized state at the epoch's end: what the prediction would
  // have been, had it been perfect. Dead UAVs count 0 and their storage is lost.
  const scheduler::State state = Snapshot(epoch);
  epoch_objectives_.push_back(
      scheduler::Reward(state, scheduler::Realized(state), kObjectiveEpsilon, scheduler::RewardKind::kNormalized).reward);
  // The epoch's prediction of every UAV that lived through it, against its flight.
  const DecisionRecord& d = decisions_.back();
  if (d.epoch != epoch) return;
  const scheduler::Prediction predicted = scheduler::Predict(d.state, d.decision.matching);
  for (size_t j = 0; j < state.uavs.size(); ++j) {
    if (!d.state.uavs[j].alive || !state.uavs[j].alive) continue;
    const bool scheduled = std::any_of(d.decision.matching.begin(), d.decision.matching.end(),
                                       [&](const scheduler::Assignment& a) { return a.uav == state.uavs[j].id; });
    prediction_errors_.push_back(
        {epoch, state.uavs[j].id, scheduled, predicted.energy_j[j], state.uavs[j].energy_j, state.uavs[j].capacity_j});
  }
}

Simulation::Settlement Simulation::AfterStep(UavState& uav) {
  const double dt = scenario_.simulation.physics_dt_s();
  const vehicles::BodyState previous = uav.body;
  uav.pre_step_speed_mps = previous.v_W.norm();
  uav.body = physics_->State(uav.id);
  if (!Finite(uav.body) || uav.body.v_W.norm() > kRunawaySpeedMps ||
      uav.body.w_B.norm() > kRunawayRateRadps) {
    const Settlement fault = Finite(uav.body) ? Settlement::kRunawayState : Settlement::kNonFiniteState;
    uav.body = previous;
    return fault;
  }
  uav.distance_m += (uav.body.p_W - previous.p_W).norm();

  uav.thrust_n = rotors_[uav.id].TotalThrust();
  if (MotorsRunning(uav.mode)) {
    // The power model is fed the velocity through the air (docs/model.md section 10, "Wind").
    const Eigen::Vector3d air = uav.body.v_W - uav.wind_W;
    const double v = air.head<2>().norm();
    const double rotor_w = scenario_.thrust_coupled_power
                               ? power_model_.PowerAtThrust(v, uav.thrust_n) + power_model_.ClimbPower(air.z())
                               : power_model_.Power(v);
    uav.power_w = scenario_.drivetrain.Electrical(rotor_w);
    uav.battery.Draw(scenario_.battery, uav.power_w, dt);
    if (uav.battery.empty()) {
      rotors_[uav.id].Stop();
      return Settlement::kBatteryEmpty;
    }
    if (uav.mode != FlightMode::kEmergency && AtReserve(scenario_, uav.battery)) return Settlement::kEmergency;
  } else if (uav.trip.phase == TripPhase::kOnPanel) {
    // Wireless charging at P_tx eta_T eta_U times the coupling of the landing, by the charging
    // profile; the avionics may draw (docs/model.md section 8, "Charging profiles").
    uav.power_w = 0.0;
    const world::TowerSpec& tower = scenario_.towers[uav.trip.tower];
    const double supply_w = tower.tx_power_w * tower.eta_t * scenario_.eta_u * uav.trip.coupling;
    const double before = uav.battery.energy_j;
    uav.trip.charged =
        scenario_.charging.charger.Step(scenario_.battery, uav.battery, supply_w, scenario_.battery.avionics_w, dt,
                                        uav.trip.charged);
    uav.charged_j += uav.battery.energy_j - before;
    uav.mode = uav.trip.charged ? FlightMode::kLanded : FlightMode::kCharging;
  } else {
    // Falling or grounded: nothing is drawn, and the ECM's RC pair relaxes.
    uav.power_w = 0.0;
    uav.battery.Draw(scenario_.battery, 0.0, dt);
  }
  return ContactSettlement(uav);
}

Simulation::Settlement Simulation::ContactSettlement(const UavState& uav) const {
  if (uav.mode == FlightMode::kGrounded) return Settlement::kNone;
  const Contact contact = physics_->LastTouch(uav.id).contact;
  if (contact == Contact::kTower && uav.trip.phase == TripPhase::kDescending) return Settlement::kLand;
  // An emergency descent ends on whatever it comes down on: the ground, a tower, or near the
  // ground a UAV already down there.
  if (uav.mode == FlightMode::kEmergency &&
      (contact == Contact::kGround || contact == Contact::kTower ||
       (contact == Contact::kUav && uav.body.p_W.z() < kFinalDescentM))) {
    return Settlement::kGroundLanding;
  }
  // Touching the ground is the end of the vehicle, and so is a falling UAV hitting anything: a
  // tower, or a UAV below it (which flies on, its collision recorded).
  if (contact == Contact::kGround || (contact != Contact::kNone && uav.mode == FlightMode::kFalling)) {
    return Settlement::kKill;
  }
  return Settlement::kNone;
}

void Simulation::Settle(UavState& uav, Settlement settlement) {
  switch (settlement) {
    case Settlement::kNone:
      return;
    case Settlement::kNonFiniteState:
    case Settlement::kRunawayState:
      faults_.push_back(
          {time_s(), uav.id, settlement == Settlement::kRunawayState ? "runaway state" : "non-finite state"});
      Kill(uav, DeathCause::kNumericalFault);
      return;
    case Settlement::kBatteryEmpty:
      // The motors stopped in AfterStep; the UAV falls from this step on, and a contact in this
      // step already ends it (it has no trip left to land from).
      ReleasePanel(uav);
      uav.trip = {};
      uav.mode = FlightMode::kFalling;
      if (ContactSettlement(uav) == Settlement::kKill) KillByContact(uav);
      return;
    case Settlement::kEmergency:
      // Any trip ends, and the contents stay on board (docs/model.md section 6, "Emergency landing").
      ReleasePanel(uav);
      uav.trip = {};
      uav.mode = FlightMode::kEmergency;
      uav.emergency_xy_m = uav.body.p_W.head<2>();
      uav.control = {};
      ++emergency_landings_;
      return;
    case Settlement::kGroundLanding:
      rotors_[uav.id].Stop();
      physics_->SetResting(uav.id, true);
      uav.control = {};
      uav.mode = FlightMode::kGrounded;
      return;
    case Settlement::kLand:
      Land(uav);
      return;
    case Settlement::kKill:
      KillByContact(uav);
      return;
  }
}

void Simulation::Land(UavState& uav) {
  rotors_[uav.id].Stop();
  physics_->SetResting(uav.id, true);  // a still body on a panel costs Bullet nothing once asleep
  uav.control = {};
  uav.trip.phase = TripPhase::kOnPanel;
  uav.mode = FlightMode::kCharging;
  ++uav.charging_sessions;
  uav.trip.coupling = scenario_.charging.charger.Coupling((uav.body.p_W - PanelTop(uav.trip)).head<2>().norm());
  uav.trip.charged = false;
  uav.trip.depart_s = DepartureTime(uav);
  uav.uploaded_bytes = 0.0;
  // Without a timed link every content on board is uploaded at once (docs/model.md section 8,
  // "Charging trips"); with one, Upload sends them step by step.
  if (scenario_.towers[uav.trip.tower].upload_mbps) return;
  TowerState& tower = towers_[uav.trip.tower];
  for (int id : uav.buffer) Deliver(tower, id);
  uav.buffer.clear();
  uav.buffer_frames = 0;
}

void Simulation::Deliver(TowerState& tower, int id) {
  world::Content& c = contents_[id];
  c.tower = tower.id;
  c.delivered_t_s = time_s();
  tower.frames += c.frames;
  ++tower.contents;
}

void Simulation::Upload(UavState& uav) {
  const std::optional<double>& mbps = scenario_.towers[uav.trip.tower].upload_mbps;
  if (!mbps) return;
  // The link sends contents whole, in the order they were captured (docs/model.md section 8,
  // "Uploads"); what one step sends beyond a content's end goes on to the next.
  uav.uploaded_bytes += *mbps * 1e6 / 8.0 * scenario_.simulation.physics_dt_s();
  TowerState& tower = towers_[uav.trip.tower];
  size_t sent = 0;
  for (; sent < uav.buffer.size(); ++sent) {
    const world::Content& c = contents_[uav.buffer[sent]];
    const double bytes = c.frames * scenario_.content.bytes_per_frame;
    if (uav.uploaded_bytes < bytes) break;
    uav.uploaded_bytes -= bytes;
    uav.buffer_frames -= c.frames;
    Deliver(tower, uav.buffer[sent]);
  }
  uav.buffer.erase(uav.buffer.begin(), uav.buffer.begin() + static_cast<std::ptrdiff_t>(sent));
  if (uav.buffer.empty()) uav.uploaded_bytes = 0.0;
}

vehicles::FlightTarget Simulation::EmergencyTarget(const UavState& uav) const {
  // Aim below the ground so the descent speed holds to the touch, as onto a panel.
  vehicles::FlightTarget target;
  target.position_W = {uav.emergency_xy_m.x(), uav.emergency_xy_m.y(), -1.0};
  if (uav.body.p_W.z() < kFinalDescentM) target.max_vertical_mps = scenario_.charging.landing_speed_mps;
  return target;
}

double Simulation::DepartureTime(const UavState& uav) const {
  // In time to be back at the waypoint by the end of the epoch, or with "when_full" at the end of
  // the epoch, panel by panel, unless the battery is full before (LeavesPanel).
  const int epoch = scenario_.plan.EpochAt(time_s());
  const double epoch_end = (epoch + 1) * scenario_.plan.epoch_s;
  const double before_end_s = scenario_.charging.departure == scheduler::Departure::kWhenFull
                                  ? uav.trip.panel * kPanelStaggerS
                                  : ReturnFlightTime(uav, epoch);
  return std::max(time_s(), epoch_end - before_end_s);
}

bool Simulation::LeavesPanel(const UavState& uav) const {
  if (time_s() >= uav.trip.depart_s) return true;
  return scenario_.charging.departure == scheduler::Departure::kWhenFull && uav.mode == FlightMode::kLanded;
}

void Simulation::TakeOff(UavState& uav) {
  physics_->SetResting(uav.id, false);
  uav.uploaded_bytes = 0.0;  // a content cut off is sent again whole at the next panel
  uav.trip.phase = TripPhase::kClimbing;
  uav.mode = FlightMode::kTransit;
  uav.control = {};
}

void Simulation::ReleasePanel(UavState& uav) {
  if (uav.trip.tower < 0 || uav.trip.panel < 0) return;
  // The trip keeps its panel index: the way back still starts above it.
  int& holder = towers_[uav.trip.tower].panel_uav[uav.trip.panel];
  if (holder == uav.id) holder = -1;
}

void Simulation::KillByContact(UavState& uav) {
  const PhysicsWorld::Touch touch = physics_->LastTouch(uav.id);
  switch (touch.contact) {
    case Contact::kGround: uav.struck = "ground"; break;
    case Contact::kTower: uav.struck = "tower " + std::to_string(touch.id); break;
    case Contact::kUav: uav.struck = "uav " + std::to_string(touch.id); break;
    case Contact::kNone: break;
  }
  uav.impact_speed_mps = uav.pre_step_speed_mps;
  const bool fell = uav.mode == FlightMode::kFalling;
  Kill(uav, !fell ? DeathCause::kGroundImpact
                  : touch.contact == Contact::kGround ? DeathCause::kBattery : DeathCause::kCollision);
}

void Simulation::Kill(UavState& uav, DeathCause cause) {
  uav.death_cause = cause;
  ReleasePanel(uav);
  uav.trip = {};
  uav.mode = FlightMode::kDead;
  uav.death_time_s = time_s();
  uav.power_w = 0.0;
  uav.thrust_n = 0.0;
  rotors_[uav.id].Stop();
  physics_->RemoveBody(uav.id);
}

std::int64_t Simulation::TickAt(double t_s) const {
  return static_cast<std::int64_t>(std::floor(t_s * scenario_.simulation.physics_hz + 1e-9));
}

void Simulation::RunUntil(double t_s) {
  const std::int64_t end_tick = TickAt(t_s);
  while (tick_ < end_tick) Step();
}

}  // namespace uavsim::engine
