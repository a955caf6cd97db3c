// The HUD: text stays in its measured box and takes the asked colour, clipped text and markers
// paint inside the image what they paint there unclipped, battery bars grow with the charge and
// change colour at the thresholds, the composed HUD puts every UAV's bar, label and charge, every
// tower's data bar and count and the clock where its layout says, past 20 UAVs and 10 towers
// their summaries (counts, a charge histogram, the most, mean and least frames) where theirs says,
// a UAV's marker rings the pixel where the renderer draws the UAV, in its state's colour, and a
// district's outline follows its edges.
#include "uavsim/render/hud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/render/camera.h"
#include "uavsim/render/image.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/segmentation.h"

namespace uavsim::render {
namespace {

// What hud.h does not name, from render/src/hud.cpp: the text colours, the data bars' blue, and
// the panels' dark blue-grey (14, 18, 26) at 60 % over the tests' mid-grey 128, (60, 62, 67) by
// the blend's integer rounding.
constexpr Rgb kTextWhite{240, 240, 240};
constexpr Rgb kTextSoft{170, 196, 222};
constexpr Rgb kDataBlue{66, 165, 245};
constexpr Rgb kPanelOverGrey{60, 62, 67};

RgbImage Filled(int width, int height, Rgb c) {
  RgbImage image{width, height, {}};
  image.rgb.reserve(static_cast<std::size_t>(width) * height * 3);
  for (int i = 0; i < width * height; ++i) image.rgb.insert(image.rgb.end(), {c.r, c.g, c.b});
  return image;
}
RgbImage Filled(int width, int height, std::uint8_t grey) {
  return Filled(width, height, Rgb{grey, grey, grey});
}

const std::uint8_t* At(const RgbImage& image, int x, int y) {
  return image.rgb.data() + (static_cast<std::size_t>(y) * image.width + x) * 3;
}

bool Near(const std::uint8_t* p, Rgb c, int tolerance) {
  return std::abs(p[0] - c.r) <= tolerance && std::abs(p[1] - c.g) <= tolerance &&
         std::abs(p[2] - c.b) <= tolerance;
}

bool Same(Rgb a, Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

/// Pixels of row y with exactly colour c.
int CountInRow(const RgbImage& image, int y, Rgb c) {
  int count = 0;
  for (int x = 0; x < image.width; ++x) count += Near(At(image, x, y), c, 0);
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

/// Pixels of exactly colour c in [x, x + w) x [y, y + h).
int CountIn(const RgbImage& image, int x, int y, int w, int h, Rgb c) {
  int count = 0;
  for (int j = y; j < y + h; ++j) {
    for (int i = x; i < x + w; ++i) count += Near(At(image, i, j), c, 0);
  }
  return count;
}

RgbImage Crop(const RgbImage& image, int x, int y, int w, int h) {
  RgbImage out{w, h, {}};
  for (int j = y; j < y + h; ++j)
    out.rgb.insert(out.rgb.end(), At(image, x, j), At(image, x + w, j));
  return out;
}

/// A rectangle of pixels [x, x + w) x [y, y + h).
struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};

/// The rectangles that the pixels of exactly colour `c` form: each run of it in a row, stacked
/// with the same run in the rows below; top to bottom, then left to right.
std::vector<Rect> RectsOf(const RgbImage& image, Rgb c) {
  std::vector<Rect> done, open;
  for (int y = 0; y <= image.height; ++y) {
    std::vector<Rect> runs;
    for (int x = 0; y < image.height && x < image.width; ++x) {
      if (!Near(At(image, x, y), c, 0)) continue;
      const int x0 = x;
      while (x + 1 < image.width && Near(At(image, x + 1, y), c, 0)) ++x;
      runs.push_back({x0, y, x + 1 - x0, 1});
    }
    std::vector<Rect> still_open;
    for (Rect r : open) {
      const auto run = std::find_if(runs.begin(), runs.end(),
                                    [&](const Rect& s) { return s.x == r.x && s.w == r.w; });
      if (run == runs.end()) {
        done.push_back(r);
        continue;
      }
      ++r.h;
      still_open.push_back(r);
      runs.erase(run);
    }
    still_open.insert(still_open.end(), runs.begin(), runs.end());
    open = std::move(still_open);
  }
  std::sort(done.begin(), done.end(),
            [](const Rect& a, const Rect& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return done;
}

/// Expects `image` to show `text` with its box's top-left corner at (x, y) over the flat colour
/// `ground`: the pixels DrawText paints on a canvas of that colour, nothing else, in its box.
void ExpectText(Hud& hud, const RgbImage& image, int x, int y, const std::string& text, int size,
                Rgb colour, HudFont font, Rgb ground) {
  const TextExtent box = hud.MeasureText(text, size, font);
  RgbImage expected = Filled(box.width, box.height, ground);
  hud.DrawText(expected, 0, 0, text, size, colour, font);
  ASSERT_LE(x + box.width, image.width) << text;
  ASSERT_LE(y + box.height, image.height) << text;
  EXPECT_EQ(Crop(image, x, y, box.width, box.height).rgb, expected.rgb)
      << "\"" << text << "\" at (" << x << ", " << y << ")";
}

/// Ten UAVs over the whole range of states and five towers, as in the paper's scenario.
HudState SampleState() {
  HudState state;
  state.t_s = 5025.7;
  state.policy = "lookahead (horizon 3)";
  state.uav_soc = {0.92, 0.74, 0.55, 0.48, 0.31, 0.22, 0.15, 0.06, 0.64, 0.0};
  state.uav_charging = {false, false, true, false, false, true, true, false, false, false};
  state.uav_falling = {false, false, false, false, false, false, false, true, false, false};
  state.uav_dead = {false, false, false, false, false, false, false, false, false, true};
  state.tower_frames = {1840, 920, 2400, 310, 0};
  state.max_tower_frames = 2400;
  return state;
}

/// The fill colours of SampleState()'s live UAVs 0 to 8 by hud.h's thresholds (green above 50 %,
/// amber from 20 % to 50 %, red below); UAV 9 is dead, its bar unfilled.
const Rgb kSampleFill[] = {kBatteryGreen, kBatteryGreen, kBatteryGreen,
                           kBatteryAmber, kBatteryAmber, kBatteryAmber,
                           kBatteryRed,   kBatteryRed,   kBatteryGreen};
constexpr int kSampleLive = 9;

/// The battery bars DrawHud drew of SampleState() in `image`, each checked: one per live UAV and
/// nothing else in their colours, top to bottom in id order one row pitch apart, all from one x,
/// each filled to its charge's share of `bar_w` (to the pixel) in its threshold's colour.
std::vector<Rect> ExpectBatteryBars(const RgbImage& image, int bar_w) {
  const HudState state = SampleState();
  std::vector<Rect> bars;
  for (Rgb c : {kBatteryGreen, kBatteryAmber, kBatteryRed}) {
    for (const Rect& r : RectsOf(image, c)) bars.push_back(r);
  }
  std::sort(bars.begin(), bars.end(), [](const Rect& a, const Rect& b) { return a.y < b.y; });
  EXPECT_EQ(bars.size(), static_cast<std::size_t>(kSampleLive));
  if (bars.size() != static_cast<std::size_t>(kSampleLive)) return {};
  const int pitch = bars[1].y - bars[0].y;
  EXPECT_GT(pitch, bars[0].h);
  for (int i = 0; i < kSampleLive; ++i) {
    const Rect& bar = bars[i];
    EXPECT_EQ(bar.x, bars[0].x) << "UAV " << i;
    EXPECT_EQ(bar.y, bars[0].y + i * pitch) << "UAV " << i;
    EXPECT_EQ(bar.h, bars[0].h) << "UAV " << i;
    EXPECT_NEAR(bar.w, bar_w * state.uav_soc[i], 0.5) << "UAV " << i;
    EXPECT_TRUE(Near(At(image, bar.x, bar.y), kSampleFill[i], 0)) << "UAV " << i;
  }
  return bars;
}

/// The data bars DrawHud drew of SampleState() in `image`, each checked: one per tower with
/// frames (tower 4 has none), top to bottom one row pitch apart, all from one x, each
/// `bar_w` * tower_frames / max_tower_frames long (to the pixel).
std::vector<Rect> ExpectDataBars(const RgbImage& image, int bar_w) {
  const HudState state = SampleState();
  const std::vector<Rect> bars = RectsOf(image, kDataBlue);
  EXPECT_EQ(bars.size(), 4u);
  if (bars.size() != 4u) return {};
  const int pitch = bars[1].y - bars[0].y;
  EXPECT_GT(pitch, bars[0].h);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(bars[i].x, bars[0].x) << "tower " << i;
    EXPECT_EQ(bars[i].y, bars[0].y + i * pitch) << "tower " << i;
    EXPECT_EQ(bars[i].h, bars[0].h) << "tower " << i;
    EXPECT_NEAR(bars[i].w, bar_w * state.tower_frames[i] / state.max_tower_frames, 0.5)
        << "tower " << i;
  }
  return bars;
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

// What a clipped draw paints inside the image is what the same draw paints there on a canvas large
// enough to hold it all: nothing lost at the edge, nothing wrapped round into another row.
TEST(HudTest, TextClipsAtTheImageEdge) {
  Hud hud;
  const Rgb red{255, 0, 0};
  RgbImage image = Filled(40, 20, 0);
  hud.DrawText(image, -10, -5, "clipped text", 30, red);
  hud.DrawText(image, 30, 15, "clipped", 30, red);
  constexpr int kBorder = 200;  // more than either text reaches past the image
  RgbImage canvas = Filled(40 + 2 * kBorder, 20 + 2 * kBorder, 0);
  hud.DrawText(canvas, kBorder - 10, kBorder - 5, "clipped text", 30, red);
  hud.DrawText(canvas, kBorder + 30, kBorder + 15, "clipped", 30, red);
  const RgbImage inside = Crop(canvas, kBorder, kBorder, 40, 20);
  EXPECT_EQ(image.rgb, inside.rgb);
  // Both texts reach into the image and out of it, so the edge was clipped on every side.
  const int painted_inside = CountChanged(Filled(40, 20, 0), inside);
  EXPECT_GT(painted_inside, 40);
  EXPECT_GT(CountChanged(Filled(canvas.width, canvas.height, 0), canvas), painted_inside + 100);
  EXPECT_THROW(hud.MeasureText("x", 0), std::invalid_argument);
}

TEST(HudTest, BatteryBarLengthAndColourFollowTheCharge) {
  RgbImage image = Filled(300, 100, 0);
  const int bar_w = 200;
  DrawBatteryBar(image, 10, 5, bar_w, 10, 0.25, false);
  DrawBatteryBar(image, 10, 25, bar_w, 10, 0.75, false);
  DrawBatteryBar(image, 10, 45, bar_w, 10, 1.7, false);           // clamped to full
  DrawBatteryBar(image, 10, 65, bar_w, 10, std::nan(""), false);  // as empty
  EXPECT_EQ(CountInRow(image, 10, kBatteryGreen), 0);
  EXPECT_EQ(CountInRow(image, 10, kBatteryAmber), bar_w / 4);
  EXPECT_EQ(CountInRow(image, 30, kBatteryGreen), bar_w * 3 / 4);
  EXPECT_EQ(CountInRow(image, 50, kBatteryGreen), bar_w);
  EXPECT_EQ(CountInRow(image, 70, kBatteryRed), 0);
  // Filled from the left: the fill's first pixel is the bar's.
  EXPECT_TRUE(Near(At(image, 10, 10), kBatteryAmber, 0));
  EXPECT_FALSE(Near(At(image, 10 + bar_w / 4, 10), kBatteryAmber, 0));
  // The empty part is the track, the same dark colour on every bar, over every bar's width alone.
  const std::uint8_t* track = At(image, 10 + bar_w - 1, 10);
  EXPECT_GT(track[0] + track[1] + track[2], 0);
  EXPECT_TRUE(Near(At(image, 10, 70), Rgb{track[0], track[1], track[2]}, 0));
  EXPECT_TRUE(Near(At(image, 10 + bar_w, 10), Rgb{0, 0, 0}, 0));
  EXPECT_TRUE(Near(At(image, 9, 10), Rgb{0, 0, 0}, 0));
  // A dead UAV's bar is grey, half over what is under it (128 over black), with no fill whatever
  // its charge.
  DrawBatteryBar(image, 10, 85, bar_w, 10, 0.9, true);
  EXPECT_EQ(CountInRow(image, 90, Rgb{64, 64, 64}), bar_w);
  // The thresholds of hud.h: green above 50 %, amber from 20 % to 50 %, red below.
  EXPECT_TRUE(Same(BatteryColour(1.0), kBatteryGreen));
  EXPECT_TRUE(Same(BatteryColour(0.51), kBatteryGreen));
  EXPECT_TRUE(Same(BatteryColour(0.5), kBatteryAmber));
  EXPECT_TRUE(Same(BatteryColour(0.2), kBatteryAmber));
  EXPECT_TRUE(Same(BatteryColour(0.19), kBatteryRed));
  EXPECT_TRUE(Same(BatteryColour(0.0), kBatteryRed));
}

// The HUD at the video's 1280 x 720, the size it is laid out for (render/src/hud.cpp, scale 1):
// the clock panel 16 px in from the top left, its text 10 px inside, the 30 px clock over the
// 18 px policy 4 px apart; 12 px below it the battery panel: its title and, 8 px under it, a row
// of 28 px per UAV, its label, 8 px on its 150 x 14 bar, 8 px on its charge and 8 px on the
// bolt's box (4/5 of a row tall, 3/5 of that wide); 16 px in from the bottom right the towers'
// panel: its title, then a row of 28 px per tower, its label, a 200 x 14 bar and its count
// right-aligned. The sizes of text come from MeasureText; everything else is those numbers.
TEST(HudTest, DrawHudPutsEveryBarLabelAndCountWhereItsLayoutSays) {
  Hud hud;
  const HudState state = SampleState();
  RgbImage image = Filled(1280, 720, 128);
  hud.DrawHud(image, state);
  const int margin = 16, pad = 10, gap = 8, row_h = 28, bar_h = 14;
  const Rgb panel = kPanelOverGrey;

  // The clock and the policy.
  const TextExtent clock = hud.MeasureText("t = 01:23:45", 30, HudFont::kMono);
  const std::string policy = "policy: lookahead (horizon 3)";
  const TextExtent caption = hud.MeasureText(policy, 18);
  ExpectText(hud, image, margin + pad, margin + pad, "t = 01:23:45", 30, kTextWhite, HudFont::kMono,
             panel);
  ExpectText(hud, image, margin + pad, margin + pad + clock.height + 4, policy, 18, kTextSoft,
             HudFont::kSans, panel);
  const Rect clock_panel{margin, margin, std::max(clock.width, caption.width) + 2 * pad,
                         2 * pad + clock.height + 4 + caption.height};

  // A row per UAV: its label and charge in white (grey once dead), its bar, the bolt if charging.
  const int n = static_cast<int>(state.uav_soc.size());
  const int top = clock_panel.y + clock_panel.h + 12;
  const TextExtent title = hud.MeasureText("Battery", 15);
  ExpectText(hud, image, margin + pad, top + pad, "Battery", 15, kTextSoft, HudFont::kSans, panel);
  const int first_row = top + pad + title.height + gap;
  const int x_bar = margin + pad + hud.MeasureText("UAV 9", 15).width + gap, bar_w = 150;
  const int x_value = x_bar + bar_w + gap;
  const int x_mark = x_value + gap +
                     std::max(hud.MeasureText("100 %", 15, HudFont::kMono).width,
                              hud.MeasureText("dead", 15, HudFont::kMono).width);
  const int mark_h = row_h * 4 / 5, mark_w = mark_h * 3 / 5;
  const Rect battery_panel{margin, top,
                           std::max(x_mark + mark_w + pad - margin, title.width + 2 * pad),
                           2 * pad + title.height + gap + n * row_h};
  const std::vector<Rect> bars = ExpectBatteryBars(image, bar_w);
  ASSERT_EQ(bars.size(), static_cast<std::size_t>(kSampleLive));
  const char* charges[] = {" 92 %", " 74 %", " 55 %", " 48 %", " 31 %",
                           " 22 %", " 15 %", "  6 %", " 64 %", "dead"};
  int bolts = 0;
  for (int i = 0; i < n; ++i) {
    const int row_y = first_row + i * row_h, bar_y = row_y + (row_h - bar_h) / 2;
    const bool dead = state.uav_dead[i];
    const std::string label = "UAV " + std::to_string(i);
    const int text_y = row_y + (row_h - hud.MeasureText(label, 15).height) / 2;
    const Rgb text = dead ? kDeadGrey : kTextWhite;
    ExpectText(hud, image, margin + pad, text_y, label, 15, text, HudFont::kSans, panel);
    ExpectText(hud, image, x_value, text_y, charges[i], 15, text, HudFont::kMono, panel);
    if (dead) {
      // No fill: a grey track, kDeadGrey at half over the panel (to the blend's rounding).
      EXPECT_EQ(CountIn(image, x_bar, bar_y, bar_w, bar_h, Rgb{94, 95, 97}) +
                    CountIn(image, x_bar, bar_y, bar_w, bar_h, Rgb{94, 95, 98}),
                bar_w * bar_h)
          << label;
    } else {
      EXPECT_EQ(bars[i].x, x_bar) << label;
      EXPECT_EQ(bars[i].y, bar_y) << label;
      EXPECT_EQ(bars[i].h, bar_h) << label;
      // Past the fill, the dark track to the bar's end.
      const std::uint8_t* end = At(image, x_bar + bar_w - 1, bar_y);
      EXPECT_LT(end[0] + end[1] + end[2], panel.r + panel.g + panel.b) << label;
    }
    EXPECT_TRUE(Near(At(image, x_bar + bar_w, bar_y), panel, 0)) << label;
    const int bolt =
        CountIn(image, x_mark, row_y + (row_h - mark_h) / 2, mark_w, mark_h, kChargingYellow);
    bolts += bolt;
    if (state.uav_charging[i] && !dead) {
      EXPECT_GT(bolt, 20) << label;  // a bolt's full-coverage pixels, some 60 of 286
    } else {
      EXPECT_EQ(bolt, 0) << label;
    }
  }
  int yellow = 0;
  for (std::size_t k = 0; k < image.rgb.size(); k += 3)
    yellow += Near(&image.rgb[k], kChargingYellow, 0);
  EXPECT_EQ(yellow, bolts);  // no bolt outside its box

  // A row per tower: its label, its bar, its count right-aligned to the widest.
  const int towers = static_cast<int>(state.tower_frames.size());
  const TextExtent towers_title = hud.MeasureText("Frames at towers", 15);
  const int tower_label_w = hud.MeasureText("Tower 4", 15).width;
  const int count_w = hud.MeasureText("2400", 15, HudFont::kMono).width;
  const int data_w = 200;
  const int towers_w = std::max(pad + tower_label_w + gap + data_w + gap + count_w + pad,
                                towers_title.width + 2 * pad);
  const int towers_h = 2 * pad + towers_title.height + gap + towers * row_h;
  const Rect towers_panel{1280 - margin - towers_w, 720 - margin - towers_h, towers_w, towers_h};
  ExpectText(hud, image, towers_panel.x + pad, towers_panel.y + pad, "Frames at towers", 15,
             kTextSoft, HudFont::kSans, panel);
  const int x_data = towers_panel.x + pad + tower_label_w + gap;
  const std::vector<Rect> data = ExpectDataBars(image, data_w);
  ASSERT_EQ(data.size(), 4u);
  const char* counts[] = {"1840", "920", "2400", "310", "0"};
  for (int i = 0; i < towers; ++i) {
    const int row_y = towers_panel.y + pad + towers_title.height + gap + i * row_h;
    const int bar_y = row_y + (row_h - bar_h) / 2;
    const std::string label = "Tower " + std::to_string(i);
    const int text_y = row_y + (row_h - hud.MeasureText(label, 15).height) / 2;
    ExpectText(hud, image, towers_panel.x + pad, text_y, label, 15, kTextWhite, HudFont::kSans,
               panel);
    ExpectText(
        hud, image,
        x_data + data_w + gap + count_w - hud.MeasureText(counts[i], 15, HudFont::kMono).width,
        text_y, counts[i], 15, kTextWhite, HudFont::kMono, panel);
    if (i < 4) {
      EXPECT_EQ(data[i].x, x_data) << label;
      EXPECT_EQ(data[i].y, bar_y) << label;
      EXPECT_EQ(data[i].h, bar_h) << label;
    } else {  // no frames: the empty track alone
      const std::uint8_t* track = At(image, x_data, bar_y);
      EXPECT_LT(track[0] + track[1] + track[2], panel.r + panel.g + panel.b) << label;
    }
    EXPECT_TRUE(Near(At(image, x_data + data_w, bar_y), panel, 0)) << label;
  }

  // The three panels span their rectangles, corner to corner, and nothing is drawn outside them.
  const Rgb grey{128, 128, 128};
  for (const Rect& r : {clock_panel, battery_panel, towers_panel}) {
    for (const auto& [x, y] :
         {std::pair{r.x, r.y}, std::pair{r.x + r.w - 1, r.y}, std::pair{r.x, r.y + r.h - 1},
          std::pair{r.x + r.w - 1, r.y + r.h - 1}}) {
      EXPECT_TRUE(Near(At(image, x, y), panel, 0)) << "(" << x << ", " << y << ")";
    }
  }
  int outside = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      bool in_panel = false;
      for (const Rect& r : {clock_panel, battery_panel, towers_panel})
        in_panel = in_panel || (x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h);
      outside += !in_panel && !Near(At(image, x, y), grey, 0);
    }
  }
  EXPECT_EQ(outside, 0);
}

// Scaled to the image: a 224 x 224 frame is 0.175 of the design's width, so 150 px bars are 26 px
// and 200 px data bars 35, each still filled in proportion, and a 2 x 2 frame takes the panels'
// corner without failing.
TEST(HudTest, DrawsTinyFramesInProportion) {
  Hud hud;
  RgbImage image = Filled(224, 224, 128);
  hud.DrawHud(image, SampleState());
  const std::vector<Rect> bars = ExpectBatteryBars(image, 26);
  const std::vector<Rect> data = ExpectDataBars(image, 35);
  ASSERT_FALSE(bars.empty());
  ASSERT_FALSE(data.empty());
  EXPECT_LT(bars[0].x + 26, image.width / 2);  // batteries on the left, towers on the right
  EXPECT_GT(data[0].x, image.width / 2);
  RgbImage two = Filled(2, 2, 128);
  hud.DrawHud(two, SampleState());
  EXPECT_GT(CountChanged(Filled(2, 2, 128), two), 0);
}

// No UAVs, no towers: the clock panel alone, at the top left.
TEST(HudTest, AnEmptyRunGetsTheClockAlone) {
  Hud hud;
  const RgbImage before = Filled(320, 180, 128);
  RgbImage image = before;
  hud.DrawHud(image, HudState{});
  int top_left = 0, elsewhere = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool changed = !Near(At(image, x, y), Rgb{128, 128, 128}, 0);
      (x < image.width / 2 && y < image.height / 2 ? top_left : elsewhere) += changed;
    }
  }
  EXPECT_GT(top_left, 100);
  EXPECT_EQ(elsewhere, 0);
}

// A data bar is the tower's frames over the run's most, clamped to full; without a scale
// (max_tower_frames at most 0) every bar is empty.
TEST(HudTest, DataBarsFollowTheRunsScale) {
  Hud hud;
  HudState state;
  state.tower_frames = {3000, 1200};
  state.max_tower_frames = 2400;
  RgbImage image = Filled(1280, 720, 128);
  hud.DrawHud(image, state);
  const std::vector<Rect> bars = RectsOf(image, kDataBlue);
  ASSERT_EQ(bars.size(), 2u);
  EXPECT_EQ(bars[0].w, 200);
  EXPECT_EQ(bars[1].w, 100);
  state.max_tower_frames = 0;
  image = Filled(1280, 720, 128);
  hud.DrawHud(image, state);
  EXPECT_TRUE(RectsOf(image, kDataBlue).empty());
}

/// A city's fleet: 1,000 UAVs, 10 of them dead, the 990 alive in tenths of charge as
/// kFleetBins says, 87 of them charging, 2 falling; 100 towers holding 10 times a permutation
/// of 0-99 frames, tower 60 raised to tie tower 27's most (990), on a scale of 1,200.
constexpr int kFleetBins[kChargeBins] = {10, 20, 40, 60, 80, 100, 120, 160, 200, 200};
HudState CityState() {
  HudState state;
  state.t_s = 3600;
  state.policy = "proposed";
  for (int b = 0; b < kChargeBins; ++b) {
    for (int k = 0; k < kFleetBins[b]; ++k) state.uav_soc.push_back(0.1 * b + 0.05);
  }
  state.uav_soc.resize(1000, 0.0);  // the dead
  for (int i = 0; i < 1000; ++i) {
    state.uav_charging.push_back(i < 990 && i % 11 == 3 && i / 11 < 87);
    state.uav_falling.push_back(i == 4 || i == 5);
    state.uav_dead.push_back(i >= 990);
  }
  for (int i = 0; i < 100; ++i) state.tower_frames.push_back(10.0 * (37 * i % 100));
  state.tower_frames[60] = 990;
  state.max_tower_frames = 1200;
  state.view = "district x 6.0-8.0 km, y 3.0-5.0 km: 61 of 990 UAVs";
  return state;
}

// Past 20 UAVs and 10 towers (hud.h), the HUD at 1280 x 720 summarises them where the paper's
// rows are: under the clock and policy (and the district line under them, 4 px apart in 18 px
// soft text), 12 px down, a panel of the fleet: 10 px in, its title in 15 px soft text, 8 px under
// it the counts in white, 8 px under them the chart's title, 8 px under it each column's count
// in 12 px mono, centred over its column, and 2 px under them the columns, 20 x 100 px at a
// 26 px pitch, each filled from the bottom to its count's share of the fullest in the colour of
// its tenth's middle, 4 px under them the axis. At the bottom right the towers' panel: its title
// with the total, then three 28 px rows of a label, a 200 x 14 data bar and the count, right
// aligned: the most (the first tower holding it), the mean, the least.
TEST(HudTest, ALargeFleetAndManyTowersAreSummarisedWhereTheirRowsWere) {
  Hud hud;
  const HudState state = CityState();
  RgbImage image = Filled(1280, 720, 128);
  hud.DrawHud(image, state);
  const int margin = 16, pad = 10, gap = 8;
  const Rgb panel = kPanelOverGrey;

  const TextExtent clock = hud.MeasureText("t = 01:00:00", 30, HudFont::kMono);
  const TextExtent policy = hud.MeasureText("policy: proposed", 18);
  const int view_y = margin + pad + clock.height + 4 + policy.height + 4;
  ExpectText(hud, image, margin + pad, view_y, state.view, 18, kTextSoft, HudFont::kSans, panel);
  const int clock_h = view_y + hud.MeasureText(state.view, 18).height + pad - margin;

  const int top = margin + clock_h + 12;
  const std::string title = "Fleet of 1000 UAVs";
  const std::string counts = "alive 990 \u00b7 charging 87 \u00b7 falling 2 \u00b7 dead 10";
  const std::string chart = "Charge of the UAVs alive";
  const int x = margin + pad, title_y = top + pad;
  const int counts_y = title_y + hud.MeasureText(title, 15).height + gap;
  const int chart_y = counts_y + hud.MeasureText(counts, 15).height + gap;
  const int count_y = chart_y + hud.MeasureText(chart, 15).height + gap;
  const int column_y = count_y + hud.MeasureText("0123456789", 12, HudFont::kMono).height + 2;
  ExpectText(hud, image, x, title_y, title, 15, kTextSoft, HudFont::kSans, panel);
  ExpectText(hud, image, x, counts_y, counts, 15, kTextWhite, HudFont::kSans, panel);
  ExpectText(hud, image, x, chart_y, chart, 15, kTextSoft, HudFont::kSans, panel);
  const Rgb colours[kChargeBins] = {kBatteryRed,   kBatteryRed,   kBatteryAmber, kBatteryAmber,
                                    kBatteryAmber, kBatteryGreen, kBatteryGreen, kBatteryGreen,
                                    kBatteryGreen, kBatteryGreen};
  std::vector<Rect> columns;
  for (Rgb c : {kBatteryRed, kBatteryAmber, kBatteryGreen}) {
    for (const Rect& r : RectsOf(image, c)) columns.push_back(r);
  }
  std::sort(columns.begin(), columns.end(), [](const Rect& a, const Rect& b) { return a.x < b.x; });
  ASSERT_EQ(columns.size(), static_cast<std::size_t>(kChargeBins));
  for (int b = 0; b < kChargeBins; ++b) {
    const int height = static_cast<int>(std::lround(100.0 * kFleetBins[b] / 200));
    const Rect& column = columns[b];
    EXPECT_EQ(column.x, x + 26 * b) << "tenth " << b;
    EXPECT_EQ(column.w, 20) << "tenth " << b;
    EXPECT_EQ(column.y, column_y + 100 - height) << "tenth " << b;
    EXPECT_EQ(column.h, height) << "tenth " << b;
    EXPECT_TRUE(Near(At(image, column.x, column.y), colours[b], 0)) << "tenth " << b;
    // Above the fill, the dark track to the column's top.
    const std::uint8_t* track = At(image, column.x, column_y);
    if (height < 100) {
      EXPECT_LT(track[0] + track[1] + track[2], panel.r + panel.g + panel.b) << "tenth " << b;
    }
    const std::string count = std::to_string(kFleetBins[b]);
    const int count_w = hud.MeasureText(count, 12, HudFont::kMono).width;
    ExpectText(hud, image, column.x + (20 - count_w) / 2, count_y, count, 12, kTextWhite,
               HudFont::kMono, panel);
  }
  const int axis_y = column_y + 100 + 4;
  const int chart_w = 26 * kChargeBins - 6;
  ExpectText(hud, image, x, axis_y, "0 %", 12, kTextSoft, HudFont::kSans, panel);
  ExpectText(hud, image, x + chart_w - hud.MeasureText("100 %", 12).width, axis_y, "100 %", 12,
             kTextSoft, HudFont::kSans, panel);

  const std::string towers_title = "Frames at 100 towers, 50290 in all";
  const std::string labels[3] = {"most \u00b7 tower 27", "mean", "least \u00b7 tower 0"};
  const std::string values[3] = {"990", "503", "0"};
  int label_w = 0, count_w = 0;
  for (int k = 0; k < 3; ++k) {
    label_w = std::max(label_w, hud.MeasureText(labels[k], 15).width);
    count_w = std::max(count_w, hud.MeasureText(values[k], 15, HudFont::kMono).width);
  }
  const TextExtent towers_box = hud.MeasureText(towers_title, 15);
  const int towers_w =
      std::max(pad + label_w + gap + 200 + gap + count_w + pad, towers_box.width + 2 * pad);
  const int towers_h = 2 * pad + towers_box.height + gap + 3 * 28;
  const int panel_x = 1280 - margin - towers_w, panel_y = 720 - margin - towers_h;
  ExpectText(hud, image, panel_x + pad, panel_y + pad, towers_title, 15, kTextSoft, HudFont::kSans,
             panel);
  const int x_bar = panel_x + pad + label_w + gap;
  const std::vector<Rect> bars = RectsOf(image, kDataBlue);
  ASSERT_EQ(bars.size(), 2u);       // the least, 0 frames, is an empty track
  const int widths[2] = {165, 84};  // 200 px * 990 / 1200, * 502.9 / 1200
  for (int k = 0; k < 3; ++k) {
    const int row_y = panel_y + pad + towers_box.height + gap + k * 28;
    const int text_y = row_y + (28 - hud.MeasureText(labels[k], 15).height) / 2;
    ExpectText(hud, image, panel_x + pad, text_y, labels[k], 15, kTextWhite, HudFont::kSans, panel);
    ExpectText(hud, image,
               x_bar + 200 + gap + count_w - hud.MeasureText(values[k], 15, HudFont::kMono).width,
               text_y, values[k], 15, kTextWhite, HudFont::kMono, panel);
    if (k < 2) {
      EXPECT_EQ(bars[k].x, x_bar) << labels[k];
      EXPECT_EQ(bars[k].y, row_y + 7) << labels[k];
      EXPECT_EQ(bars[k].w, widths[k]) << labels[k];
      EXPECT_EQ(bars[k].h, 14) << labels[k];
    }
  }
}

// Twenty UAVs and ten towers still get a row each; one more of either gets the summary.
TEST(HudTest, RowsUpToTwentyUavsAndTenTowers) {
  Hud hud;
  const auto bars_and_data = [&](int uavs, int towers) {
    HudState state;
    state.uav_soc.assign(uavs, 0.9);
    state.uav_charging.assign(uavs, false);
    state.uav_falling.assign(uavs, false);
    state.uav_dead.assign(uavs, false);
    state.tower_frames.assign(towers, 10);
    state.max_tower_frames = 10;
    RgbImage image = Filled(1280, 720, 128);
    hud.DrawHud(image, state);
    return std::pair{RectsOf(image, kBatteryGreen).size(), RectsOf(image, kDataBlue).size()};
  };
  EXPECT_EQ(bars_and_data(20, 10), std::pair(std::size_t{20}, std::size_t{10}));
  // One column, the last tenth's; three data bars, all full.
  EXPECT_EQ(bars_and_data(21, 11), std::pair(std::size_t{1}, std::size_t{3}));
}

/// The distance from (u, v) to the segment from `a` to `b` [pixels].
double ToSegment(double u, double v, ImagePoint a, ImagePoint b) {
  const double du = b.u - a.u, dv = b.v - a.v;
  const double t = std::clamp(((u - a.u) * du + (v - a.v) * dv) / (du * du + dv * dv), 0.0, 1.0);
  return std::hypot(u - a.u - t * du, v - a.v - t * dv);
}

// At 1280 x 720 the outline is a white line 2 px wide centred on the polygon's edges over a dark
// one 4 px wide: a pixel whose centre is within a quarter pixel of an edge is white, one within
// 1.9 px changed, nothing changes farther than 2 px and a pixel's half-diagonal from every edge,
// and inside the polygon the frame is as it was; the bottom edge slants by 1 in 18.
TEST(HudTest, AnOutlineFollowsItsEdges) {
  const std::vector<ImagePoint> corners = {{100, 100}, {300, 100}, {420.3, 380.6}, {60.2, 400.9}};
  const RgbImage before = Filled(1280, 720, 128);
  RgbImage image = before;
  DrawOutline(image, corners);
  const Rgb grey{128, 128, 128};
  int white = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      double nearest = 1e9;
      for (std::size_t k = 0; k < corners.size(); ++k) {
        nearest = std::min(nearest, ToSegment(x + 0.5, y + 0.5, corners[k], corners[(k + 1) % 4]));
      }
      const std::uint8_t* p = At(image, x, y);
      if (nearest <= 0.25) {
        EXPECT_TRUE(Near(p, kOutlineColour, 0)) << "(" << x << ", " << y << ")";
      }
      // Some of its samples within the dark line's 2 px, however the edge slants.
      if (nearest <= 1.9) {
        EXPECT_FALSE(Near(p, grey, 0)) << "(" << x << ", " << y << ")";
      }
      if (nearest > 2.0 + std::numbers::sqrt2 / 2) {
        EXPECT_TRUE(Near(p, grey, 0)) << "(" << x << ", " << y << ")";
      }
      white += Near(p, kOutlineColour, 0);
    }
  }
  // Top and bottom rows of the horizontal edge, by pixels: white on its two rows, the dark line's
  // blend over the grey (kPanelOverGrey) on the rows either side, untouched beyond.
  EXPECT_TRUE(Near(At(image, 200, 99), kOutlineColour, 0));
  EXPECT_TRUE(Near(At(image, 200, 100), kOutlineColour, 0));
  EXPECT_TRUE(Near(At(image, 200, 98), kPanelOverGrey, 0));
  EXPECT_TRUE(Near(At(image, 200, 101), kPanelOverGrey, 0));
  EXPECT_TRUE(Near(At(image, 200, 97), grey, 0));
  EXPECT_TRUE(Near(At(image, 200, 102), grey, 0));
  EXPECT_TRUE(Near(At(image, 220, 250), grey, 0));  // inside
  // Between one and two white pixels a pixel of the 1,170 px perimeter: the line's 2 px, less the
  // pixels its edges cross where it slants.
  EXPECT_GT(white, 1170);
  EXPECT_LT(white, 2 * 1170);
}

// An outline over the image's edge paints inside it what it paints there on a canvas wide (or
// tall) enough to hold it all, the other side kept at 1280 or 720 so that the scale stays 1; one
// with a corner not a number, or far off, paints nothing.
TEST(HudTest, AnOutlineClipsAtTheImageEdge) {
  constexpr int kBorder = 300;
  RgbImage image = Filled(1280, 720, 128);
  DrawOutline(image, {{-150.5, 200}, {400, 180.2}, {350, 600}, {-90, 650}});
  RgbImage wide = Filled(1280 + kBorder, 720, 128);
  DrawOutline(
      wide,
      {{kBorder - 150.5, 200}, {kBorder + 400, 180.2}, {kBorder + 350, 600}, {kBorder - 90, 650}});
  EXPECT_EQ(image.rgb, Crop(wide, kBorder, 0, 1280, 720).rgb);
  EXPECT_GT(CountIn(image, 0, 0, 1280, 720, kOutlineColour), 500);
  EXPECT_GT(CountIn(wide, 0, 0, kBorder, 720, kOutlineColour), 100);  // the part cut off
  image = Filled(1280, 720, 128);
  DrawOutline(image, {{300, 500}, {700, 480.5}, {650, 900}, {280, 850}});
  RgbImage tall = Filled(1280, 720 + kBorder, 128);
  DrawOutline(tall, {{300, 500}, {700, 480.5}, {650, 900}, {280, 850}});
  EXPECT_EQ(image.rgb, Crop(tall, 0, 0, 1280, 720).rgb);
  EXPECT_GT(CountIn(tall, 0, 720, 1280, kBorder, kOutlineColour), 100);
  const RgbImage untouched = Filled(1280, 720, 128);
  for (const ImagePoint bad : {ImagePoint{std::nan(""), 10}, ImagePoint{10, 1e9}}) {
    image = untouched;
    DrawOutline(image, {{100, 100}, {300, 100}, bad});
    EXPECT_EQ(image.rgb, untouched.rgb);
  }
}

TEST(HudTest, ChargeBinsAreTenthsOfFullCharge) {
  EXPECT_EQ(ChargeBin(0.0), 0);
  EXPECT_EQ(ChargeBin(0.099), 0);
  EXPECT_EQ(ChargeBin(0.1), 1);
  EXPECT_EQ(ChargeBin(0.55), 5);
  EXPECT_EQ(ChargeBin(0.999), 9);
  EXPECT_EQ(ChargeBin(1.0), 9);
  EXPECT_EQ(ChargeBin(1.7), 9);
  EXPECT_EQ(ChargeBin(-0.2), 0);
  EXPECT_EQ(ChargeBin(std::nan("")), 0);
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
}

// A marker over an edge paints inside the image what it paints there on a canvas wide (or tall)
// enough to hold it all. The canvases keep 1280 or 720 as the other side, so the markers' scale,
// min(width / 1280, height / 720), stays 1.
TEST(HudTest, MarkersClipAtTheImageEdgeAndFarOnesAreSkipped) {
  Hud hud;
  constexpr int kBorder = 200;  // more than a ring and its label reach
  // Over the left and right edges.
  RgbImage image = Filled(1280, 720, 128);
  hud.DrawMarkers(image,
                  {{-5, 300, 3, MarkerState::kFlying}, {1283, 500, 4, MarkerState::kOnPanel}});
  RgbImage wide = Filled(1280 + 2 * kBorder, 720, 128);
  hud.DrawMarkers(wide, {{kBorder - 5, 300, 3, MarkerState::kFlying},
                         {kBorder + 1283, 500, 4, MarkerState::kOnPanel}});
  EXPECT_EQ(image.rgb, Crop(wide, kBorder, 0, 1280, 720).rgb);
  // The rings' arcs inside the image: some pixels of each, fewer than the whole ring.
  const auto count = [](const RgbImage& im, Rgb c) {
    return CountIn(im, 0, 0, im.width, im.height, c);
  };
  EXPECT_GT(count(image, kMarkerFlying), 3);
  EXPECT_GT(count(image, kChargingYellow), 3);
  EXPECT_GT(count(wide, kMarkerFlying), count(image, kMarkerFlying) + 20);
  // Over the top and bottom edges; the lower one's label is inside.
  image = Filled(1280, 720, 128);
  hud.DrawMarkers(image,
                  {{600, -4, 5, MarkerState::kFalling}, {900, 723, 6, MarkerState::kFlying}});
  RgbImage tall = Filled(1280, 720 + 2 * kBorder, 128);
  hud.DrawMarkers(tall, {{600, kBorder - 4, 5, MarkerState::kFalling},
                         {900, kBorder + 723, 6, MarkerState::kFlying}});
  EXPECT_EQ(image.rgb, Crop(tall, 0, kBorder, 1280, 720).rgb);
  EXPECT_GT(CountIn(image, 590, 0, 20, 10, kBatteryRed), 0);
  EXPECT_GT(CountIn(image, 890, 710, 20, 10, kMarkerFlying), 0);
  // Far off the image, or not a number: nothing at all.
  const RgbImage untouched = image;
  hud.DrawMarkers(image, {{1e12, -1e12, 7, MarkerState::kFlying},
                          {-2000, 300, 8, MarkerState::kFlying},
                          {std::nan(""), 10, 9, MarkerState::kFlying},
                          {10, std::nan(""), 9, MarkerState::kFlying}});
  EXPECT_EQ(image.rgb, untouched.rgb);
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
  backend.Render(snapshot, view, {Channel::kRgb, Channel::kSegmentation}, &frame);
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

}  // namespace
}  // namespace uavsim::render
