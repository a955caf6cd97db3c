// The HUD: text stays in its measured box and takes the asked colour, battery bars grow with the
// charge and change colour at the thresholds, the composed HUD draws on large and tiny frames.
#include "uavsim/render/hud.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "uavsim/render/image.h"

namespace uavsim::render {
namespace {

RgbImage Filled(int width, int height, std::uint8_t grey) {
  return RgbImage{width, height, std::vector<std::uint8_t>(width * height * 3, grey)};
}

bool Near(const std::uint8_t* p, Rgb c, int tolerance) {
  return std::abs(p[0] - c.r) <= tolerance && std::abs(p[1] - c.g) <= tolerance &&
         std::abs(p[2] - c.b) <= tolerance;
}

/// Pixels of row y with exactly colour c.
int CountInRow(const RgbImage& image, int y, Rgb c) {
  int count = 0;
  for (int x = 0; x < image.width; ++x) count += Near(&image.rgb[(y * image.width + x) * 3], c, 0);
  return count;
}

int CountChanged(const RgbImage& before, const RgbImage& after) {
  int changed = 0;
  for (std::size_t i = 0; i < before.rgb.size(); i += 3) {
    changed += before.rgb[i] != after.rgb[i] || before.rgb[i + 1] != after.rgb[i + 1] ||
               before.rgb[i + 2] != after.rgb[i + 2];
  }
  return changed;
}

/// Ten UAVs over the whole range of states and five towers, as in the paper's scenario.
HudState SampleState() {
  HudState state;
  state.t_s = 5025.7;
  state.policy = "lookahead (horizon 3)";
  state.uav_soc = {0.92, 0.74, 0.55, 0.48, 0.31, 0.22, 0.15, 0.06, 0.64, 0.0};
  state.uav_charging = {false, false, true, false, false, true, true, false, false, false};
  state.uav_dead = {false, false, false, false, false, false, false, false, false, true};
  state.tower_frames = {1840, 920, 2400, 310, 0};
  state.max_tower_frames = 2400;
  return state;
}

TEST(HudTest, FormatsTheClock) {
  EXPECT_EQ(FormatClock(5025.7), "t = 01:23:45");
  EXPECT_EQ(FormatClock(0), "t = 00:00:00");
  EXPECT_EQ(FormatClock(-3), "t = 00:00:00");
  EXPECT_EQ(FormatClock(360000), "t = 100:00:00");
}

TEST(HudTest, TextStaysInItsBoxAndTakesTheColour) {
  Hud hud;
  const Rgb white{255, 255, 255};
  const int x = 20, y = 15, size = 24;
  const std::string text = "UAV 7 Hgjy";
  const TextExtent box = hud.MeasureText(text, size);
  ASSERT_GT(box.width, 0);
  ASSERT_GT(box.height, 0);
  const RgbImage before = Filled(240, 80, 30);
  RgbImage image = before;
  hud.DrawText(image, x, y, text, size, white);
  int changed = 0, near_white = 0;
  for (int j = 0; j < image.height; ++j) {
    for (int i = 0; i < image.width; ++i) {
      const std::size_t k = (static_cast<std::size_t>(j) * image.width + i) * 3;
      if (image.rgb[k] == before.rgb[k]) continue;
      ++changed;
      EXPECT_TRUE(i >= x && i < x + box.width && j >= y && j < y + box.height)
          << "pixel (" << i << ", " << j << ") outside the box";
      // 8 of 255: a glyph stem's interior has full coverage, so it is the colour itself.
      near_white += Near(&image.rgb[k], white, 8);
    }
  }
  EXPECT_GT(changed, 100);
  EXPECT_GT(near_white, 20);
}

TEST(HudTest, TextClipsAtTheImageEdge) {
  Hud hud;
  RgbImage image = Filled(40, 20, 0);
  hud.DrawText(image, -10, -5, "clipped text", 30, Rgb{255, 0, 0});  // must not write outside
  hud.DrawText(image, 30, 15, "clipped", 30, Rgb{255, 0, 0});
  EXPECT_EQ(image.rgb.size(), 40u * 20u * 3u);
  EXPECT_THROW(hud.MeasureText("x", 0), std::invalid_argument);
}

TEST(HudTest, BatteryBarLengthAndColourFollowTheCharge) {
  RgbImage image = Filled(300, 40, 0);
  const int bar_w = 200;
  DrawBatteryBar(image, 10, 5, bar_w, 10, 0.25, false);
  DrawBatteryBar(image, 10, 25, bar_w, 10, 0.75, false);
  const int amber = CountInRow(image, 10, kBatteryAmber);
  const int green = CountInRow(image, 30, kBatteryGreen);
  EXPECT_EQ(CountInRow(image, 10, kBatteryGreen), 0);
  EXPECT_GT(amber, 0);
  EXPECT_LT(amber, green);
  EXPECT_EQ(amber, bar_w / 4);
  EXPECT_EQ(green, bar_w * 3 / 4);
  EXPECT_EQ(BatteryColour(0.51).r, kBatteryGreen.r);
  EXPECT_EQ(BatteryColour(0.5).r, kBatteryAmber.r);
  EXPECT_EQ(BatteryColour(0.2).r, kBatteryAmber.r);
  EXPECT_EQ(BatteryColour(0.19).r, kBatteryRed.r);
}

TEST(HudTest, DrawsOnVideoAndTinyFrames) {
  Hud hud;
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{224, 224}, std::pair{2, 2}}) {
    const RgbImage before = Filled(w, h, 128);
    RgbImage image = before;
    hud.DrawHud(image, SampleState());
    EXPECT_GT(CountChanged(before, image), 0) << w << " x " << h;
  }
  HudState empty;  // no UAVs, no towers: the clock alone
  RgbImage image = Filled(320, 180, 128);
  hud.DrawHud(image, empty);
  EXPECT_GT(CountChanged(Filled(320, 180, 128), image), 0);
}

TEST(HudTest, ChargingUavsCarryTheBolt) {
  Hud hud;
  HudState state = SampleState();
  RgbImage charging = Filled(1280, 720, 128);
  hud.DrawHud(charging, state);
  state.uav_charging.assign(state.uav_charging.size(), false);
  RgbImage none = Filled(1280, 720, 128);
  hud.DrawHud(none, state);
  int yellow_charging = 0, yellow_none = 0;
  for (std::size_t k = 0; k < charging.rgb.size(); k += 3) {
    yellow_charging += Near(&charging.rgb[k], kChargingYellow, 0);
    yellow_none += Near(&none.rgb[k], kChargingYellow, 0);
  }
  EXPECT_GT(yellow_charging, 3 * 20);  // three bolts, each well over 20 full-coverage pixels
  EXPECT_EQ(yellow_none, 0);
}

TEST(HudTest, MismatchedUavVectorsThrow) {
  Hud hud;
  HudState state = SampleState();
  state.uav_dead.pop_back();
  RgbImage image = Filled(1280, 720, 128);
  EXPECT_THROW(hud.DrawHud(image, state), std::invalid_argument);
}

TEST(HudTest, MissingFontNamesTheFile) {
  HudFonts fonts;
  fonts.mono = "/nonexistent_uavsim_fonts/Mono.ttf";
  try {
    Hud hud(fonts);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(fonts.mono.string()), std::string::npos)
        << error.what();
  }
}

// A sample for people to look at: the HUD over mid-grey at the video's size.
TEST(HudTest, WritesASample) {
  Hud hud;
  RgbImage image = Filled(1280, 720, 128);
  hud.DrawHud(image, SampleState());
  WritePng("/tmp/hud_sample.png", image);
  RgbImage tiny = Filled(224, 224, 128);
  hud.DrawHud(tiny, SampleState());
  WritePng("/tmp/hud_sample_224.png", tiny);
}

}  // namespace
}  // namespace uavsim::render
