// Flight battery: an energy store drained by propulsion power while airborne (docs/model.md
// section 6, "Battery").
#pragma once

namespace uavsim::vehicles {

/// Constant battery description.
struct BatterySpec {
  double capacity_mah = 0.0;  ///< [mAh]
  double voltage_v = 0.0;     ///< [V]
  double avionics_w = 0.0;    ///< load drawn while landed with motors stopped [W]

  /// Capacity E [J] = mAh * 3.6 * V (5,870 mAh x 17.4 V = 367,697 J).
  double capacity_j() const { return capacity_mah * 3.6 * voltage_v; }
};

/// Evolving battery state.
struct Battery {
  double energy_j = 0.0;    ///< remaining energy e [J], in [0, capacity_j]
  double capacity_j = 0.0;  ///< E [J]

  static Battery Full(const BatterySpec& spec) { return {spec.capacity_j(), spec.capacity_j()}; }

  double state_of_charge() const { return capacity_j > 0.0 ? energy_j / capacity_j : 0.0; }
  bool empty() const { return energy_j <= 0.0; }

  /// Draws `power_w` for `dt_s`; the energy is clipped at zero.
  void Drain(double power_w, double dt_s) {
    energy_j -= power_w * dt_s;
    if (energy_j < 0.0) energy_j = 0.0;
  }
};

}  // namespace uavsim::vehicles
