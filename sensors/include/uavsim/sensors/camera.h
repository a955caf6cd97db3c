// A camera, one of the parts a UAV carries (docs/rendering.md, "Sensors"): which UAVs carry it,
// where it points on its gimbal, its optics and resolution, and the channels it records. The
// scenario lists them (`[[sensors]]`, docs/scenario-keys.md); the paper's UAVs carry one, the
// nadir RGB camera a Camera is by default.
#pragma once

#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uavsim::sensors {

/// What a camera's frame holds.
enum class Channel {
  kRgb,           ///< 8-bit colour
  kDepth,         ///< distance along the optical axis, per pixel
  kSegmentation,  ///< a class per pixel: ground, building, vegetation, fire, smoke, ...
};

/// "rgb", "depth", "segmentation".
std::string_view ChannelName(Channel channel);
/// Every channel's name, in enum order.
std::vector<std::string> ChannelNames();
/// The channel named `name`, or nothing.
std::optional<Channel> ChannelFromName(std::string_view name);

struct Camera {
  std::string name = "nadir";
  /// The UAVs carrying it, by id; empty: every UAV of the fleet.
  std::vector<int> uavs;
  /// Gimbal pitch from the horizontal, negative down: -pi/2 looks straight down [rad].
  double pitch_rad = -std::numbers::pi / 2;
  /// Gimbal yaw from the body's heading, positive to the left (anticlockwise seen from above) [rad].
  double yaw_rad = 0.0;
  double vertical_fov_rad = 84.0 * std::numbers::pi / 180;  ///< Phantom 4 Pro's 84 deg
  int width = 224;                                          ///< [pixels]
  int height = 224;                                         ///< [pixels]
  std::vector<Channel> channels = {Channel::kRgb};

  /// Whether UAV `uav` carries it.
  bool CarriedBy(int uav) const;
  /// Whether its frames hold `channel`.
  bool Records(Channel channel) const;
};

/// The cameras UAV `uav` carries, in the order listed.
std::vector<const Camera*> CamerasOf(const std::vector<Camera>& cameras, int uav);

}  // namespace uavsim::sensors
