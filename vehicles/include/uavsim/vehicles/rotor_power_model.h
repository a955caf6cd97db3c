// Rotary-wing propulsion power of a UAV in level flight (paper §II-D, after Zeng et al. 2019).
//
//   P(V) = P_o (1 + 3 V^2 / U_tip^2)                                  blade profile
//        + P_i (sqrt(1 + V^4 / (4 v_0^4)) - V^2 / (2 v_0^2))^(1/2)    induced
//        + 1/2 d_0 rho s A V^3                                        parasite
//   P_o = delta / 8 rho s A Omega^3 R^3,   P_i = (1 + k) W^(3/2) / sqrt(2 rho A)
//
// V is the horizontal air speed [m/s]. The parameter sets are named presets; see docs/model.md for
// why the paper's printed table cannot be used as it stands.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace uavsim::vehicles {

/// How the mean rotor-induced velocity in hover v_0 is obtained.
enum class InducedVelocityRule {
  kDerived,  ///< v_0 = sqrt(W / (2 rho A)), momentum theory (consistent with P_i).
  kPrinted,  ///< v_0 taken as given (the paper prints 4.03 m/s).
};

/// Constant parameters of the rotary-wing power model. SI units.
struct RotorPowerParams {
  std::string preset;                       ///< Name the parameters came from.
  double profile_drag_coeff = 0.0;          ///< delta [-]
  double air_density_kgpm3 = 0.0;           ///< rho [kg/m^3]
  double rotor_solidity = 0.0;              ///< s [-]
  double rotor_disc_area_m2 = 0.0;          ///< A [m^2]
  double blade_angular_velocity_radps = 0;  ///< Omega [rad/s]
  double rotor_radius_m = 0.0;              ///< R [m]
  double induced_power_factor = 0.0;        ///< k, incremental correction to induced power [-]
  double fuselage_drag_ratio = 0.0;         ///< d_0 [-]
  double tip_speed_mps = 0.0;               ///< U_tip [m/s]
  double weight_n = 0.0;                    ///< W [N]; 0 means "m g of the simulated body".
  InducedVelocityRule induced_velocity_rule = InducedVelocityRule::kDerived;
  double induced_velocity_mps = 0.0;        ///< v_0 [m/s] when the rule is kPrinted.
};

/// Names of the built-in presets: "default", "paper-printed", "zeng2019".
std::vector<std::string> RotorPowerPresetNames();

/// The parameters of a named preset. Throws std::invalid_argument naming the allowed presets.
RotorPowerParams RotorPowerPreset(std::string_view name);

/// Evaluates P(V). Construction resolves W and v_0 and checks the derived parameters (A = pi R^2,
/// U_tip = Omega R, s = 0.0157 b / (pi R) with b = 4, d_0 = 0.0151 / (s A)) against the given ones,
/// throwing std::invalid_argument with both numbers when they disagree by more than 0.5 %.
class RotorPowerModel {
 public:
  /// `body_weight_n` is m g of the simulated body, used when params.weight_n is 0.
  RotorPowerModel(const RotorPowerParams& params, double body_weight_n);

  /// Power [W] at horizontal speed `speed_mps` with the model's weight W.
  double Power(double speed_mps) const;
  /// Power [W] with the weight replaced by the actual rotor thrust [N] (thrust-coupled mode).
  double PowerAtThrust(double speed_mps, double thrust_n) const;
  /// The work against gravity of a climb at `climb_mps` [W]: m g v_z while climbing, 0 in a
  /// descent (docs/model.md section 5, "Climbs and descents"); m g is the simulated body's.
  double ClimbPower(double climb_mps) const { return body_weight_n_ * std::max(climb_mps, 0.0); }

  double HoverPower() const { return Power(0.0); }
  /// Speed [m/s] of minimum power on [0, 40] m/s (golden-section search, 1e-9 m/s).
  double MinimumPowerSpeed() const;

  double blade_profile_power_w() const { return blade_profile_power_w_; }  ///< P_o
  double induced_power_w() const { return induced_power_w_; }              ///< P_i
  double induced_velocity_mps() const { return induced_velocity_mps_; }    ///< v_0
  double weight_n() const { return weight_n_; }                            ///< W
  const RotorPowerParams& params() const { return params_; }

 private:
  double Evaluate(double speed_mps, double induced_power_w, double induced_velocity_mps) const;

  RotorPowerParams params_;
  double body_weight_n_ = 0.0;
  double weight_n_ = 0.0;
  double blade_profile_power_w_ = 0.0;
  double induced_power_w_ = 0.0;
  double induced_velocity_mps_ = 0.0;
  double parasite_coeff_ = 0.0;  ///< 1/2 d_0 rho s A [kg/m]
};

}  // namespace uavsim::vehicles
