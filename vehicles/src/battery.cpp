#include "uavsim/vehicles/battery.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uavsim::vehicles {
namespace {

// Chen and Rincon-Mora (2006), "Accurate electrical battery model capable of predicting runtime
// and I-V performance", IEEE Trans. Energy Conversion 21(2): the open-circuit voltage of their
// polymer Li-ion cell, V(s) = a e^(b s) + c0 + c1 s + c2 s^2 + c3 s^3 (docs/model.md section 6).
constexpr double kOcvA = -1.031;
constexpr double kOcvB = -35.0;
constexpr double kOcvC0 = 3.685;
constexpr double kOcvC1 = 0.2156;
constexpr double kOcvC2 = -0.1178;
constexpr double kOcvC3 = 0.3201;

}  // namespace

std::vector<std::string> BatteryModelNames() { return {"ideal", "ecm"}; }

BatteryModel BatteryModelFromName(const std::string& name) {
  if (name == "ideal") return BatteryModel::kIdeal;
  if (name == "ecm") return BatteryModel::kEcm;
  throw std::invalid_argument("unknown battery model '" + name + "'; the models are ideal, ecm");
}

double EquivalentCircuit::CellOcv(double soc) {
  return kOcvA * std::exp(kOcvB * soc) + kOcvC0 + soc * (kOcvC1 + soc * (kOcvC2 + soc * kOcvC3));
}

double EquivalentCircuit::CellOcvIntegral(double soc) {
  return kOcvA / kOcvB * (std::exp(kOcvB * soc) - 1.0) +
         soc * (kOcvC0 + soc * (kOcvC1 / 2.0 + soc * (kOcvC2 / 3.0 + soc * kOcvC3 / 4.0)));
}

double BatterySpec::capacity_j() const { return EnergyAt(1.0); }

double BatterySpec::EnergyAt(double soc) const {
  if (model == BatteryModel::kIdeal) return soc * capacity_mah * 3.6 * voltage_v;
  return capacity_c() * circuit.cells * EquivalentCircuit::CellOcvIntegral(soc);
}

double BatterySpec::StoredPower(double terminal_w) const {
  if (model == BatteryModel::kIdeal) return terminal_w;
  // In a steady draw the RC pair holds I R1, so the terminals see the mean OCV less I (R0 + R1):
  // P = (V - I R) I, whose smaller root is the current; the store loses V I.
  const double v = capacity_j() / capacity_c();
  const double r = circuit.r0_ohm + circuit.r1_ohm;
  const double current = (v - std::sqrt(std::max(v * v - 4.0 * r * terminal_w, 0.0))) / (2.0 * r);
  return v * current;
}

Battery Battery::At(const BatterySpec& spec, double soc) {
  Battery b;
  b.capacity_j = spec.capacity_j();
  if (spec.model == BatteryModel::kIdeal) {
    // As the paper's store was always filled: the full capacity, then its share.
    b.energy_j = b.capacity_j;
    b.energy_j *= soc;
    b.voltage_v = spec.voltage_v;
  } else {
    b.soc = soc;
    b.energy_j = spec.EnergyAt(soc);
    b.voltage_v = spec.circuit.Ocv(soc);
  }
  return b;
}

void Battery::Draw(const BatterySpec& spec, double power_w, double dt_s) {
  if (spec.model == BatteryModel::kIdeal) {
    energy_j = std::clamp(energy_j - power_w * dt_s, 0.0, capacity_j);
    voltage_v = spec.voltage_v;
    current_a = power_w / spec.voltage_v;
    return;
  }
  // V = E - R0 I with E = OCV - V1, and P = V I: R0 I^2 - E I + P = 0, whose smaller root is the
  // current (the larger one lies beyond the pack's greatest power, E^2 / 4 R0, where the root
  // meets it and the draw is capped).
  const double r0 = spec.circuit.r0_ohm;
  const double e = spec.circuit.Ocv(soc) - rc_v;
  const double current = (e - std::sqrt(std::max(e * e - 4.0 * r0 * power_w, 0.0))) / (2.0 * r0);
  DrawCurrent(spec, current, dt_s);
}

void Battery::DrawCurrent(const BatterySpec& spec, double current, double dt_s) {
  const EquivalentCircuit& c = spec.circuit;
  voltage_v = c.Ocv(soc) - rc_v - c.r0_ohm * current;
  current_a = current;
  // Held over the step, the current moves the charge linearly and V1 exponentially towards I R1.
  soc = std::clamp(soc - current * dt_s / spec.capacity_c(), 0.0, 1.0);
  const double decay = std::exp(-dt_s / c.tau_s());
  rc_v = rc_v * decay + current * c.r1_ohm * (1.0 - decay);
  energy_j = spec.EnergyAt(soc);
}

}  // namespace uavsim::vehicles
