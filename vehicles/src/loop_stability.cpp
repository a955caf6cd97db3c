#include "uavsim/vehicles/loop_stability.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

namespace uavsim::vehicles {
namespace {

// The linearised states of one horizontal axis, from the inside out (docs/model.md section 4,
// "Stability"): the rotors' angular acceleration, which lags its command by the motor lag; the
// body rate; the tilt; the velocity; the velocity error's integral; the position. The last four
// are scaled by g, so the tilt is the horizontal acceleration it gives: gravity and inertia
// cancel out of the loops. Without motor lag the first state is the command itself.
enum State { kAccel, kRate, kTilt, kVelocity, kIntegral, kPosition, kStates };

/// The gains of the loops up to `loop`, the outer ones zero.
ControllerSpec ClosedUpTo(const ControllerSpec& spec, Loop loop) {
  ControllerSpec s = spec;
  if (loop < Loop::kAttitude) s.attitude_gain = 0.0;
  if (loop < Loop::kVelocity) s.velocity_gain = 0.0;
  if (loop < Loop::kVelocityIntegral) s.velocity_integral_gain = 0.0;
  if (loop < Loop::kPosition) s.position_gain = 0.0;
  return s;
}

/// One control tick of the closed loop, z_{k+1} = F z_k, over every state: the controller's
/// command held over the physics steps of the tick, each stepped as the simulation steps a UAV.
Eigen::MatrixXd TickMap(const ControllerSpec& s, const LoopTiming& timing) {
  // One physics step on the states and the held command (the last column): the motor lag's exact
  // step, whose new angular acceleration turns the body (semi-implicit Euler, as Bullet steps
  // it), while the force comes from the tilt the step began with.
  const double dt = timing.physics_dt_s;
  const double lag =
      timing.motor_time_constant_s > 0.0 ? 1.0 - std::exp(-dt / timing.motor_time_constant_s) : 1.0;
  const int input = kStates;
  Eigen::MatrixXd step = Eigen::MatrixXd::Identity(kStates + 1, kStates + 1);
  step(kAccel, kAccel) = 1.0 - lag;
  step(kAccel, input) = lag;
  step.row(kRate) += dt * step.row(kAccel);
  step.row(kTilt) += dt * step.row(kRate);
  step(kVelocity, kTilt) += dt;
  step.row(kPosition) += dt * step.row(kVelocity);
  const int steps = static_cast<int>(std::lround(timing.control_dt_s / dt));
  Eigen::MatrixXd held = Eigen::MatrixXd::Identity(kStates + 1, kStates + 1);
  for (int k = 0; k < steps; ++k) held = step * held;

  // The controller at a tick: v_cmd = -K_p x, a_cmd = K_v (v_cmd - v) + K_i I, the tilt command
  // a_cmd, the rate command K_att (a_cmd - g theta), the angular acceleration K_r (w_cmd - w).
  const double kr = s.rate_gain, ka = s.attitude_gain, kv = s.velocity_gain;
  Eigen::RowVectorXd command = Eigen::RowVectorXd::Zero(kStates);
  command(kRate) = -kr;
  command(kTilt) = -kr * ka;
  command(kVelocity) = -kr * ka * kv;
  command(kIntegral) = kr * ka * s.velocity_integral_gain;
  command(kPosition) = -kr * ka * kv * s.position_gain;
  Eigen::MatrixXd map =
      held.topLeftCorner(kStates, kStates) + held.topRightCorner(kStates, 1) * command;
  // The integral takes this tick's velocity error, v_cmd - v, after the command used it.
  map.row(kIntegral).setZero();
  map(kIntegral, kIntegral) = 1.0;
  map(kIntegral, kVelocity) = -timing.control_dt_s;
  map(kIntegral, kPosition) = -s.position_gain * timing.control_dt_s;
  return map;
}

/// The states the loops up to `loop` act on. The integral is none while its gain is zero: it would
/// then feed nothing back.
std::vector<int> StatesUpTo(const ControllerSpec& s, Loop loop) {
  const int last = static_cast<int>(loop) + kRate;
  std::vector<int> states;
  for (int k = kAccel; k <= last; ++k) {
    if (k != kIntegral || s.velocity_integral_gain > 0.0) states.push_back(k);
  }
  return states;
}

/// Each loop's gain, by the Loop it closes, with its `[controller]` key.
struct Gain {
  double ControllerSpec::*value;
  std::string_view name;
};
constexpr Gain kGains[kLoopCount] = {
    {&ControllerSpec::rate_gain, "rate_gain"},
    {&ControllerSpec::attitude_gain, "attitude_gain"},
    {&ControllerSpec::velocity_gain, "velocity_gain"},
    {&ControllerSpec::velocity_integral_gain, "velocity_integral_gain"},
    {&ControllerSpec::position_gain, "position_gain"}};

double& GainOf(ControllerSpec& s, Loop loop) {
  return s.*kGains[static_cast<int>(loop)].value;
}

}  // namespace

std::string_view GainName(Loop loop) {
  return kGains[static_cast<int>(loop)].name;
}

double SpectralRadius(const ControllerSpec& spec, Loop loop, const LoopTiming& timing) {
  const ControllerSpec s = ClosedUpTo(spec, loop);
  const Eigen::MatrixXd map = TickMap(s, timing);
  const std::vector<int> states = StatesUpTo(s, loop);
  const Eigen::MatrixXd block = map(states, states);
  return Eigen::EigenSolver<Eigen::MatrixXd>(block, false).eigenvalues().cwiseAbs().maxCoeff();
}

StabilityCheck CheckStability(const ControllerSpec& spec, const LoopTiming& timing) {
  for (int k = 0; k < kLoopCount; ++k) {
    const Loop loop = static_cast<Loop>(k);
    const double radius = SpectralRadius(spec, loop, timing);
    if (radius < 1.0) continue;
    // The bound: bisection between 0, where the loop is open and its states are marginal, and
    // the gain as given.
    ControllerSpec trial = spec;
    const double given = GainOf(trial, loop);
    double stable = 0.0, unstable = given;
    for (int i = 0; i < 60; ++i) {
      GainOf(trial, loop) = 0.5 * (stable + unstable);
      (SpectralRadius(trial, loop, timing) < 1.0 ? stable : unstable) = GainOf(trial, loop);
    }
    return {false, loop, given, stable, radius};
  }
  return {};
}

}  // namespace uavsim::vehicles
