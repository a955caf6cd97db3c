// Wind against the MIL-F-8785C Dryden model's formulas: the scales at an altitude, a long seeded
// sample's variance and correlation, and the "1 - cosine" gust (docs/model.md section 10, "Wind").
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "uavsim/world/weather.h"

namespace uavsim::world {
namespace {

TEST(Dryden, TheScalesAreMilF8785CsLowAltitudeFormulas) {
  // At 100 m = 328.08 ft: 0.177 + 0.000823 h = 0.44701. Moderate: W20 = 30 kt = 15.433 m/s.
  const DrydenScales d = DrydenScales::At(Turbulence::kModerate, 100.0);
  EXPECT_NEAR(d.sigma_w_mps, 1.54333, 1e-5);               // 0.1 W20
  EXPECT_NEAR(d.sigma_u_mps, 2.129763, 1e-5);              // sigma_w / 0.44701^0.4
  EXPECT_DOUBLE_EQ(d.sigma_v_mps, d.sigma_u_mps);
  EXPECT_NEAR(d.length_w_m, 100.0, 1e-9);                   // L_w = h
  EXPECT_NEAR(d.length_u_m, 262.794, 1e-3);                 // h / 0.44701^1.2
  EXPECT_DOUBLE_EQ(d.length_v_m, d.length_u_m);
  // Light and severe are a half and one and a half of moderate; none is still.
  EXPECT_NEAR(DrydenScales::At(Turbulence::kLight, 100.0).sigma_u_mps, 0.5 * d.sigma_u_mps, 1e-12);
  EXPECT_NEAR(DrydenScales::At(Turbulence::kSevere, 100.0).sigma_w_mps, 1.5 * d.sigma_w_mps, 1e-12);
  EXPECT_EQ(DrydenScales::At(Turbulence::kNone, 100.0).sigma_u_mps, 0.0);
  // Below 10 ft the model holds at 10 ft.
  EXPECT_NEAR(DrydenScales::At(Turbulence::kModerate, 0.5).length_w_m, 3.048, 1e-12);
}

struct Moments {
  double variance = 0.0;
  double correlation = 0.0;  ///< at the lag, over the variance
};

Moments Measure(const std::vector<double>& x, int lag) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double var = 0.0, cov = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    var += (x[k] - mean) * (x[k] - mean);
    if (k + lag < x.size()) cov += (x[k] - mean) * (x[k + lag] - mean);
  }
  var /= static_cast<double>(x.size());
  cov /= static_cast<double>(x.size() - lag);
  return {var, cov / var};
}

TEST(Dryden, ALongSampleHasTheSpectrumsVarianceAndCorrelation) {
  // Moderate turbulence at 100 m passed at 20 m/s: the u process is first order, R_u(t) =
  // sigma_u^2 e^(-t/T_u) with T_u = L_u / V = 13.1 s; v and w are Dryden's second order, R(t) =
  // sigma^2 (1 - t / 2T) e^(-t/T), with T_w = L_w / V = 5 s. 2,000 T_u of samples at 10 ms: the
  // variance estimate's relative spread is sqrt(2 T / T_total) = 3 %, so 10 % is 3 spreads; the
  // correlations at one T spread by about 0.02 and are held to 0.05.
  WeatherSpec spec;
  spec.turbulence = Turbulence::kModerate;
  spec.wind_mps = {5.0, 0.0, 0.0};  // u along x
  WindSampler sampler(spec, 7, 0);
  const DrydenScales d = DrydenScales::At(Turbulence::kModerate, 100.0);
  const double dt = 0.01, v = 20.0;
  const double t_u = d.length_u_m / v, t_w = d.length_w_m / v;
  const int n = static_cast<int>(2000 * t_u / dt);
  std::vector<double> u(n), w(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d wind = sampler.Step(dt, 100.0, v);
    u[k] = wind.x() - 5.0;
    w[k] = wind.z();
    ASSERT_NEAR(sampler.turbulence_uvw().x(), u[k], 1e-12);  // less the mean, rounded
  }
  const Moments mu = Measure(u, static_cast<int>(std::round(t_u / dt)));
  const Moments mw = Measure(w, static_cast<int>(std::round(t_w / dt)));
  EXPECT_NEAR(mu.variance, d.sigma_u_mps * d.sigma_u_mps, 0.10 * d.sigma_u_mps * d.sigma_u_mps);
  EXPECT_NEAR(mw.variance, d.sigma_w_mps * d.sigma_w_mps, 0.10 * d.sigma_w_mps * d.sigma_w_mps);
  EXPECT_NEAR(mu.correlation, std::exp(-1.0), 0.05);
  EXPECT_NEAR(mw.correlation, 0.5 * std::exp(-1.0), 0.05);  // (1 - 1/2) e^-1: not first order
}

TEST(Dryden, TheSameSeedAndUavDrawTheSameWindAndOthersDoNot) {
  WeatherSpec spec;
  spec.turbulence = Turbulence::kLight;
  WindSampler a(spec, 3, 1), b(spec, 3, 1), c(spec, 3, 2), e(spec, 4, 1);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d wa = a.Step(1.0 / 240.0, 50.0, 10.0);
    EXPECT_EQ(wa, b.Step(1.0 / 240.0, 50.0, 10.0));
    if (k == 99) {
      EXPECT_NE(wa, c.Step(1.0 / 240.0, 50.0, 10.0));
      EXPECT_NE(wa, e.Step(1.0 / 240.0, 50.0, 10.0));
    } else {
      c.Step(1.0 / 240.0, 50.0, 10.0);
      e.Step(1.0 / 240.0, 50.0, 10.0);
    }
  }
}

TEST(Gusts, AGustRisesToItsPeakAndFallsBackOverItsDuration) {
  // 6 m/s gusts of 4 s every 20 s on average over a steady 3 m/s north wind: each one is
  // 3 (1 - cos(2 pi t / 4)) horizontally, so the wind's excess over the mean peaks at 6 m/s at
  // 2 s and is gone at 4 s.
  WeatherSpec spec;
  spec.wind_mps = {0.0, 3.0, 0.0};
  spec.gust_mps = 6.0;
  spec.gust_interval_s = 20.0;
  spec.gust_duration_s = 4.0;
  WindSampler sampler(spec, 11, 0);
  const double dt = 1.0 / 240.0;
  int gusts = 0;
  double peak = 0.0, longest_s = 0.0, run_s = 0.0;
  for (int k = 0; k < 240 * 2000; ++k) {
    const Eigen::Vector3d excess = sampler.Step(dt, 100.0, 10.0) - spec.wind_mps;
    EXPECT_NEAR(excess.z(), 0.0, 1e-12);
    const double g = excess.norm();
    peak = std::max(peak, g);
    if (g > 0.0) {
      if (run_s == 0.0) ++gusts;
      run_s += dt;
      longest_s = std::max(longest_s, run_s);
    } else {
      run_s = 0.0;
    }
  }
  EXPECT_NEAR(peak, 6.0, 1e-3);
  EXPECT_NEAR(longest_s, 4.0, 2 * dt);
  // Poisson arrivals, one per 24 s (20 s waiting and 4 s of gust): 83 expected in 2,000 s, with
  // a spread of 9; 50 to 120 is more than three spreads either way.
  EXPECT_GT(gusts, 50);
  EXPECT_LT(gusts, 120);
}

}  // namespace
}  // namespace uavsim::world
