// The paper's rotary-wing power equation written out by hand with its printed table (docs/model.md,
// "Rotary-wing power"), apart from vehicles/: the reference that the power model and the
// simulated battery drain are checked against.
#pragma once

#include <cmath>

namespace uavsim::testing {

inline constexpr double kHandAirDensity = 1.225;  // rho [kg/m^3]
inline constexpr double kHandDiscArea = 0.503;    // A [m^2]

/// v_0 = sqrt(W / (2 rho A)) [m/s]: momentum theory's hover induced velocity for thrust W [N].
inline double HandInducedVelocity(double weight_n) {
  return std::sqrt(weight_n / (2.0 * kHandAirDensity * kHandDiscArea));
}

/// P(V) [W] at horizontal speed v [m/s] for weight (or thrust) w [N] and induced velocity v0
/// [m/s], with delta = 0.012, s = 0.05, Omega = 300 rad/s, R = 0.4 m, k = 0.1, d_0 = 0.6 and
/// U_tip = 120 m/s.
inline double HandPower(double v, double w, double v0) {
  const double a = kHandDiscArea, rho = kHandAirDensity, r = 0.4, omega = 300.0, s = 0.05,
               delta = 0.012, k = 0.1, d0 = 0.6, u_tip = 120.0;
  const double p_o = delta / 8.0 * rho * s * a * std::pow(omega, 3) * std::pow(r, 3);
  const double p_i = (1.0 + k) * std::pow(w, 1.5) / std::sqrt(2.0 * rho * a);
  return p_o * (1.0 + 3.0 * v * v / (u_tip * u_tip)) +
         p_i * std::sqrt(std::sqrt(1.0 + std::pow(v, 4) / (4.0 * std::pow(v0, 4))) - v * v / (2.0 * v0 * v0)) +
         0.5 * d0 * rho * s * a * v * v * v;
}

}  // namespace uavsim::testing
