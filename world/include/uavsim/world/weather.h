// Wind (docs/model.md section 10, "Wind"): a mean wind, Dryden turbulence after MIL-F-8785C's
// low-altitude model, and discrete "1 - cosine" gusts, each UAV meeting its own seeded sample of
// them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "uavsim/world/random.h"

namespace uavsim::world {

/// MIL-F-8785C's turbulence severities, by the wind speed 20 ft above the ground.
enum class Turbulence { kNone, kLight, kModerate, kSevere };
std::vector<std::string> TurbulenceNames();
/// Throws std::invalid_argument naming the severities for an unknown name.
Turbulence TurbulenceFromName(const std::string& name);

struct WeatherSpec {
  Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero();  ///< the mean wind, world frame [m/s]
  Turbulence turbulence = Turbulence::kNone;
  double gust_mps = 0.0;          ///< a discrete gust's peak; 0: no gusts [m/s]
  double gust_interval_s = 0.0;   ///< mean time between a UAV's gusts [s]
  double gust_duration_s = 0.0;   ///< a gust's length, rise and fall [s]

  /// No wind at all: the paper's still air.
  bool calm() const { return wind_mps.isZero(0.0) && turbulence == Turbulence::kNone && gust_mps == 0.0; }
};

/// The Dryden model's scales at one altitude (MIL-F-8785C, low altitude, h below 1,000 ft): with h
/// in feet, L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20 and sigma_u =
/// sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4; W20 = 15, 30, 45 knots for light, moderate and
/// severe. The altitude is held within [10, 1000] ft.
struct DrydenScales {
  double sigma_u_mps = 0.0, sigma_v_mps = 0.0, sigma_w_mps = 0.0;
  double length_u_m = 0.0, length_v_m = 0.0, length_w_m = 0.0;
  static DrydenScales At(Turbulence turbulence, double altitude_m);
};

/// One UAV's wind: the mean, its turbulence and its gusts, advanced step by step.
class WindSampler {
 public:
  /// `seed` and `uav` key the UAV's own draws.
  WindSampler(const WeatherSpec& spec, std::uint64_t seed, int uav);

  /// The wind at the UAV after `dt_s` more [m/s], for a UAV at `altitude_m` flying at `airspeed_mps`
  /// through the air: the turbulence is a frozen field passed at that speed (at least 1 m/s).
  Eigen::Vector3d Step(double dt_s, double altitude_m, double airspeed_mps);

  /// The turbulence alone, along the mean wind (u), across it (v) and vertical (w) [m/s].
  const Eigen::Vector3d& turbulence_uvw() const { return uvw_; }

 private:
  WeatherSpec spec_;
  Eigen::Matrix3d to_world_;  ///< u, v, w to the world frame
  Rng rng_;
  // Dryden's shaping filters: u first-order; v and w the second-order form, as two first-order
  // stages x1 -> x2 whose sqrt(3) x1 + (1 - sqrt(3)) x2 is the process.
  double u_ = 0.0, v1_ = 0.0, v2_ = 0.0, w1_ = 0.0, w2_ = 0.0;
  Eigen::Vector3d uvw_ = Eigen::Vector3d::Zero();
  double next_gust_s_ = 0.0;  ///< time to the next gust's start [s]
  double gust_t_s_ = -1.0;    ///< time into the gust under way, or -1
  Eigen::Vector3d gust_dir_ = Eigen::Vector3d::UnitX();

  double Normal();
  double NextGustWait();
};

}  // namespace uavsim::world
