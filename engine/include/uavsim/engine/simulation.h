// The simulation clock and step order. One physics tick:
//   1. on a control tick, every flying UAV's controller turns its target into rotor commands;
//   2. every UAV's rotors advance their motor lag and give a wrench, applied to its body;
//   3. Bullet takes one fixed step;
//   4. every UAV reads its new state back: propulsion power from the horizontal speed drains the
//      battery, an empty battery stops the motors, a contact while falling ends the UAV, and a
//      non-finite or runaway state is recorded as a numerical fault.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavsim/engine/scenario.h"
#include "uavsim/vehicles/battery.h"
#include "uavsim/vehicles/body_state.h"
#include "uavsim/vehicles/flight_controller.h"
#include "uavsim/vehicles/quadrotor.h"
#include "uavsim/vehicles/rotor_power_model.h"

namespace uavsim::engine {

class PhysicsWorld;

enum class FlightMode {
  kSurvey,    ///< on its own trajectory: flying to or hovering at its waypoint
  kTransit,   ///< flying to or from a tower
  kLanded,    ///< on a panel, motors stopped
  kCharging,  ///< on a panel, charging
  kFalling,   ///< battery empty, motors stopped, airborne
  kDead,      ///< on the ground after a fall, or removed after a numerical fault
};
std::string_view ModeName(FlightMode mode);

/// Evolving state of one UAV, copyable.
struct UavState {
  int id = 0;
  vehicles::BodyState body;
  vehicles::Battery battery;
  vehicles::ControllerState control;
  FlightMode mode = FlightMode::kSurvey;
  double power_w = 0.0;       ///< propulsion power drawn in the last step [W]
  double thrust_n = 0.0;      ///< total rotor thrust in the last step [N]
  double distance_m = 0.0;    ///< path flown [m]
  double death_time_s = -1.0; ///< when it became dead, or -1
};

/// A state that went non-finite or ran away, caught and handled by taking the UAV out.
struct NumericalFault {
  double t_s = 0.0;
  int uav = 0;
  std::string what;
};

class Simulation {
 public:
  explicit Simulation(const Scenario& scenario);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one physics tick.
  void Step();
  /// Steps until the clock reaches `t_s` (rounded down to whole ticks).
  void RunUntil(double t_s);

  double time_s() const { return static_cast<double>(tick_) / scenario_.simulation.physics_hz; }
  std::int64_t tick() const { return tick_; }
  /// True right after a step that lands on a telemetry sample time (and at t = 0).
  bool TelemetryDue() const { return tick_ % telemetry_every_ == 0; }

  const Scenario& scenario() const { return scenario_; }
  const vehicles::RotorPowerModel& power_model() const { return power_model_; }
  const std::vector<UavState>& uavs() const { return uavs_; }
  int uavs_alive() const;
  /// Earliest death, or a negative value if every UAV lives.
  double first_death_s() const;
  int uav_collisions() const { return uav_collisions_; }
  const std::vector<NumericalFault>& numerical_faults() const { return faults_; }

  /// The rotor set of UAV j (tests read rotor speeds; scenarios never need it).
  const vehicles::RotorSet& rotors(int uav) const { return rotors_[uav]; }

 private:
  void ControlTick();
  void AfterStep(UavState& uav);
  void Kill(UavState& uav);

  Scenario scenario_;
  vehicles::RotorPowerModel power_model_;
  vehicles::FlightController controller_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::vector<UavState> uavs_;
  std::vector<vehicles::RotorSet> rotors_;
  std::vector<NumericalFault> faults_;
  std::int64_t tick_ = 0;
  int control_every_ = 1;
  int telemetry_every_ = 1;
  int uav_collisions_ = 0;
};

}  // namespace uavsim::engine
