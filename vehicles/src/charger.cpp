#include "uavsim/vehicles/charger.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uavsim::vehicles {

std::vector<std::string> ChargingProfileNames() { return {"constant", "cccv"}; }

ChargingProfile ChargingProfileFromName(const std::string& name) {
  if (name == "constant") return ChargingProfile::kConstant;
  if (name == "cccv") return ChargingProfile::kCccv;
  throw std::invalid_argument("unknown charging profile '" + name + "'; the profiles are constant, cccv");
}

double ChargerSpec::Coupling(double offset_m) const {
  if (!half_power_offset_m) return 1.0;
  const double x = offset_m / *half_power_offset_m;
  return 1.0 / (1.0 + x * x);
}

bool ChargerSpec::Step(const BatterySpec& spec, Battery& battery, double supply_w, double load_w, double dt_s,
                       bool complete) const {
  if (spec.model == BatteryModel::kIdeal) {
    // The paper's store: the supply in, capped at the capacity, then the load out.
    battery.Draw(spec, -supply_w, dt_s);
    battery.Draw(spec, load_w, dt_s);
    battery.current_a = (load_w - supply_w) / spec.voltage_v;
    return battery.energy_j >= battery.capacity_j;
  }
  if (supply_w <= load_w) {
    battery.Draw(spec, load_w - supply_w, dt_s);
    return complete;
  }
  // A full battery takes nothing more: the supply feeds the load alone.
  if (complete) {
    battery.DrawCurrent(spec, 0.0, dt_s);
    return true;
  }
  if (profile == ChargingProfile::kConstant) {
    battery.Draw(spec, load_w - supply_w, dt_s);
    return battery.soc >= 1.0;
  }
  // CC-CV: the current the surplus power drives, at most the CC limit and at most what holds the
  // terminals at the knee: V = E + R0 I with E = OCV - V1 (docs/model.md section 8).
  const EquivalentCircuit& c = spec.circuit;
  const double e = c.Ocv(battery.soc) - battery.rc_v;
  const double by_power = (std::sqrt(e * e + 4.0 * c.r0_ohm * (supply_w - load_w)) - e) / (2.0 * c.r0_ohm);
  const double by_voltage = (cv_voltage_v - e) / c.r0_ohm;
  const bool at_knee = by_voltage <= std::min(cc_current_a, by_power);
  const double current = std::max(std::min({cc_current_a, by_power, by_voltage}), 0.0);
  if (at_knee && current < cutoff_current_a) {
    battery.DrawCurrent(spec, 0.0, dt_s);
    return true;
  }
  battery.DrawCurrent(spec, -current, dt_s);
  return battery.soc >= 1.0;
}

}  // namespace uavsim::vehicles
