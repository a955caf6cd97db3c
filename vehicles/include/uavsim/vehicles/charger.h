// What a charging panel puts into a landed UAV's battery (docs/model.md section 8, "Charging
// profiles"): the paper's constant power, or constant current to a voltage limit and then
// constant voltage while the current tapers; either scaled by how well the UAV sits on the panel.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "uavsim/vehicles/battery.h"

namespace uavsim::vehicles {

enum class ChargingProfile {
  kConstant,  ///< the panel's power, received whole until the battery is full: the paper's
  kCccv,      ///< constant current to the voltage limit, then constant voltage to the cut-off current
};
std::vector<std::string> ChargingProfileNames();
/// Throws std::invalid_argument naming the profiles for an unknown name.
ChargingProfile ChargingProfileFromName(const std::string& name);

struct ChargerSpec {
  ChargingProfile profile = ChargingProfile::kConstant;
  double cc_current_a = 0.0;      ///< CC-CV: the constant current's limit [A]
  double cv_voltage_v = 0.0;      ///< CC-CV: the knee, the terminal voltage held in the CV phase [V]
  double cutoff_current_a = 0.0;  ///< CC-CV: charging ends when the CV current falls below this [A]
  /// The offset from the panel's centre at which the coupling receives half the power; absent:
  /// the coupling does not depend on the offset [m].
  std::optional<double> half_power_offset_m;

  /// The share of the panel's power the UAV receives when it landed `offset_m` from the panel's
  /// centre: 1 / (1 + (offset / half_power_offset)^2), or 1 without a half-power offset.
  double Coupling(double offset_m) const;

  /// One step of `dt_s` on the panel: `supply_w` is the power received, `load_w` the avionics on
  /// board, which the supply feeds first (the battery gives what it lacks). `complete`: charging
  /// ended earlier on this panel, and the ECM takes nothing more. Returns whether charging is
  /// complete: the battery full, or with CC-CV the current below the cut-off at the knee. The
  /// ideal battery is the paper's store, topped up to its capacity whatever the profile.
  bool Step(const BatterySpec& spec, Battery& battery, double supply_w, double load_w, double dt_s,
            bool complete) const;
};

}  // namespace uavsim::vehicles
