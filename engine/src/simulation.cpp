#include "uavsim/engine/simulation.h"

#include <cmath>

#include "uavsim/engine/physics_world.h"

namespace uavsim::engine {
namespace {

// Beyond these a state is not flight but a numerical blow-up: five times the tilt-limited top
// speed of any preset airframe, and a spin of 16 revolutions per second.
constexpr double kRunawaySpeedMps = 150.0;
constexpr double kRunawayRateRadps = 100.0;

bool Finite(const vehicles::BodyState& s) {
  return s.p_W.allFinite() && s.v_W.allFinite() && s.q_WB.coeffs().allFinite() && s.w_B.allFinite();
}

}  // namespace

std::string_view ModeName(FlightMode mode) {
  switch (mode) {
    case FlightMode::kSurvey: return "survey";
    case FlightMode::kTransit: return "transit";
    case FlightMode::kLanded: return "landed";
    case FlightMode::kCharging: return "charging";
    case FlightMode::kFalling: return "falling";
    case FlightMode::kDead: return "dead";
  }
  return "?";
}

Simulation::Simulation(const Scenario& scenario)
    : scenario_(scenario),
      power_model_(scenario.power, scenario.airframe.mass_kg * scenario.simulation.gravity_mps2),
      controller_(scenario.controller, scenario.airframe, scenario.simulation.gravity_mps2,
                  scenario.simulation.control_dt_s()),
      physics_(std::make_unique<PhysicsWorld>(scenario.simulation.gravity_mps2,
                                              scenario.simulation.physics_dt_s(), scenario.map,
                                              scenario.towers)) {
  const SimulationSpec& sim = scenario.simulation;
  control_every_ = sim.physics_hz / sim.control_hz;
  telemetry_every_ = sim.physics_hz / sim.telemetry_hz;
  const double hover_speed = controller_.HoverRotorSpeed();
  for (int j = 0; j < scenario.uav_count(); ++j) {
    // UAVs start airborne and fully charged at their first waypoint, rotors at hover speed.
    UavState uav;
    uav.id = j;
    uav.body.p_W = scenario.plan.Waypoint(0, j);
    uav.battery = vehicles::Battery::Full(scenario.battery);
    physics_->AddQuadrotor(scenario.airframe, uav.body);
    rotors_.emplace_back(scenario.airframe, sim.physics_dt_s());
    rotors_.back().SetSpeeds({hover_speed, hover_speed, hover_speed, hover_speed});
    uav.thrust_n = rotors_.back().TotalThrust();
    uavs_.push_back(uav);
  }
}

Simulation::~Simulation() = default;

int Simulation::uavs_alive() const {
  int alive = 0;
  for (const UavState& u : uavs_) alive += u.mode != FlightMode::kDead;
  return alive;
}

double Simulation::first_death_s() const {
  double first = -1.0;
  for (const UavState& u : uavs_) {
    if (u.death_time_s >= 0.0 && (first < 0.0 || u.death_time_s < first)) first = u.death_time_s;
  }
  return first;
}

void Simulation::ControlTick() {
  const int epoch = scenario_.plan.EpochAt(time_s());
  for (UavState& uav : uavs_) {
    if (uav.mode != FlightMode::kSurvey && uav.mode != FlightMode::kTransit) continue;
    vehicles::FlightTarget target;
    target.position_W = scenario_.plan.Waypoint(epoch, uav.id);
    rotors_[uav.id].Command(controller_.Update(target, uav.body, uav.control));
  }
}

void Simulation::Step() {
  if (tick_ % control_every_ == 0) ControlTick();
  for (UavState& uav : uavs_) {
    if (!physics_->HasBody(uav.id)) continue;
    physics_->ApplyWrench(uav.id, rotors_[uav.id].Step(uav.body));
  }
  physics_->Step();
  ++tick_;
  uav_collisions_ += physics_->NewUavCollisions();
  for (UavState& uav : uavs_) {
    if (physics_->HasBody(uav.id)) AfterStep(uav);
  }
}

void Simulation::AfterStep(UavState& uav) {
  const double dt = scenario_.simulation.physics_dt_s();
  const vehicles::BodyState previous = uav.body;
  uav.body = physics_->State(uav.id);
  if (!Finite(uav.body) || uav.body.v_W.norm() > kRunawaySpeedMps ||
      uav.body.w_B.norm() > kRunawayRateRadps) {
    faults_.push_back({time_s(), uav.id, Finite(uav.body) ? "runaway state" : "non-finite state"});
    uav.body = previous;
    Kill(uav);
    return;
  }
  uav.distance_m += (uav.body.p_W - previous.p_W).norm();

  const vehicles::RotorSet& rotors = rotors_[uav.id];
  uav.thrust_n = rotors.TotalThrust();
  const bool motors_running = uav.mode == FlightMode::kSurvey || uav.mode == FlightMode::kTransit;
  if (motors_running) {
    const double v = uav.body.horizontal_speed();
    uav.power_w = scenario_.thrust_coupled_power ? power_model_.PowerAtThrust(v, uav.thrust_n)
                                                 : power_model_.Power(v);
    uav.battery.Drain(uav.power_w, dt);
    if (uav.battery.empty()) {
      rotors_[uav.id].Stop();
      uav.mode = FlightMode::kFalling;
    }
  } else {
    // Motors stopped. On a panel the avionics may still draw a small load; falling or dead, nothing.
    const bool on_panel = uav.mode == FlightMode::kLanded || uav.mode == FlightMode::kCharging;
    uav.power_w = 0.0;
    if (on_panel) uav.battery.Drain(scenario_.battery.avionics_w, dt);
  }

  // Touching the ground or a tower other than by landing is the end of the vehicle.
  const Contact contact = physics_->LastContact(uav.id);
  if (contact == Contact::kGround || (contact == Contact::kTower && uav.mode == FlightMode::kFalling)) {
    Kill(uav);
  }
}

void Simulation::Kill(UavState& uav) {
  uav.mode = FlightMode::kDead;
  uav.death_time_s = time_s();
  uav.power_w = 0.0;
  uav.thrust_n = 0.0;
  rotors_[uav.id].Stop();
  physics_->RemoveBody(uav.id);
}

void Simulation::RunUntil(double t_s) {
  const auto end_tick = static_cast<std::int64_t>(std::floor(t_s * scenario_.simulation.physics_hz + 1e-9));
  while (tick_ < end_tick) Step();
}

}  // namespace uavsim::engine
