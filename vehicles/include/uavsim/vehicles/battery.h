// Flight battery (docs/model.md section 6, "Battery"): the paper's ideal energy store, or an
// equivalent circuit of a LiPo pack with an open-circuit voltage curve, a series resistance and
// one RC pair ("Equivalent circuit").
#pragma once

#include <string>
#include <vector>

namespace uavsim::vehicles {

enum class BatteryModel {
  kIdeal,  ///< an energy integrator at a constant voltage: the paper's
  kEcm,    ///< an equivalent circuit: the voltage sags with the load and the state of charge
};
std::vector<std::string> BatteryModelNames();
/// Throws std::invalid_argument naming the models for an unknown name.
BatteryModel BatteryModelFromName(const std::string& name);

/// The equivalent circuit of a pack of `cells` LiPo cells in series: V = OCV(soc) - R0 I - V1,
/// with dV1/dt = I / C1 - V1 / (R1 C1). The cell's OCV is Chen and Rincon-Mora's (2006) curve.
struct EquivalentCircuit {
  int cells = 4;
  double r0_ohm = 0.0;  ///< series resistance of the pack [ohm]
  double r1_ohm = 0.0;  ///< the RC pair's resistance [ohm]
  double c1_f = 0.0;    ///< the RC pair's capacitance [F]

  /// One cell's open-circuit voltage at state of charge `soc` in [0, 1] [V].
  static double CellOcv(double soc);
  /// The integral of CellOcv from 0 to `soc` [V].
  static double CellOcvIntegral(double soc);
  double Ocv(double soc) const { return cells * CellOcv(soc); }
  double tau_s() const { return r1_ohm * c1_f; }
};

/// Constant battery description.
struct BatterySpec {
  BatteryModel model = BatteryModel::kIdeal;
  double capacity_mah = 0.0;  ///< [mAh]
  double voltage_v = 0.0;     ///< the ideal model's constant voltage [V]
  double avionics_w = 0.0;    ///< load drawn while landed with motors stopped [W]
  EquivalentCircuit circuit;  ///< the ECM's
  double cutoff_v = 0.0;      ///< the ECM: below this under load, a UAV lands where it is [V]

  double capacity_c() const { return capacity_mah * 3.6; }
  /// Capacity E [J]: ideal, mAh * 3.6 * V (5,870 mAh x 17.4 V = 367,697 J); the ECM, the charge
  /// times the integral of the OCV over the state of charge (5,870 mAh of 4 cells in series:
  /// 321,553 J, 89.3 Wh).
  double capacity_j() const;
  /// The stored energy at state of charge `soc` [J]: soc E for the ideal battery, the charge times
  /// the OCV's integral up to soc for the ECM.
  double EnergyAt(double soc) const;
  /// The rate at which the stored energy falls while the terminals give `terminal_w` steadily, at
  /// the pack's mean OCV: terminal_w itself for the ideal battery, terminal_w and the loss in R0
  /// and R1 for the ECM. What the scheduler's prediction charges for a flight.
  double StoredPower(double terminal_w) const;
};

/// Evolving battery state.
struct Battery {
  double energy_j = 0.0;    ///< remaining stored energy e [J], in [0, capacity_j]
  double capacity_j = 0.0;  ///< E [J]
  double soc = 0.0;         ///< the ECM's state of charge: its charge over its capacity
  double rc_v = 0.0;        ///< the ECM's RC-pair voltage V1 [V]
  double voltage_v = 0.0;   ///< terminal voltage over the last step [V]
  double current_a = 0.0;   ///< current over the last step, positive out of the pack [A]

  /// A battery at state of charge `soc`, at rest.
  static Battery At(const BatterySpec& spec, double soc);

  double state_of_charge() const { return capacity_j > 0.0 ? energy_j / capacity_j : 0.0; }
  bool empty() const { return energy_j <= 0.0; }

  /// Gives `power_w` at the terminals for `dt_s` (a negative power charges). The ideal battery
  /// loses power_w dt_s, clipped to [0, capacity]; the ECM draws the current that the terminal
  /// voltage makes `power_w`, or at most the pack's greatest power.
  void Draw(const BatterySpec& spec, double power_w, double dt_s);
  /// The ECM: `current_a` out of the pack (negative: into it) for `dt_s`, exactly for a current
  /// held over the step; the state of charge is clipped to [0, 1].
  void DrawCurrent(const BatterySpec& spec, double current_a, double dt_s);
};

}  // namespace uavsim::vehicles
