// The scenario's cameras ([[sensors]]): the paper's nadir RGB camera by default, lists of cameras
// with their keys defaulted, what a camera-less UAV does in the simulation, and the messages for
// each kind of bad camera.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/scenario_errors.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {
namespace {

using sensors::Channel;
using testing::ErrorOf;
using testing::ExpectMentions;

std::string TextError(const std::string& text) {
  return ErrorOf([&] { LoadScenarioText(text, "cams.toml"); });
}

TEST(Sensors, ThePapersUavsEachCarryTheNadirRgbCamera) {
  const Scenario s = LoadPaperScenario();
  ASSERT_EQ(s.sensors.size(), 1u);
  const sensors::Camera& c = s.sensors.front();
  const sensors::Camera defaults;
  EXPECT_EQ(c.name, "nadir");
  EXPECT_TRUE(c.uavs.empty());
  // To the bit: the paper's dataset frames are drawn from these.
  EXPECT_EQ(c.pitch_rad, -std::numbers::pi / 2);
  EXPECT_EQ(c.pitch_rad, defaults.pitch_rad);
  EXPECT_EQ(c.yaw_rad, 0.0);
  EXPECT_FALSE(std::signbit(c.yaw_rad));
  EXPECT_EQ(c.vertical_fov_rad, defaults.vertical_fov_rad);
  EXPECT_EQ(c.width, 224);
  EXPECT_EQ(c.height, 224);
  EXPECT_EQ(c.channels, std::vector<Channel>{Channel::kRgb});
  for (int uav = 0; uav < s.uav_count(); ++uav) EXPECT_TRUE(c.CarriedBy(uav));
}

TEST(Sensors, AListReplacesThePapersAndEachEntryTakesTheDefaultsItLeavesOut) {
  const Scenario s = LoadScenarioText(
      "[[sensors]]\n"
      "name = \"wide\"\n"
      "fov_deg = 100\n"
      "\n"
      "[[sensors]]\n"
      "name = \"forward\"\n"
      "uavs = [1, 4]\n"
      "pitch_deg = -20\n"
      "yaw_deg = 45\n"
      "width = 320\n"
      "height = 240\n"
      "outputs = [\"rgb\", \"depth\", \"segmentation\"]\n",
      "cams.toml");
  ASSERT_EQ(s.sensors.size(), 2u);
  const sensors::Camera& wide = s.sensors[0];
  EXPECT_EQ(wide.name, "wide");
  EXPECT_DOUBLE_EQ(wide.vertical_fov_rad, 100.0 * std::numbers::pi / 180);
  EXPECT_EQ(wide.pitch_rad, -std::numbers::pi / 2);
  EXPECT_EQ(wide.channels, std::vector<Channel>{Channel::kRgb});
  const sensors::Camera& forward = s.sensors[1];
  EXPECT_EQ(forward.uavs, (std::vector<int>{1, 4}));
  EXPECT_DOUBLE_EQ(forward.pitch_rad, -20.0 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(forward.yaw_rad, std::numbers::pi / 4);
  EXPECT_EQ(forward.width, 320);
  EXPECT_EQ(forward.height, 240);
  EXPECT_EQ(forward.channels, (std::vector<Channel>{Channel::kRgb, Channel::kDepth, Channel::kSegmentation}));
  EXPECT_EQ(sensors::CamerasOf(s.sensors, 4).size(), 2u);
  EXPECT_EQ(sensors::CamerasOf(s.sensors, 0).size(), 1u);

  // The resolved scenario lists every key of every camera, and reads back the same.
  const Scenario again = LoadScenarioText(s.resolved_toml, "resolved.toml");
  EXPECT_EQ(again.resolved_toml, s.resolved_toml);
  ASSERT_EQ(again.sensors.size(), 2u);
  EXPECT_EQ(again.sensors[1].uavs, forward.uavs);
  EXPECT_NE(s.resolved_toml.find("fov_deg = 100"), std::string::npos) << s.resolved_toml;
}

TEST(Sensors, ABadCameraIsNamedByFileLineAndWhatIsAllowed) {
  ExpectMentions(TextError("[[sensors]]\nuavs = [3, 10]\n"),
                 {"cams.toml:2:", "'sensors.uavs'", "10", "0 to 9"});
  ExpectMentions(TextError("[[sensors]]\nuavs = [3, 3]\n"), {"cams.toml:2:", "UAV 3 twice"});
  ExpectMentions(TextError("[[sensors]]\nuavs = \"some\"\n"), {"cams.toml:2:", "\"all\""});
  ExpectMentions(TextError("[[sensors]]\npitch_deg = -95\n"), {"cams.toml:2:", "[-90, 90]"});
  ExpectMentions(TextError("[[sensors]]\noutputs = [\"depth\"]\n"), {"cams.toml:2:", "must hold \"rgb\""});
  ExpectMentions(TextError("[[sensors]]\noutputs = [\"rgb\", \"thermal\"]\n"),
                 {"cams.toml:2:", "'thermal'", "rgb, depth, segmentation"});
  ExpectMentions(TextError("[[sensors]]\noutputs = [\"rgb\", \"rgb\"]\n"), {"cams.toml:2:", "twice"});
  ExpectMentions(TextError("[[sensors]]\nlens = 3\n"),
                 {"cams.toml:2:", "unknown key 'sensors.lens'", "in [[sensors]]", "pitch_deg"});
  ExpectMentions(TextError("[[sensors]]\nname = \"a\"\n\n[[sensors]]\nname = \"a\"\n"),
                 {"cams.toml:4:", "two cameras are named 'a'"});
  ExpectMentions(TextError("[[sensors]]\nname = \"a b\"\n"), {"cams.toml:2:", "letters, digits"});
  ExpectMentions(TextError("sensors = []\n"), {"cams.toml:1:", "lists no camera"});
  ExpectMentions(TextError("[sensors]\nname = \"a\"\n"), {"cams.toml:1:", "list of tables"});
  ExpectMentions(ErrorOf([] { LoadPaperScenario({ParseOverride("sensors.pitch_deg=0")}); }),
                 {"--set sensors.pitch_deg=0", "[[sensors]]", "whole list"});
}

TEST(Sensors, TheWholeListCanBeSetOnTheCommandLine) {
  const Scenario s = LoadPaperScenario({ParseOverride("sensors=[{name = \"low\", pitch_deg = -45}]")});
  ASSERT_EQ(s.sensors.size(), 1u);
  EXPECT_EQ(s.sensors[0].name, "low");
  EXPECT_DOUBLE_EQ(s.sensors[0].pitch_rad, -std::numbers::pi / 4);
}

TEST(Sensors, AUavWithoutACameraCapturesNothingAndExpectsNoFrames) {
  // Only UAV 0 films; the others fly the same plan.
  const Scenario s = LoadScenarioText("[[sensors]]\nuavs = [0]\n", "cams.toml");
  Simulation sim(s);
  while (sim.time_s() < 200.0) sim.Step();
  ASSERT_FALSE(sim.contents().empty());
  for (const world::Content& c : sim.contents()) EXPECT_EQ(c.uav, 0) << "content " << c.id;
  EXPECT_TRUE(sim.uavs()[0].films);
  EXPECT_FALSE(sim.uavs()[1].films);
  const scheduler::State state = sim.Snapshot(0);
  for (const scheduler::UavSnapshot& u : state.uavs) {
    const double expected = std::accumulate(u.expected_frames_per_epoch.begin(), u.expected_frames_per_epoch.end(), 0.0);
    if (u.id == 0) {
      EXPECT_GT(expected, 0.0);
    } else {
      EXPECT_EQ(expected, 0.0) << "UAV " << u.id;
    }
  }
}

}  // namespace
}  // namespace uavsim::engine
