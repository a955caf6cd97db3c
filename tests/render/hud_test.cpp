// The HUD: text stays in its measured box and takes the asked colour, battery bars grow with the
// charge and change colour at the thresholds, the composed HUD draws on large and tiny frames, and
// a UAV's marker rings the pixel where the renderer draws the UAV, in its state's colour.
#include "uavsim/render/hud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>

#include "uavsim/render/camera.h"
#include "uavsim/render/image.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/segmentation.h"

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

/// The centroid of the pixels within `window` of (u, v) that `pick` accepts, and their count.
struct Centroid {
  double u = 0, v = 0;
  int pixels = 0;
};
template <typename Pick>
Centroid CentroidOf(int width, int height, double u, double v, int window, Pick pick) {
  Centroid out;
  for (int y = static_cast<int>(v) - window; y <= static_cast<int>(v) + window; ++y) {
    for (int x = static_cast<int>(u) - window; x <= static_cast<int>(u) + window; ++x) {
      if (x < 0 || y < 0 || x >= width || y >= height || !pick(x, y)) continue;
      out.u += x + 0.5;
      out.v += y + 0.5;
      ++out.pixels;
    }
  }
  if (out.pixels > 0) {
    out.u /= out.pixels;
    out.v /= out.pixels;
  }
  return out;
}
/// The centroid of the pixels of exactly colour `c` near (u, v).
Centroid ColourCentroid(const RgbImage& image, Rgb c, double u, double v, int window) {
  return CentroidOf(image.width, image.height, u, v, window, [&](int x, int y) {
    return Near(&image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3], c, 0);
  });
}

TEST(HudTest, AMarkerRingsItsPixelAndLeavesTheUavVisible) {
  Hud hud;
  const RgbImage before = Filled(1280, 720, 128);
  RgbImage image = before;
  const UavMarker marker{400.3, 250.7, 7, MarkerState::kFlying};
  hud.DrawMarkers(image, {marker});
  const Centroid ring = ColourCentroid(image, kMarkerFlying, marker.u, marker.v, 20);
  // A ring 2.5 px thick of radius 9 px covers about 140 pixels, most of them fully.
  ASSERT_GT(ring.pixels, 60);
  // Half a pixel: full-coverage pixels lie symmetric about the centre up to the pixel grid.
  EXPECT_NEAR(ring.u, marker.u, 0.5);
  EXPECT_NEAR(ring.v, marker.v, 0.5);
  int inside_changed = 0, label_white = 0, lower_left_changed = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t k = (static_cast<std::size_t>(y) * image.width + x) * 3;
      const bool changed = image.rgb[k] != before.rgb[k];
      const double du = x + 0.5 - marker.u, dv = y + 0.5 - marker.v;
      // Inside the ring's outline (2.25 px of ring, 1 px of outline, 0.75 px for a pixel's
      // corner) the frame is untouched: the UAV itself still shows.
      inside_changed += changed && std::hypot(du, dv) < kMarkerRadiusPx - 4.0;
      // The id at the upper right, off the ring; nothing at the lower left beyond the ring.
      label_white += du > 5 && du < 40 && dv < -5 && dv > -45 && image.rgb[k] > 220;
      lower_left_changed += changed && du < -kMarkerRadiusPx - 3 && dv > kMarkerRadiusPx + 3;
    }
  }
  EXPECT_EQ(inside_changed, 0);
  EXPECT_GT(label_white, 10);
  EXPECT_EQ(lower_left_changed, 0);
}

TEST(HudTest, AMarkersColourIsItsState) {
  Hud hud;
  RgbImage image = Filled(1280, 720, 128);
  hud.DrawMarkers(image, {{200, 300, 0, MarkerState::kFlying},
                          {600, 300, 1, MarkerState::kOnPanel},
                          {1000, 300, 2, MarkerState::kFalling}});
  const Rgb colours[] = {kMarkerFlying, kChargingYellow, kBatteryRed};
  for (int m = 0; m < 3; ++m) {
    for (int c = 0; c < 3; ++c) {
      const int pixels = ColourCentroid(image, colours[c], 200 + 400 * m, 300, 20).pixels;
      if (c == m) {
        EXPECT_GT(pixels, 60) << "marker " << m;
      } else {
        EXPECT_EQ(pixels, 0) << "marker " << m << " in colour " << c;
      }
    }
  }
  // Off the image, far or near, or not a number: clipped or skipped, never out of bounds.
  hud.DrawMarkers(image, {{-5, 3, 3, MarkerState::kFlying},
                          {1e12, -1e12, 4, MarkerState::kFlying},
                          {std::nan(""), 10, 5, MarkerState::kFlying}});
  EXPECT_EQ(image.rgb.size(), 1280u * 720u * 3u);
}

// The chain the overview video takes: the renderer draws a UAV, ProjectToPixel gives the marker's
// pixel, and the ring is centred on the UAV as drawn.
TEST(HudTest, AMarkerIsDrawnWhereTheRendererDrawsTheUav) {
  if (!std::filesystem::is_regular_file(std::filesystem::path(UAVSIM_ASSETS_DIR) / "models" / "quadrotor.obj")) {
    GTEST_SKIP() << "no authored assets in " << UAVSIM_ASSETS_DIR;
  }
  AssetLibrary assets(UAVSIM_ASSETS_DIR);
  OsMesaBackend backend(assets);
  SceneSpec scene;
  scene.map = {125.0, 1};
  scene.regions = {{"ground_grass", world::RegionState::kDefault}};
  backend.SetScene(scene);
  SceneSnapshot snapshot;
  snapshot.atmosphere.haze_density_per_m = 0.0;
  const Eigen::Vector3d p_W(70.0, 55.0, 20.0);
  snapshot.uavs = {{p_W, Eigen::Quaterniond::Identity()}};
  // The overview's 50 deg at 1280 x 720, 40 m from the UAV: it spans some 8 pixels.
  CameraView view;
  view.spec.width = 1280;
  view.spec.height = 720;
  view.spec.vertical_fov_rad = 50.0 * std::numbers::pi / 180;
  view.spec.near_m = 2.0;
  view.pose = LookAtCameraPose(p_W + Eigen::Vector3d(-10.0, -30.0, 25.0), p_W + Eigen::Vector3d(3.0, 0.0, -2.0));
  Frame frame;
  backend.Render(snapshot, view, {false, true}, &frame);
  const auto pixel = ProjectToPixel(view.spec, view.pose, p_W);
  ASSERT_TRUE(pixel.has_value());
  const Centroid uav = CentroidOf(frame.segmentation.width, frame.segmentation.height, pixel->x(), pixel->y(),
                                  20, [&](int x, int y) {
                                    return frame.segmentation.class_id[static_cast<std::size_t>(y) * 1280 + x] ==
                                           static_cast<std::uint8_t>(SegClass::kUav);
                                  });
  ASSERT_GT(uav.pixels, 10);
  Hud hud;
  hud.DrawMarkers(frame.rgb, {{pixel->x(), pixel->y(), 0, MarkerState::kFlying}});
  const Centroid ring = ColourCentroid(frame.rgb, kMarkerFlying, pixel->x(), pixel->y(), 20);
  ASSERT_GT(ring.pixels, 60);
  // One pixel: the UAV's drawn pixels centre on its projected centre of mass within a pixel (its
  // mesh is symmetric about it), and the ring on the marker's pixel within half a pixel.
  EXPECT_NEAR(ring.u, uav.u, 1.0);
  EXPECT_NEAR(ring.v, uav.v, 1.0);
}

TEST(HudTest, TheClockAloneCaptionsACameraView) {
  Hud hud;
  const RgbImage before = Filled(640, 480, 128);
  RgbImage image = before;
  hud.DrawClock(image, 61.0, "UAV 3 \u00b7 97 m \u00b7 100 % \u00b7 survey");
  // Top left only: the rest of the view is left as it was.
  int changed_top_left = 0, changed_elsewhere = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t k = (static_cast<std::size_t>(y) * image.width + x) * 3;
      const bool changed = image.rgb[k] != before.rgb[k];
      (x < image.width / 2 && y < image.height / 4 ? changed_top_left : changed_elsewhere) += changed;
    }
  }
  EXPECT_GT(changed_top_left, 1000);
  EXPECT_EQ(changed_elsewhere, 0);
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
