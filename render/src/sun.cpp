#include <algorithm>
#include <cmath>
#include <numbers>

#include "uavsim/render/scene.h"

namespace uavsim::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNoonElevationRad = 65.0 * kPi / 180;  // a mid-latitude summer sun

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

SunLight SunAt(double hour) {
  const double h = std::fmod(std::fmod(hour, 24.0) + 24.0, 24.0);
  // Day arc from 06:00 to 18:00: azimuth from east (+x) through south (-y) to west (-x).
  const double day_angle = kPi * (h - 6.0) / 12.0;
  SunLight sun;
  sun.elevation_rad = kNoonElevationRad * std::sin(day_angle);
  const double azimuth = -day_angle;  // counter-clockwise from east
  const double daylight = SmoothStep(-4.0 * kPi / 180, 8.0 * kPi / 180, sun.elevation_rad);
  sun.daylight = static_cast<float>(daylight);
  const double el = std::max(sun.elevation_rad, 0.0);
  const Eigen::Vector3d to_sun(std::cos(el) * std::cos(azimuth), std::cos(el) * std::sin(azimuth),
                               std::sin(el));
  // Night: a moon high in the south-west gives a faint blue key light.
  const Eigen::Vector3d to_moon = Eigen::Vector3d(-0.3, -0.5, 0.81).normalized();
  // Twilight blends the two, so light changes continuously with the hour.
  sun.direction_W = (daylight * to_sun + (1.0 - daylight) * to_moon).normalized();
  // Low sun is warm (more atmosphere on its path); it whitens by 30 deg.
  const double white = SmoothStep(0.0, 30.0 * kPi / 180, sun.elevation_rad);
  const Eigen::Vector3f warm(1.0f, 0.62f, 0.38f), noon(1.0f, 0.97f, 0.92f);
  const Eigen::Vector3f moon(0.10f, 0.12f, 0.18f);
  const float d = sun.daylight, w = static_cast<float>(white);
  sun.colour = d * ((1 - w) * warm + w * noon) + (1 - d) * moon;
  sun.ambient =
      d * Eigen::Vector3f(0.34f, 0.37f, 0.44f) + (1 - d) * Eigen::Vector3f(0.04f, 0.05f, 0.08f);
  const Eigen::Vector3f day_sky =
      (1 - w) * Eigen::Vector3f(0.85f, 0.6f, 0.45f) + w * Eigen::Vector3f(0.55f, 0.7f, 0.92f);
  sun.sky = d * day_sky + (1 - d) * Eigen::Vector3f(0.02f, 0.03f, 0.06f);
  return sun;
}

}  // namespace uavsim::render
