// The heads-up display painted over video frames on the CPU: text through FreeType (DejaVu fonts),
// translucent panels, battery and data bars, a fleet's charge histogram, markers on the UAVs,
// which are too small to see from an overview camera, and the outline of the district it follows.
// FreeType types stay inside render/src/hud.cpp.
//
// Pixel coordinates are those of RgbImage: x right, y down, from the top-left corner; a rectangle
// (x, y, w, h) covers [x, x + w) x [y, y + h). Everything drawn is clipped to the image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "uavsim/render/image.h"

namespace uavsim::render {

/// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r, g, b;
};

/// What the HUD shows at one instant of a run. The per-UAV vectors are indexed by UAV id and have
/// one length; the tower vector by tower id. Labels show the ids as the run's records hold them
/// (UAV 0 is the first), so the video, the markers and telemetry.csv name a UAV alike.
struct HudState {
  double t_s = 0;                    ///< simulated time [s]
  std::string policy;                ///< the scheduling policy's name
  std::vector<double> uav_soc;       ///< state of charge, a fraction of full [0, 1]
  std::vector<bool> uav_charging;    ///< on a charging panel now
  std::vector<bool> uav_falling;     ///< battery empty, motors stopped, not yet down
  std::vector<bool> uav_dead;        ///< battery exhausted: out of the run
  std::vector<double> tower_frames;  ///< frames each tower has received [frames]
  /// The length of a full data bar [frames]; at most 0 leaves every bar empty.
  double max_tower_frames = 0;
  /// What the camera shows, a line under the policy when not empty: the district that the
  /// overview of a fleet too large for one frame follows.
  std::string view;
};

/// Up to this many UAVs the HUD gives each a battery row; a larger fleet gets its counts (alive,
/// charging, falling, dead) and a histogram of the live UAVs' charge, in kChargeBins tenths.
inline constexpr int kMostUavRows = 20;
inline constexpr int kChargeBins = 10;
/// Up to this many towers the HUD gives each a data bar; more get the most, the mean and the
/// least frames a tower holds, as bars on the same scale, and the total.
inline constexpr int kMostTowerRows = 10;

/// The histogram bin of a state of charge `soc`: tenths of full, [0, 0.1) in 0, full in the last,
/// clamped to [0, 1], NaN as 0.
int ChargeBin(double soc);

/// The fonts the HUD draws with.
struct HudFonts {
  std::filesystem::path sans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::filesystem::path mono = "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf";
};

enum class HudFont { kSans, kMono };

/// The box a line of text covers [pixels]: the line box (advances x ascender to descender)
/// widened to any ink outside it; DrawText at (x, y) paints inside [x, x + width) x
/// [y, y + height), with the baseline at y + baseline.
struct TextExtent {
  int width = 0;
  int height = 0;
  int baseline = 0;
};

/// Battery bar colours by state of charge: green above 50 %, amber from 20 % to 50 %, red below.
inline constexpr Rgb kBatteryGreen{76, 175, 80};
inline constexpr Rgb kBatteryAmber{255, 179, 0};
inline constexpr Rgb kBatteryRed{229, 57, 53};
/// Dead UAVs' labels and bars.
inline constexpr Rgb kDeadGrey{128, 128, 128};
/// The charging mark (a lightning bolt), and the marker of a UAV on a panel.
inline constexpr Rgb kChargingYellow{255, 221, 0};
/// The marker of a flying UAV: a cyan that stands out from the ground's greens, greys and browns.
inline constexpr Rgb kMarkerFlying{0, 229, 255};

/// What a UAV's marker says by its colour.
enum class MarkerState {
  kFlying,   ///< surveying or in transit: kMarkerFlying
  kOnPanel,  ///< landed on a charging panel, charging or full: kChargingYellow
  kFalling,  ///< battery empty and falling, or landing or down at its reserve: kBatteryRed
};

/// A live UAV's marker: a ring centred on its pixel, its id beside it.
struct UavMarker {
  double u = 0;  ///< the UAV's pixel, as ProjectToPixel gives it [pixels]
  double v = 0;  ///< [pixels]
  int uav = 0;   ///< its id, drawn beside the ring
  MarkerState state = MarkerState::kFlying;
};

/// A point on an image [pixels], as ProjectToPixel gives it.
struct ImagePoint {
  double u = 0;
  double v = 0;
};

/// The radius of a marker's ring on a 1280 x 720 image, scaled with the image like the HUD
/// [pixels]: the ring is kMarkerRingPx thick, centred on this radius.
inline constexpr double kMarkerRadiusPx = 9.0;
inline constexpr double kMarkerRingPx = 2.5;

/// The battery colour for a state of charge `soc` in [0, 1].
Rgb BatteryColour(double soc);

/// "t = HH:MM:SS" for a simulated time [s], whole seconds rounded down; hours run past 99 if
/// needed, negative times show as 00:00:00.
std::string FormatClock(double t_s);

/// Blends `colour` over the rectangle with opacity `alpha` in [0, 1] (clamped).
void FillRect(RgbImage& image, int x, int y, int w, int h, Rgb colour, double alpha);

/// A battery bar in the rectangle: a dark track, filled from the left by `soc` (clamped to [0, 1],
/// NaN as 0) in BatteryColour(soc); a dead UAV's bar is an empty grey track.
void DrawBatteryBar(RgbImage& image, int x, int y, int w, int h, double soc, bool dead);

/// A lightning bolt filling the rectangle, anti-aliased, in kChargingYellow.
void DrawChargingMark(RgbImage& image, int x, int y, int w, int h);

/// An outline's line on a 1280 x 720 image [pixels], scaled with the image like the markers, and
/// its colour.
inline constexpr double kOutlinePx = 2.0;
inline constexpr Rgb kOutlineColour{255, 255, 255};

/// The closed outline through `corners` (the district an overview follows, its corners on the
/// ground): a line kOutlinePx wide in kOutlineColour over a dark one a pixel wider each side,
/// anti-aliased and clipped to the image. Nothing is drawn when a corner is not a number or lies
/// more than four times the image's size off it.
void DrawOutline(RgbImage& image, const std::vector<ImagePoint>& corners);

/// Draws text and the composed HUD. Holds the loaded fonts and a cache of rendered glyphs, so
/// keep one for a whole video. Not thread-safe.
class Hud {
 public:
  /// Loads both fonts; std::runtime_error naming the file (and FreeType's reason) if one is
  /// missing or unreadable.
  explicit Hud(const HudFonts& fonts = {});
  ~Hud();
  Hud(Hud&&) noexcept;
  Hud& operator=(Hud&&) noexcept;
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;

  /// The box DrawText would paint for one line of UTF-8 `text` at `pixel_size` [pixels, the em
  /// height]. pixel_size must be positive: std::invalid_argument otherwise.
  TextExtent MeasureText(const std::string& text, int pixel_size, HudFont font = HudFont::kSans);

  /// Paints one line of UTF-8 `text` with its box's top-left corner at (x, y), glyph coverage
  /// alpha-blended over the image (anti-aliased, no kerning).
  void DrawText(RgbImage& image, int x, int y, const std::string& text, int pixel_size, Rgb colour,
                HudFont font = HudFont::kSans);

  /// The whole HUD: clock and policy (and the view, if any) at the top left, a battery bar per
  /// UAV along the left (with the charging mark, or "dead"), a data bar per tower at the bottom
  /// right; past kMostUavRows UAVs or kMostTowerRows towers, their summaries in those places.
  /// Laid out for 1280 x 720 and scaled with the image's size. Per-UAV vectors of unequal
  /// length: std::invalid_argument with the lengths.
  void DrawHud(RgbImage& image, const HudState& state);

  /// The clock panel alone, at the top left as in DrawHud, with one line of `caption` under the
  /// clock (a camera's video: which UAV, its height, battery and mode). Scaled with the image's
  /// height alone, so a 4:3 camera frame gets the text size of a 16:9 one of the same height.
  void DrawClock(RgbImage& image, double t_s, const std::string& caption);

  /// A ring per marker, anti-aliased, in the colour of its state over a dark outline (legible on
  /// bright and dark ground alike), and the UAV's id on a small panel at the ring's upper right.
  /// Markers off the image are clipped like everything else. Draw them before DrawHud, so the
  /// panels stay on top.
  void DrawMarkers(RgbImage& image, const std::vector<UavMarker>& markers);

 private:
  struct Fonts;  // FreeType state and glyph cache
  /// The clock over a line of each caption at the top left, sizes scaled by `scale`; returns the
  /// panel's height.
  int DrawClockPanel(RgbImage& image, double t_s, const std::vector<std::string>& captions,
                     double scale);
  /// DrawHud's parts, each in its panel: the UAVs' rows or summary from `top` down the left, the
  /// towers' rows or summary at the bottom right.
  void DrawBatteryRows(RgbImage& image, const HudState& state, int top, double scale);
  void DrawFleetSummary(RgbImage& image, const HudState& state, int top, double scale);
  void DrawTowerRows(RgbImage& image, const HudState& state, double scale);
  void DrawTowerSummary(RgbImage& image, const HudState& state, double scale);

  std::unique_ptr<Fonts> fonts_;
};

}  // namespace uavsim::render
