#include "uavsim/sensors/camera.h"

#include <algorithm>
#include <array>

namespace uavsim::sensors {
namespace {

constexpr std::array<Channel, 3> kChannels = {Channel::kRgb, Channel::kDepth, Channel::kSegmentation};

}  // namespace

std::string_view ChannelName(Channel channel) {
  switch (channel) {
    case Channel::kRgb:
      return "rgb";
    case Channel::kDepth:
      return "depth";
    case Channel::kSegmentation:
      return "segmentation";
  }
  return "?";
}

std::vector<std::string> ChannelNames() {
  std::vector<std::string> names;
  for (Channel c : kChannels) names.emplace_back(ChannelName(c));
  return names;
}

std::optional<Channel> ChannelFromName(std::string_view name) {
  for (Channel c : kChannels) {
    if (ChannelName(c) == name) return c;
  }
  return std::nullopt;
}

bool Camera::CarriedBy(int uav) const {
  return uavs.empty() || std::find(uavs.begin(), uavs.end(), uav) != uavs.end();
}

bool Camera::Records(Channel channel) const {
  return std::find(channels.begin(), channels.end(), channel) != channels.end();
}

std::vector<const Camera*> CamerasOf(const std::vector<Camera>& cameras, int uav) {
  std::vector<const Camera*> carried;
  for (const Camera& c : cameras) {
    if (c.CarriedBy(uav)) carried.push_back(&c);
  }
  return carried;
}

}  // namespace uavsim::sensors
