// The battery models and the charger against closed forms and hand-computed curves
// (docs/model.md section 6, "Equivalent circuit"; section 8, "Charging profiles").
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "uavsim/vehicles/battery.h"
#include "uavsim/vehicles/charger.h"

namespace uavsim::vehicles {
namespace {

constexpr double kDt = 1.0 / 240.0;

// The ECM of the scenario keys' defaults: a 5,870 mAh 4S pack of Chen and Rincon-Mora's cells.
BatterySpec Ecm() {
  BatterySpec b;
  b.model = BatteryModel::kEcm;
  b.capacity_mah = 5870.0;
  b.voltage_v = 17.4;
  b.circuit = {.cells = 4, .r0_ohm = 0.0431, .r1_ohm = 0.0559, .c1_f = 2344.0};
  b.cutoff_v = 13.2;
  return b;
}

// Chen and Rincon-Mora's cell OCV, written out here from the paper's equation, independently of
// the product's Horner form.
double PaperCellOcv(double s) {
  return -1.031 * std::exp(-35.0 * s) + 3.685 + 0.2156 * s - 0.1178 * s * s + 0.3201 * s * s * s;
}

TEST(EquivalentCircuit, TheOpenCircuitVoltageIsChenAndRinconMorasCurve) {
  // At full charge the exponential is 6e-16: 3.685 + 0.2156 - 0.1178 + 0.3201 = 4.1029 V.
  EXPECT_NEAR(EquivalentCircuit::CellOcv(1.0), 4.1029, 1e-12);
  // Empty, the exponential's whole -1.031 V: 2.654 V.
  EXPECT_NEAR(EquivalentCircuit::CellOcv(0.0), 2.654, 1e-12);
  for (double s = 0.0; s <= 1.0; s += 0.05) EXPECT_NEAR(EquivalentCircuit::CellOcv(s), PaperCellOcv(s), 1e-12) << s;
  EXPECT_NEAR(Ecm().circuit.Ocv(1.0), 4 * 4.1029, 1e-11);
}

TEST(EquivalentCircuit, TheStoredEnergyIsTheChargeTimesTheOcvIntegral) {
  // The integral against Simpson's rule over 2,000 intervals of the paper's curve.
  for (double upto : {0.05, 0.3, 1.0}) {
    const int n = 2000;
    const double h = upto / n;
    double simpson = PaperCellOcv(0.0) + PaperCellOcv(upto);
    for (int k = 1; k < n; ++k) simpson += (k % 2 ? 4.0 : 2.0) * PaperCellOcv(k * h);
    EXPECT_NEAR(EquivalentCircuit::CellOcvIntegral(upto), simpson * h / 3.0, 1e-9) << upto;
  }
  // 5,870 mAh x 3.6 x 4 cells x 3.80410 V = 321,553 J, 89.3 Wh: the Phantom 4 Pro pack's 89.2 Wh.
  EXPECT_NEAR(Ecm().capacity_j(), 321553.07, 0.01);
  const Battery full = Battery::At(Ecm(), 1.0);
  EXPECT_DOUBLE_EQ(full.energy_j, full.capacity_j);
  EXPECT_DOUBLE_EQ(full.state_of_charge(), 1.0);
}

TEST(EquivalentCircuit, AConstantCurrentFollowsTheClosedForm) {
  // From rest at state of charge s0, a current I held for t gives
  //   s(t) = s0 - I t / Q,   V(t) = OCV(s(t)) - I R0 - I R1 (1 - e^(-t / R1 C1)),
  // and the store holds Q cells * integral of the OCV up to s(t).
  const BatterySpec spec = Ecm();
  const double s0 = 0.9, current = 10.0, q = 5870.0 * 3.6;
  const double r0 = 0.0431, r1 = 0.0559, tau = 0.0559 * 2344.0;
  Battery b = Battery::At(spec, s0);
  for (int step = 1; step <= 240 * 900; ++step) {
    // The voltage of a step is read at its start: the closed form at the step's beginning.
    const double t0 = (step - 1) * kDt;
    b.DrawCurrent(spec, current, kDt);
    const double s_start = s0 - current * t0 / q;
    const double v = 4.0 * PaperCellOcv(s_start) - current * r0 - current * r1 * (1.0 - std::exp(-t0 / tau));
    if (step % 2400 == 1) {
      ASSERT_NEAR(b.voltage_v, v, 1e-9) << "t = " << t0;
    }
  }
  const double t = 900.0, s_end = s0 - current * t / q;
  // 216,000 additions of 4.7e-6 each round to within 1e-10.
  EXPECT_NEAR(b.soc, s_end, 1e-10);
  EXPECT_NEAR(b.rc_v, current * r1 * (1.0 - std::exp(-t / tau)), 1e-10);
  EXPECT_NEAR(b.energy_j, q * 4.0 * EquivalentCircuit::CellOcvIntegral(b.soc), 1e-6);
  EXPECT_DOUBLE_EQ(b.current_a, current);
}

TEST(EquivalentCircuit, APowerDrawGivesThatPowerAtTheTerminals) {
  const BatterySpec spec = Ecm();
  Battery b = Battery::At(spec, 0.6);
  for (double p : {0.0, 50.0, 128.92, 400.0}) {
    b.Draw(spec, p, kDt);
    EXPECT_NEAR(b.voltage_v * b.current_a, p, 1e-9 * (1.0 + p)) << p;
  }
  // Charging at 121.5 W takes that power in: the current is negative, the voltage above the OCV.
  const double ocv = spec.circuit.Ocv(b.soc) - b.rc_v;
  b.Draw(spec, -121.5, kDt);
  EXPECT_NEAR(b.voltage_v * b.current_a, -121.5, 1e-9);
  EXPECT_GT(b.voltage_v, ocv);
}

TEST(EquivalentCircuit, TheStoreLosesTheResistiveLossBesideTheLoad) {
  // A steady 200 W from 70 %: each step the store gives V_oc I = P + I^2 R0 + I V1, more than the
  // terminals take; after the RC pair has settled (5 tau), StoredPower (steady, at the mean OCV)
  // predicts the store's rate to within the OCV's difference from its mean.
  const BatterySpec spec = Ecm();
  Battery b = Battery::At(spec, 0.7);
  for (int k = 0; k < 240 * 655; ++k) b.Draw(spec, 200.0, kDt);
  const double e0 = b.energy_j;
  double losses_j = 0.0;
  for (int k = 0; k < 240 * 60; ++k) {
    const double v1 = b.rc_v;
    b.Draw(spec, 200.0, kDt);
    losses_j += (b.current_a * b.current_a * 0.0431 + b.current_a * v1) * kDt;
  }
  const double rate_w = (e0 - b.energy_j) / 60.0;
  // The OCV over a step is read at its start: 60 s of it leaves millijoules.
  EXPECT_NEAR(rate_w, 200.0 + losses_j / 60.0, 1e-3);
  EXPECT_GT(rate_w, 200.0 * 1.05);  // 13.6 A through 0.099 ohm: 18 W lost
  // The OCV near 0.6 is 15.26 V against the mean 15.22 V: the currents differ by 0.3 %.
  EXPECT_NEAR(spec.StoredPower(200.0), rate_w, 0.01 * rate_w);
}

TEST(IdealBattery, IsThePapersEnergyStore) {
  BatterySpec spec;
  spec.capacity_mah = 5870.0;
  spec.voltage_v = 17.4;
  EXPECT_NEAR(spec.capacity_j(), 367696.8, 1e-6);
  Battery b = Battery::At(spec, 0.5);
  const double e0 = b.energy_j;
  b.Draw(spec, 128.92, 10.0);
  EXPECT_DOUBLE_EQ(b.energy_j, e0 - 1289.2);
  EXPECT_DOUBLE_EQ(b.voltage_v, 17.4);
  EXPECT_DOUBLE_EQ(b.current_a, 128.92 / 17.4);
  b.Draw(spec, 1e9, 1.0);
  EXPECT_EQ(b.energy_j, 0.0);  // clipped at empty
  EXPECT_TRUE(b.empty());
  EXPECT_DOUBLE_EQ(spec.StoredPower(128.92), 128.92);
}

ChargerSpec Cccv() {
  ChargerSpec c;
  c.profile = ChargingProfile::kCccv;
  c.cc_current_a = 5.87;
  c.cv_voltage_v = 16.4;
  c.cutoff_current_a = 0.29;
  return c;
}

TEST(Charger, TheCouplingHalvesAtTheHalfPowerOffset) {
  ChargerSpec c;
  EXPECT_EQ(c.Coupling(0.4), 1.0);  // no curve: the paper's perfect coupling
  c.half_power_offset_m = 0.3;
  EXPECT_EQ(c.Coupling(0.0), 1.0);
  EXPECT_DOUBLE_EQ(c.Coupling(0.3), 0.5);
  EXPECT_DOUBLE_EQ(c.Coupling(0.6), 0.2);  // 1 / (1 + 4)
}

// The CC-CV reference: the circuit's own equations integrated by classical RK4 at 10 ms, written
// here from docs/model.md section 8, independently of the charger's step. State (s, V1) with V1
// the RC voltage while charging (positive); the charging current is
//   CC: I = I_cc while OCV(s) + V1 + R0 I_cc < V_cv;  CV: I = (V_cv - OCV(s) - V1) / R0,
// and ds/dt = I / Q, dV1/dt = (I R1 - V1) / (R1 C1).
struct CccvReference {
  double knee_s = -1.0;  ///< when the CV phase begins
  double end_s = -1.0;   ///< when the CV current falls below the cut-off
  std::function<double(double)> current_at;
};

CccvReference Reference(double s0, double i_cc, double v_cv, double i_cut, std::vector<double> sample_s,
                        std::vector<double>& current_at_samples) {
  const double q = 5870.0 * 3.6, r0 = 0.0431, r1 = 0.0559, tau = 0.0559 * 2344.0;
  const auto current = [&](double s, double v1) {
    return std::min(i_cc, (v_cv - 4.0 * PaperCellOcv(s) - v1) / r0);
  };
  const auto deriv = [&](double s, double v1, double& ds, double& dv1) {
    const double i = current(s, v1);
    ds = i / q;
    dv1 = (i * r1 - v1) / tau;
  };
  CccvReference ref;
  double s = s0, v1 = 0.0, t = 0.0;
  const double h = 0.01;
  size_t next = 0;
  while (t < 20000.0) {
    const double i = current(s, v1);
    if (ref.knee_s < 0.0 && i < i_cc) ref.knee_s = t;
    if (next < sample_s.size() && t >= sample_s[next] - 1e-9) {
      current_at_samples.push_back(i);
      ++next;
    }
    if (ref.knee_s >= 0.0 && i < i_cut) {
      ref.end_s = t;
      break;
    }
    double k1s, k1v, k2s, k2v, k3s, k3v, k4s, k4v;
    deriv(s, v1, k1s, k1v);
    deriv(s + h / 2 * k1s, v1 + h / 2 * k1v, k2s, k2v);
    deriv(s + h / 2 * k2s, v1 + h / 2 * k2v, k3s, k3v);
    deriv(s + h * k3s, v1 + h * k3v, k4s, k4v);
    s += h / 6 * (k1s + 2 * k2s + 2 * k3s + k4s);
    v1 += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
  }
  return ref;
}

TEST(Charger, CcCvFollowsTheHandComputedChargeCurve) {
  // From 80 % with a 500 W supply the 5.87 A limit binds: constant current, then 16.4 V held while
  // the current tapers to the 0.29 A cut-off.
  const BatterySpec spec = Ecm();
  ChargerSpec c = Cccv();
  const std::vector<double> samples = {60.0, 600.0, 1200.0, 1800.0};
  std::vector<double> expected;
  const CccvReference ref = Reference(0.8, 5.87, 16.4, 0.29, samples, expected);
  ASSERT_GT(ref.knee_s, 0.0);
  ASSERT_GT(ref.end_s, ref.knee_s);

  Battery b = Battery::At(spec, 0.8);
  double t = 0.0, knee = -1.0, end = -1.0;
  size_t next = 0;
  while (t < 20000.0) {
    const bool complete = c.Step(spec, b, 500.0, 0.0, kDt, false);
    if (next < samples.size() && t >= samples[next] - 1e-9) {
      // The charger's explicit step against RK4: 1/240 s against taper time constants of
      // minutes leaves 1e-3 A; the band is twice that.
      EXPECT_NEAR(-b.current_a, expected[next], 2e-3) << "t = " << t;
      ++next;
    }
    if (knee < 0.0 && -b.current_a < 5.87 - 1e-9) knee = t;
    if (knee < 0.0) {
      EXPECT_DOUBLE_EQ(b.current_a, -5.87);
    } else if (!complete) {
      EXPECT_NEAR(b.voltage_v, 16.4, 1e-9);  // the CV phase holds the knee exactly
    }
    if (complete) {
      end = t;
      break;
    }
    t += kDt;
  }
  EXPECT_EQ(next, samples.size());
  EXPECT_NEAR(knee, ref.knee_s, 0.05);  // within the reference's 10 ms steps and the charger's
  EXPECT_NEAR(end, ref.end_s, 1.0);     // the current falls 1e-3 A/s at the cut-off: 1 s is 1 mA
  // Complete, it takes nothing more.
  const double soc = b.soc;
  EXPECT_TRUE(c.Step(spec, b, 500.0, 0.0, kDt, true));
  EXPECT_EQ(b.current_a, 0.0);
  EXPECT_EQ(b.soc, soc);
}

TEST(Charger, APowerLimitedCcPhaseTakesTheSupplyAndTheAvionicsComeFirst) {
  // 60 W supply, 10 W avionics: the 50 W surplus drives less than the 5.87 A limit, so the
  // terminals take exactly 50 W.
  const BatterySpec spec = Ecm();
  ChargerSpec c = Cccv();
  Battery b = Battery::At(spec, 0.3);
  EXPECT_FALSE(c.Step(spec, b, 60.0, 10.0, kDt, false));
  EXPECT_NEAR(-b.voltage_v * b.current_a, 50.0, 1e-9);
  // A supply below the avionics' draw leaves the battery to give the rest.
  c.Step(spec, b, 4.0, 10.0, kDt, false);
  EXPECT_NEAR(b.voltage_v * b.current_a, 6.0, 1e-9);
  // The constant profile charges at the surplus power whatever the voltage.
  ChargerSpec constant;
  Battery full_soon = Battery::At(spec, 0.999999);
  bool done = false;
  for (int k = 0; k < 240 && !done; ++k) done = constant.Step(spec, full_soon, 121.5, 0.0, kDt, false);
  EXPECT_TRUE(done);
  EXPECT_EQ(full_soon.soc, 1.0);
}

}  // namespace
}  // namespace uavsim::vehicles
