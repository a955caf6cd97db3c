#include "uavsim/vehicles/rotor_power_model.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace uavsim::vehicles {
namespace {

// The paper's Table "Specification of UAV model" (DJI Phantom 4 Pro, after Zeng et al. 2019).
RotorPowerParams PrintedTable() {
  RotorPowerParams p;
  p.profile_drag_coeff = 0.012;
  p.air_density_kgpm3 = 1.225;
  p.rotor_solidity = 0.05;
  p.rotor_disc_area_m2 = 0.503;  // printed; pi R^2 = 0.50265, within the 0.5 % check
  p.blade_angular_velocity_radps = 300.0;
  p.rotor_radius_m = 0.4;
  p.induced_power_factor = 0.1;
  p.fuselage_drag_ratio = 0.6;
  p.tip_speed_mps = 120.0;  // printed as Omega R^2; Omega R = 120 m/s is what the model needs
  return p;
}

// Compares a printed derived parameter with its definition; 0.5 % covers the table's rounding
// to two or three significant digits (A: 0.07 %, s: 0.05 %, d_0: 0.07 %).
void CheckDerived(const char* name, double given, double derived, const char* formula) {
  constexpr double kRelTol = 5e-3;
  if (!(std::abs(given - derived) <= kRelTol * std::abs(derived))) {
    std::ostringstream msg;
    msg << "power." << name << " = " << given << " disagrees with " << formula << " = " << derived
        << " by more than 0.5 %";
    throw std::invalid_argument(msg.str());
  }
}

void CheckPositive(const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream msg;
    msg << "power." << name << " = " << value << " is out of range; allowed: a finite value > 0";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

std::vector<std::string> RotorPowerPresetNames() { return {"default", "paper-printed", "zeng2019"}; }

RotorPowerParams RotorPowerPreset(std::string_view name) {
  RotorPowerParams p = PrintedTable();
  p.preset = std::string(name);
  if (name == "default") {
    // W = m g of the simulated body; v_0 from momentum theory, consistent with P_i.
    p.weight_n = 0.0;
    p.induced_velocity_rule = InducedVelocityRule::kDerived;
  } else if (name == "paper-printed") {
    p.weight_n = 0.0;
    p.induced_velocity_rule = InducedVelocityRule::kPrinted;
    p.induced_velocity_mps = 4.03;
  } else if (name == "zeng2019") {
    // Zeng, Xu, Zhang (2019), "Energy minimization for wireless communication with rotary-wing
    // UAV": W = 20 N, v_0 = 4.03 m/s.
    p.weight_n = 20.0;
    p.induced_velocity_rule = InducedVelocityRule::kPrinted;
    p.induced_velocity_mps = 4.03;
  } else {
    std::ostringstream msg;
    msg << "unknown power preset '" << name << "'; allowed:";
    for (const auto& n : RotorPowerPresetNames()) msg << ' ' << n;
    throw std::invalid_argument(msg.str());
  }
  return p;
}

RotorPowerModel::RotorPowerModel(const RotorPowerParams& params, double body_weight_n)
    : params_(params) {
  CheckPositive("profile_drag_coeff", params.profile_drag_coeff);
  CheckPositive("air_density_kgpm3", params.air_density_kgpm3);
  CheckPositive("rotor_solidity", params.rotor_solidity);
  CheckPositive("rotor_disc_area_m2", params.rotor_disc_area_m2);
  CheckPositive("blade_angular_velocity_radps", params.blade_angular_velocity_radps);
  CheckPositive("rotor_radius_m", params.rotor_radius_m);
  CheckPositive("tip_speed_mps", params.tip_speed_mps);
  CheckPositive("fuselage_drag_ratio", params.fuselage_drag_ratio);
  if (!(params.induced_power_factor >= 0.0)) {
    throw std::invalid_argument("power.induced_power_factor must be >= 0");
  }

  const double radius = params.rotor_radius_m;
  constexpr double kBlades = 4.0;  // Phantom 4: the solidity formula's b
  CheckDerived("rotor_disc_area_m2", params.rotor_disc_area_m2, std::numbers::pi * radius * radius,
               "pi R^2");
  CheckDerived("tip_speed_mps", params.tip_speed_mps, params.blade_angular_velocity_radps * radius,
               "Omega R");
  CheckDerived("rotor_solidity", params.rotor_solidity, 0.0157 * kBlades / (std::numbers::pi * radius),
               "0.0157 b / (pi R)");
  CheckDerived("fuselage_drag_ratio", params.fuselage_drag_ratio,
               0.0151 / (params.rotor_solidity * params.rotor_disc_area_m2), "0.0151 / (s A)");

  body_weight_n_ = body_weight_n;
  weight_n_ = params.weight_n > 0.0 ? params.weight_n : body_weight_n;
  CheckPositive("weight_n", weight_n_);

  const double rho = params.air_density_kgpm3;
  const double s = params.rotor_solidity;
  const double area = params.rotor_disc_area_m2;
  const double omega_r = params.blade_angular_velocity_radps * radius;
  blade_profile_power_w_ = params.profile_drag_coeff / 8.0 * rho * s * area * omega_r * omega_r * omega_r;
  induced_power_w_ =
      (1.0 + params.induced_power_factor) * std::pow(weight_n_, 1.5) / std::sqrt(2.0 * rho * area);
  induced_velocity_mps_ = params.induced_velocity_rule == InducedVelocityRule::kDerived
                              ? std::sqrt(weight_n_ / (2.0 * rho * area))
                              : params.induced_velocity_mps;
  CheckPositive("induced_velocity_mps", induced_velocity_mps_);
  parasite_coeff_ = 0.5 * params.fuselage_drag_ratio * rho * s * area;
}

double RotorPowerModel::Evaluate(double v, double induced_power_w, double v0) const {
  const double v2 = v * v;
  const double v0_2 = v0 * v0;
  const double tip2 = params_.tip_speed_mps * params_.tip_speed_mps;
  const double blade = blade_profile_power_w_ * (1.0 + 3.0 * v2 / tip2);
  const double induced =
      induced_power_w * std::sqrt(std::sqrt(1.0 + v2 * v2 / (4.0 * v0_2 * v0_2)) - v2 / (2.0 * v0_2));
  const double parasite = parasite_coeff_ * v2 * v;
  return blade + induced + parasite;
}

double RotorPowerModel::Power(double speed_mps) const {
  return Evaluate(speed_mps, induced_power_w_, induced_velocity_mps_);
}

double RotorPowerModel::PowerAtThrust(double speed_mps, double thrust_n) const {
  // Induced power scales as T^(3/2); a derived v_0 follows sqrt(T) as momentum theory says.
  const double ratio = std::max(thrust_n, 0.0) / weight_n_;
  const double induced_power_w = induced_power_w_ * std::pow(ratio, 1.5);
  const double v0 = params_.induced_velocity_rule == InducedVelocityRule::kDerived
                        ? induced_velocity_mps_ * std::sqrt(ratio)
                        : induced_velocity_mps_;
  if (v0 <= 0.0) return Evaluate(speed_mps, 0.0, induced_velocity_mps_);
  return Evaluate(speed_mps, induced_power_w, v0);
}

double RotorPowerModel::MinimumPowerSpeed() const {
  // P(V) is unimodal on [0, 40] m/s for every preset (induced power falls, parasite rises).
  const double inv_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0;
  double hi = 40.0;
  while (hi - lo > 1e-9) {
    const double a = hi - inv_phi * (hi - lo);
    const double b = lo + inv_phi * (hi - lo);
    if (Power(a) < Power(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace uavsim::vehicles
