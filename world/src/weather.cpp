#include "uavsim/world/weather.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace uavsim::world {
namespace {

constexpr double kFootM = 0.3048;
constexpr double kKnotMps = 0.514444;
// MIL-F-8785C's low-altitude model holds from 10 ft to 1,000 ft above the ground.
constexpr double kLowestFt = 10.0;
constexpr double kHighestFt = 1000.0;
// A UAV hovering in still air passes through the frozen field at no speed; the field's own
// evolution, which Dryden does not model, is taken as this slowest passage.
constexpr double kSlowestAirspeedMps = 1.0;
// Keys the wind's draws apart from every other use of the scenario seed.
constexpr std::uint64_t kWindKey = 0x57494e44;  // "WIND"

double Wind20ftMps(Turbulence t) {
  switch (t) {
    case Turbulence::kNone: return 0.0;
    case Turbulence::kLight: return 15.0 * kKnotMps;
    case Turbulence::kModerate: return 30.0 * kKnotMps;
    case Turbulence::kSevere: return 45.0 * kKnotMps;
  }
  return 0.0;
}

/// u, v, w axes: u along the horizontal mean wind (x in a calm), w up.
Eigen::Matrix3d TurbulenceAxes(const Eigen::Vector3d& wind) {
  const Eigen::Vector2d h = wind.head<2>();
  const Eigen::Vector3d u = h.norm() > 0.0 ? Eigen::Vector3d(h.x(), h.y(), 0.0).normalized() : Eigen::Vector3d::UnitX();
  Eigen::Matrix3d axes;
  axes.col(0) = u;
  axes.col(1) = Eigen::Vector3d::UnitZ().cross(u);
  axes.col(2) = Eigen::Vector3d::UnitZ();
  return axes;
}

}  // namespace

std::vector<std::string> TurbulenceNames() { return {"none", "light", "moderate", "severe"}; }

Turbulence TurbulenceFromName(const std::string& name) {
  const std::vector<std::string> names = TurbulenceNames();
  for (size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return static_cast<Turbulence>(k);
  }
  throw std::invalid_argument("unknown turbulence '" + name + "'; the severities are none, light, moderate, severe");
}

DrydenScales DrydenScales::At(Turbulence turbulence, double altitude_m) {
  const double h = std::clamp(altitude_m / kFootM, kLowestFt, kHighestFt);
  const double k = 0.177 + 0.000823 * h;
  DrydenScales d;
  d.sigma_w_mps = 0.1 * Wind20ftMps(turbulence);
  d.sigma_u_mps = d.sigma_v_mps = d.sigma_w_mps / std::pow(k, 0.4);
  d.length_w_m = h * kFootM;
  d.length_u_m = d.length_v_m = h / std::pow(k, 1.2) * kFootM;
  return d;
}

WindSampler::WindSampler(const WeatherSpec& spec, std::uint64_t seed, int uav)
    : spec_(spec), to_world_(TurbulenceAxes(spec.wind_mps)), rng_(Mix(seed, kWindKey), static_cast<std::uint64_t>(uav)) {
  // Every filter starts in its stationary distribution: x1 ~ N(0, 1), and the second stage, its
  // own first-order filtering, has variance 1/2 and covariance 1/2 with it.
  u_ = Normal();
  v1_ = Normal();
  v2_ = 0.5 * v1_ + 0.5 * Normal();
  w1_ = Normal();
  w2_ = 0.5 * w1_ + 0.5 * Normal();
  if (spec_.gust_mps > 0.0) next_gust_s_ = NextGustWait();
}

double WindSampler::Normal() { return rng_.Normal(); }

double WindSampler::NextGustWait() { return -std::log(1.0 - rng_.Uniform()) * spec_.gust_interval_s; }

Eigen::Vector3d WindSampler::Step(double dt_s, double altitude_m, double airspeed_mps) {
  Eigen::Vector3d wind = spec_.wind_mps;
  if (spec_.turbulence != Turbulence::kNone) {
    const DrydenScales d = DrydenScales::At(spec_.turbulence, altitude_m);
    const double v = std::max(airspeed_mps, kSlowestAirspeedMps);
    // Each stage exactly as a first-order Gauss-Markov process over the step, the second stage
    // fed its input held over the step (docs/model.md section 10, "Wind").
    const auto stage = [dt_s, v](double length_m) { return std::exp(-dt_s * v / length_m); };
    const double au = stage(d.length_u_m), av = stage(d.length_v_m), aw = stage(d.length_w_m);
    u_ = au * u_ + std::sqrt(1.0 - au * au) * Normal();
    v2_ = av * v2_ + (1.0 - av) * v1_;
    v1_ = av * v1_ + std::sqrt(1.0 - av * av) * Normal();
    w2_ = aw * w2_ + (1.0 - aw) * w1_;
    w1_ = aw * w1_ + std::sqrt(1.0 - aw * aw) * Normal();
    // sqrt(3) x1 + (1 - sqrt(3)) x2 has twice x1's variance.
    const double s3 = std::numbers::sqrt3;
    uvw_ = {d.sigma_u_mps * u_, d.sigma_v_mps * (s3 * v1_ + (1.0 - s3) * v2_) / std::numbers::sqrt2,
            d.sigma_w_mps * (s3 * w1_ + (1.0 - s3) * w2_) / std::numbers::sqrt2};
    wind += to_world_ * uvw_;
  }
  if (spec_.gust_mps > 0.0) {
    if (gust_t_s_ < 0.0) {
      next_gust_s_ -= dt_s;
      if (next_gust_s_ <= 0.0) {
        gust_t_s_ = 0.0;
        const double heading = 2.0 * std::numbers::pi * rng_.Uniform();
        gust_dir_ = {std::cos(heading), std::sin(heading), 0.0};
      }
    }
    if (gust_t_s_ >= 0.0) {
      // The "1 - cosine" gust: up to its peak at half its length and back.
      const double phase = 2.0 * std::numbers::pi * gust_t_s_ / spec_.gust_duration_s;
      wind += gust_dir_ * (0.5 * spec_.gust_mps * (1.0 - std::cos(phase)));
      gust_t_s_ += dt_s;
      if (gust_t_s_ >= spec_.gust_duration_s) {
        gust_t_s_ = -1.0;
        next_gust_s_ = NextGustWait();
      }
    }
  }
  return wind;
}

}  // namespace uavsim::world
