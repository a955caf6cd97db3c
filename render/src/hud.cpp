// The HUD: FreeType glyphs (8-bit coverage, hinted, cached per font, size and code point)
// blended straight into the RgbImage, and rectangles, a polygon and rings for panels, bars, the
// charging bolt and the UAV markers. Blending is integer arithmetic and shapes are sampled on fixed
// grids (with FMA contraction off), so a HUD frame is the same on every machine.
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "uavsim/render/hud.h"

namespace uavsim::render {
namespace {

// Panels: a dark blue-grey at 60 % opacity keeps text legible over bright ground and lets the
// scene show through.
constexpr Rgb kPanel{14, 18, 26};
constexpr double kPanelAlpha = 0.6;
constexpr Rgb kTextWhite{240, 240, 240};
constexpr Rgb kTextSoft{170, 196, 222};
constexpr Rgb kTrack{48, 52, 60};  // an empty bar
constexpr double kTrackAlpha = 0.9;
constexpr Rgb kDataBlue{66, 165, 245};
// Glyphs below 5 pixels are unreadable blobs anyway; the floor keeps tiny images' layout sane.
constexpr int kMinFontPx = 5;
// The HUD is laid out in pixels of this frame and scaled to the image.
constexpr double kDesignWidth = 1280;  // [pixels]
constexpr double kDesignHeight = 720;  // [pixels]

void CheckImage(const RgbImage& image) {
  const std::size_t expected = static_cast<std::size_t>(std::max(image.width, 0)) *
                               static_cast<std::size_t>(std::max(image.height, 0)) * 3;
  if (image.width < 0 || image.height < 0 || image.rgb.size() != expected) {
    throw std::invalid_argument("HUD: image is " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " with " +
                                std::to_string(image.rgb.size()) + " bytes, expected " +
                                std::to_string(expected));
  }
}

/// dst blended towards src by coverage in [0, 255], rounded to nearest.
std::uint8_t Blend(std::uint8_t dst, std::uint8_t src, int coverage) {
  return static_cast<std::uint8_t>((dst * (255 - coverage) + src * coverage + 127) / 255);
}

void BlendPixel(RgbImage& image, int x, int y, Rgb colour, int coverage) {
  std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
  p[0] = Blend(p[0], colour.r, coverage);
  p[1] = Blend(p[1], colour.g, coverage);
  p[2] = Blend(p[2], colour.b, coverage);
}

/// Decodes UTF-8; a malformed sequence becomes U+FFFD and decoding goes on at the next byte.
std::vector<char32_t> DecodeUtf8(const std::string& text) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const int length = lead < 0x80           ? 1
                       : (lead >> 5) == 0x6  ? 2
                       : (lead >> 4) == 0xE  ? 3
                       : (lead >> 3) == 0x1E ? 4
                                             : 0;
    bool ok = length > 0 && i + length <= text.size();
    char32_t code = length == 1 ? lead : length == 0 ? 0 : lead & (0x7F >> length);
    for (int k = 1; ok && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      ok = (next >> 6) == 0x2;
      code = (code << 6) | (next & 0x3F);
    }
    out.push_back(ok ? code : U'\uFFFD');
    i += ok ? length : 1;
  }
  return out;
}

/// A design size [pixels at 1280 x 720] scaled to the image, at least 1 pixel.
int ScaledPx(double design, double scale) {
  return std::max(1, static_cast<int>(std::lround(design * scale)));
}
/// A design font size scaled to the image, at least kMinFontPx.
int ScaledFontPx(double design, double scale) {
  return std::max(kMinFontPx, static_cast<int>(std::lround(design * scale)));
}

/// Blends `colour` at opacity `alpha` over the ring of radii [r0, r1] around (cu, cv) [pixels],
/// each pixel by the share of its 4 x 4 samples inside the ring.
void FillRing(RgbImage& image, double cu, double cv, double r0, double r1, Rgb colour, double alpha) {
  constexpr int kSamples = 4;
  const int full = static_cast<int>(std::lround(std::clamp(alpha, 0.0, 1.0) * 255));
  const int i0 = std::max(0, static_cast<int>(std::floor(cu - r1)));
  const int i1 = std::min(image.width, static_cast<int>(std::ceil(cu + r1)) + 1);
  const int j0 = std::max(0, static_cast<int>(std::floor(cv - r1)));
  const int j1 = std::min(image.height, static_cast<int>(std::ceil(cv + r1)) + 1);
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      int hits = 0;
      for (int sj = 0; sj < kSamples; ++sj) {
        for (int si = 0; si < kSamples; ++si) {
          const double du = i + (si + 0.5) / kSamples - cu, dv = j + (sj + 0.5) / kSamples - cv;
          const double d2 = du * du + dv * dv;
          hits += d2 >= r0 * r0 && d2 <= r1 * r1;
        }
      }
      if (hits > 0) BlendPixel(image, i, j, colour, full * hits / (kSamples * kSamples));
    }
  }
}

/// Blends `colour` at opacity `alpha` over the pixels within `half_width` of the segment from `a`
/// to `b` [pixels], each by the share of its 4 x 4 samples that near.
void FillSegment(RgbImage& image, ImagePoint a, ImagePoint b, double half_width, Rgb colour,
                 double alpha) {
  constexpr int kSamples = 4;
  const int full = static_cast<int>(std::lround(std::clamp(alpha, 0.0, 1.0) * 255));
  const double du = b.u - a.u, dv = b.v - a.v, length2 = du * du + dv * dv;
  const int j0 = std::max(0, static_cast<int>(std::floor(std::min(a.v, b.v) - half_width)));
  const int j1 =
      std::min(image.height, static_cast<int>(std::ceil(std::max(a.v, b.v) + half_width)) + 1);
  for (int j = j0; j < j1; ++j) {
    // Only the columns that the segment's stretch over rows [j - half_width, j + 1 + half_width]
    // reaches, so that a long slanting edge costs its length, not its bounding box.
    double t0 = 0.0, t1 = 1.0;
    if (dv != 0.0) {
      t0 = std::clamp((j - half_width - a.v) / dv, 0.0, 1.0);
      t1 = std::clamp((j + 1 + half_width - a.v) / dv, 0.0, 1.0);
    }
    const double u0 = a.u + t0 * du, u1 = a.u + t1 * du;
    const int i0 = std::max(0, static_cast<int>(std::floor(std::min(u0, u1) - half_width)));
    const int i1 =
        std::min(image.width, static_cast<int>(std::ceil(std::max(u0, u1) + half_width)) + 1);
    for (int i = i0; i < i1; ++i) {
      int hits = 0;
      for (int sj = 0; sj < kSamples; ++sj) {
        for (int si = 0; si < kSamples; ++si) {
          const double pu = i + (si + 0.5) / kSamples - a.u, pv = j + (sj + 0.5) / kSamples - a.v;
          const double t = length2 > 0 ? std::clamp((pu * du + pv * dv) / length2, 0.0, 1.0) : 0.0;
          const double eu = pu - t * du, ev = pv - t * dv;
          hits += eu * eu + ev * ev <= half_width * half_width;
        }
      }
      if (hits > 0) BlendPixel(image, i, j, colour, full * hits / (kSamples * kSamples));
    }
  }
}

Rgb MarkerColour(MarkerState state) {
  switch (state) {
    case MarkerState::kOnPanel:
      return kChargingYellow;
    case MarkerState::kFalling:
      return kBatteryRed;
    case MarkerState::kFlying:
      break;
  }
  return kMarkerFlying;
}

/// A count of frames as the HUD prints it: whole frames, NaN and negatives as 0.
std::string FrameCount(double frames) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", std::isfinite(frames) ? std::max(frames, 0.0) : 0.0);
  return text;
}

/// A data bar in the rectangle: the dark track, filled from the left by `frames` of `full`
/// (clamped; empty without a scale, `full` at most 0).
void DrawDataBar(RgbImage& image, int x, int y, int w, int h, double frames, double full) {
  FillRect(image, x, y, w, h, kTrack, kTrackAlpha);
  const double fraction =
      full > 0 && std::isfinite(frames) ? std::clamp(frames / full, 0.0, 1.0) : 0.0;
  FillRect(image, x, y, static_cast<int>(std::lround(w * fraction)), h, kDataBlue, 1.0);
}

std::string FreeTypeReason(FT_Error error) {
  const char* text = FT_Error_String(error);  // null unless FreeType was built with error strings
  return text != nullptr ? text : "FreeType error " + std::to_string(error);
}

}  // namespace

Rgb BatteryColour(double soc) {
  if (soc > 0.5) return kBatteryGreen;
  if (soc >= 0.2) return kBatteryAmber;
  return kBatteryRed;  // and NaN
}

int ChargeBin(double soc) {
  if (std::isnan(soc)) return 0;
  return std::min(kChargeBins - 1, static_cast<int>(std::clamp(soc, 0.0, 1.0) * kChargeBins));
}

void DrawOutline(RgbImage& image, const std::vector<ImagePoint>& corners) {
  CheckImage(image);
  // Farther than this off the image a corner is no district's corner on screen; the limit also
  // keeps the pixel arithmetic far from integer overflow.
  const double reach = 4.0 * std::max(image.width, image.height);
  for (const ImagePoint& c : corners) {
    if (!(std::abs(c.u) < reach && std::abs(c.v) < reach)) return;  // NaN included
  }
  const double scale = std::min(image.width / kDesignWidth, image.height / kDesignHeight);
  const double half = 0.5 * std::max(kOutlinePx * scale, 1.0), outline = std::max(scale, 1.0);
  const std::size_t n = corners.size();
  // The dark line all round first, so that the light one is unbroken where edges meet.
  for (std::size_t k = 0; n > 1 && k < n; ++k)
    FillSegment(image, corners[k], corners[(k + 1) % n], half + outline, kPanel, 0.6);
  for (std::size_t k = 0; n > 1 && k < n; ++k)
    FillSegment(image, corners[k], corners[(k + 1) % n], half, kOutlineColour, 1.0);
}

std::string FormatClock(double t_s) {
  const long long total_s = std::isfinite(t_s) && t_s > 0 ? static_cast<long long>(t_s) : 0;
  char text[48];
  std::snprintf(text, sizeof text, "t = %02lld:%02lld:%02lld", total_s / 3600, total_s / 60 % 60,
                total_s % 60);
  return text;
}

void FillRect(RgbImage& image, int x, int y, int w, int h, Rgb colour, double alpha) {
  CheckImage(image);
  const int coverage = static_cast<int>(std::lround(std::clamp(alpha, 0.0, 1.0) * 255));
  const int x0 = std::max(x, 0), x1 = std::min(x + std::max(w, 0), image.width);
  const int y0 = std::max(y, 0), y1 = std::min(y + std::max(h, 0), image.height);
  for (int j = y0; j < y1; ++j) {
    for (int i = x0; i < x1; ++i) BlendPixel(image, i, j, colour, coverage);
  }
}

void DrawBatteryBar(RgbImage& image, int x, int y, int w, int h, double soc, bool dead) {
  if (dead) {
    FillRect(image, x, y, w, h, kDeadGrey, 0.5);
    return;
  }
  FillRect(image, x, y, w, h, kTrack, kTrackAlpha);
  const double fraction = std::isnan(soc) ? 0.0 : std::clamp(soc, 0.0, 1.0);
  FillRect(image, x, y, static_cast<int>(std::lround(w * fraction)), h, BatteryColour(soc), 1.0);
}

void DrawChargingMark(RgbImage& image, int x, int y, int w, int h) {
  CheckImage(image);
  // A bolt in the unit square (x right, y down): top edge, down-left to the waist, the lower
  // spike, back up to the waist and up to the top.
  static constexpr double kBolt[][2] = {{0.45, 0.0},  {0.10, 0.58}, {0.42, 0.58}, {0.30, 1.0},
                                        {0.90, 0.38}, {0.56, 0.38}, {0.78, 0.0}};
  constexpr int kCount = sizeof kBolt / sizeof kBolt[0];
  auto inside = [](double u, double v) {  // even-odd rule
    bool in = false;
    for (int a = 0, b = kCount - 1; a < kCount; b = a++) {
      const double ua = kBolt[a][0], va = kBolt[a][1], ub = kBolt[b][0], vb = kBolt[b][1];
      if ((va > v) != (vb > v) && u < ua + (v - va) * (ub - ua) / (vb - va)) in = !in;
    }
    return in;
  };
  if (w <= 0 || h <= 0) return;
  // 4 x 4 samples a pixel: 16 coverage levels smooth the diagonal edges at 10-20 pixels tall.
  constexpr int kSamples = 4;
  for (int j = std::max(y, 0); j < std::min(y + h, image.height); ++j) {
    for (int i = std::max(x, 0); i < std::min(x + w, image.width); ++i) {
      int hits = 0;
      for (int sj = 0; sj < kSamples; ++sj) {
        for (int si = 0; si < kSamples; ++si) {
          hits += inside((i - x + (si + 0.5) / kSamples) / w, (j - y + (sj + 0.5) / kSamples) / h);
        }
      }
      if (hits > 0) BlendPixel(image, i, j, kChargingYellow, hits * 255 / (kSamples * kSamples));
    }
  }
}

struct Hud::Fonts {
  struct Glyph {
    int left = 0;                        // bitmap's left edge from the pen [pixels]
    int top = 0;                         // bitmap's top edge above the baseline [pixels]
    int width = 0;                       // [pixels]
    int rows = 0;                        // [pixels]
    int advance = 0;                     // pen advance [pixels]
    std::vector<std::uint8_t> coverage;  // rows x width, 0..255
  };
  struct LineMetrics {
    int ascender = 0;   // above the baseline [pixels]
    int descender = 0;  // below the baseline, positive [pixels]
  };
  struct Placed {
    const Glyph* glyph;
    int x, y;  // the bitmap's top-left from the line box's top-left [pixels]
  };
  struct Layout {
    TextExtent extent;
    int min_x = 0, min_y = 0;  // the box's top-left from the line box's top-left [pixels]
    std::vector<Placed> glyphs;
  };

  FT_Library library = nullptr;
  FT_Face faces[2] = {nullptr, nullptr};                   // by HudFont
  int face_size[2] = {0, 0};                               // the pixel size each face is set to
  std::map<std::tuple<int, int, char32_t>, Glyph> glyphs;  // by (font, size, code point)
  std::map<std::pair<int, int>, LineMetrics> lines;        // by (font, size)

  Fonts() = default;
  Fonts(const Fonts&) = delete;
  Fonts& operator=(const Fonts&) = delete;
  ~Fonts() {
    for (FT_Face face : faces) {
      if (face != nullptr) FT_Done_Face(face);
    }
    if (library != nullptr) FT_Done_FreeType(library);
  }

  FT_Face Sized(HudFont font, int pixel_size) {
    const int f = static_cast<int>(font);
    if (face_size[f] != pixel_size) {
      const FT_Error error = FT_Set_Pixel_Sizes(faces[f], 0, static_cast<FT_UInt>(pixel_size));
      if (error != 0) {
        throw std::runtime_error("HUD: cannot set the font to " + std::to_string(pixel_size) +
                                 " pixels: " + FreeTypeReason(error));
      }
      face_size[f] = pixel_size;
    }
    return faces[f];
  }

  const LineMetrics& Line(HudFont font, int pixel_size) {
    const auto key = std::make_pair(static_cast<int>(font), pixel_size);
    if (auto it = lines.find(key); it != lines.end()) return it->second;
    const FT_Size_Metrics& m = Sized(font, pixel_size)->size->metrics;  // 26.6 fixed point
    const LineMetrics line{static_cast<int>((m.ascender + 63) >> 6),
                           static_cast<int>((-m.descender + 63) >> 6)};
    return lines.emplace(key, line).first->second;
  }

  const Glyph& GlyphFor(HudFont font, int pixel_size, char32_t code) {
    const auto key = std::make_tuple(static_cast<int>(font), pixel_size, code);
    if (auto it = glyphs.find(key); it != glyphs.end()) return it->second;
    FT_Face face = Sized(font, pixel_size);
    // A code point the font lacks draws the font's missing-glyph box (index 0).
    const FT_Error error = FT_Load_Char(face, code, FT_LOAD_RENDER | FT_LOAD_TARGET_NORMAL);
    if (error != 0) {
      throw std::runtime_error("HUD: cannot render code point " +
                               std::to_string(static_cast<unsigned long>(code)) + ": " +
                               FreeTypeReason(error));
    }
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& bitmap = slot->bitmap;
    Glyph glyph;
    glyph.left = slot->bitmap_left;
    glyph.top = slot->bitmap_top;
    glyph.width = static_cast<int>(bitmap.width);
    glyph.rows = static_cast<int>(bitmap.rows);
    glyph.advance = static_cast<int>((slot->advance.x + 32) >> 6);
    glyph.coverage.resize(static_cast<std::size_t>(glyph.width) * glyph.rows);
    const int levels = std::max(static_cast<int>(bitmap.num_grays) - 1, 1);
    for (int r = 0; r < glyph.rows; ++r) {
      // pitch is negative for bottom-up bitmaps; the row pointer arithmetic holds either way.
      const unsigned char* row = bitmap.buffer + static_cast<std::ptrdiff_t>(r) * bitmap.pitch;
      for (int c = 0; c < glyph.width; ++c) {
        glyph.coverage[static_cast<std::size_t>(r) * glyph.width + c] =
            static_cast<std::uint8_t>(row[c] * 255 / levels);
      }
    }
    return glyphs.emplace(key, std::move(glyph)).first->second;
  }

  Layout Lay(const std::string& text, int pixel_size, HudFont font) {
    if (pixel_size <= 0) {
      throw std::invalid_argument("HUD: pixel_size must be positive, got " +
                                  std::to_string(pixel_size));
    }
    const LineMetrics& line = Line(font, pixel_size);
    Layout layout;
    int pen = 0;
    int min_x = 0, min_y = 0, max_x = 0, max_y = line.ascender + line.descender;
    for (char32_t code : DecodeUtf8(text)) {
      const Glyph& g = GlyphFor(font, pixel_size, code);
      const Placed placed{&g, pen + g.left, line.ascender - g.top};
      if (g.width > 0 && g.rows > 0) {
        min_x = std::min(min_x, placed.x);
        min_y = std::min(min_y, placed.y);
        max_x = std::max(max_x, placed.x + g.width);
        max_y = std::max(max_y, placed.y + g.rows);
      }
      layout.glyphs.push_back(placed);
      pen += g.advance;
    }
    max_x = std::max(max_x, pen);
    layout.min_x = min_x;
    layout.min_y = min_y;
    layout.extent = TextExtent{max_x - min_x, max_y - min_y, line.ascender - min_y};
    return layout;
  }
};

Hud::Hud(const HudFonts& fonts) : fonts_(std::make_unique<Fonts>()) {
  if (const FT_Error error = FT_Init_FreeType(&fonts_->library); error != 0) {
    throw std::runtime_error("HUD: cannot start FreeType: " + FreeTypeReason(error));
  }
  const std::filesystem::path* paths[] = {&fonts.sans, &fonts.mono};  // by HudFont
  for (int f = 0; f < 2; ++f) {
    const std::filesystem::path& path = *paths[f];
    if (!std::filesystem::is_regular_file(path)) {
      throw std::runtime_error("HUD: font file " + path.string() +
                               " not found (Debian package fonts-dejavu-core)");
    }
    if (const FT_Error error = FT_New_Face(fonts_->library, path.c_str(), 0, &fonts_->faces[f]);
        error != 0) {
      fonts_->faces[f] = nullptr;
      throw std::runtime_error("HUD: cannot load font " + path.string() + ": " +
                               FreeTypeReason(error));
    }
  }
}

Hud::~Hud() = default;
Hud::Hud(Hud&&) noexcept = default;
Hud& Hud::operator=(Hud&&) noexcept = default;

TextExtent Hud::MeasureText(const std::string& text, int pixel_size, HudFont font) {
  return fonts_->Lay(text, pixel_size, font).extent;
}

void Hud::DrawText(RgbImage& image, int x, int y, const std::string& text, int pixel_size,
                   Rgb colour, HudFont font) {
  CheckImage(image);
  const Fonts::Layout layout = fonts_->Lay(text, pixel_size, font);
  const int origin_x = x - layout.min_x, origin_y = y - layout.min_y;
  for (const Fonts::Placed& placed : layout.glyphs) {
    const Fonts::Glyph& g = *placed.glyph;
    const int gx = origin_x + placed.x, gy = origin_y + placed.y;
    for (int r = std::max(0, -gy); r < std::min(g.rows, image.height - gy); ++r) {
      for (int c = std::max(0, -gx); c < std::min(g.width, image.width - gx); ++c) {
        const int coverage = g.coverage[static_cast<std::size_t>(r) * g.width + c];
        if (coverage > 0) BlendPixel(image, gx + c, gy + r, colour, coverage);
      }
    }
  }
}

int Hud::DrawClockPanel(RgbImage& image, double t_s, const std::vector<std::string>& captions,
                        double scale) {
  const int margin = ScaledPx(16, scale), pad = ScaledPx(10, scale);
  const std::string clock = FormatClock(t_s);
  const int clock_px = ScaledFontPx(30, scale), caption_px = ScaledFontPx(18, scale);
  const TextExtent clock_box = MeasureText(clock, clock_px, HudFont::kMono);
  const int line_gap = ScaledPx(4, scale);
  int panel_w = clock_box.width, panel_h = pad + clock_box.height + pad;
  std::vector<TextExtent> boxes;
  for (const std::string& caption : captions) {
    boxes.push_back(MeasureText(caption, caption_px));
    panel_w = std::max(panel_w, boxes.back().width);
    panel_h += line_gap + boxes.back().height;
  }
  FillRect(image, margin, margin, panel_w + 2 * pad, panel_h, kPanel, kPanelAlpha);
  DrawText(image, margin + pad, margin + pad, clock, clock_px, kTextWhite, HudFont::kMono);
  int y = margin + pad + clock_box.height;
  for (std::size_t k = 0; k < captions.size(); ++k) {
    y += line_gap;
    DrawText(image, margin + pad, y, captions[k], caption_px, kTextSoft);
    y += boxes[k].height;
  }
  return panel_h;
}

void Hud::DrawClock(RgbImage& image, double t_s, const std::string& caption) {
  CheckImage(image);
  DrawClockPanel(image, t_s, {caption}, image.height / kDesignHeight);
}

void Hud::DrawMarkers(RgbImage& image, const std::vector<UavMarker>& markers) {
  CheckImage(image);
  const double scale = std::min(image.width / kDesignWidth, image.height / kDesignHeight);
  // Below 3 pixels a ring is a blob; below 1 pixel thick it flickers in and out.
  const double radius = std::max(kMarkerRadiusPx * scale, 3.0);
  const double half_ring = 0.5 * std::max(kMarkerRingPx * scale, 1.0);
  const double outline = std::max(scale, 1.0);
  const int label_px = ScaledFontPx(14, scale), pad = ScaledPx(3, scale);
  // Farther than this outside the image nothing of a marker shows; skipping it also keeps the
  // pixel arithmetic far from integer overflow.
  const double reach = radius + 8.0 * label_px;
  for (const UavMarker& m : markers) {
    if (!(m.u > -reach && m.u < image.width + reach && m.v > -reach && m.v < image.height + reach)) {
      continue;  // NaN included
    }
    FillRing(image, m.u, m.v, radius - half_ring - outline, radius + half_ring + outline, kPanel,
             0.8);
    FillRing(image, m.u, m.v, radius - half_ring, radius + half_ring, MarkerColour(m.state), 1.0);
    // The id at the ring's upper right (45 deg), clear of the ring and its outline.
    const std::string id = std::to_string(m.uav);
    const TextExtent box = MeasureText(id, label_px, HudFont::kMono);
    const double corner = (radius + half_ring + outline) * std::numbers::sqrt2 / 2;
    const int x = static_cast<int>(std::lround(m.u + corner));
    const int y = static_cast<int>(std::lround(m.v - corner)) - box.height - 2 * pad;
    FillRect(image, x, y, box.width + 2 * pad, box.height + 2 * pad, kPanel, kPanelAlpha);
    DrawText(image, x + pad, y + pad, id, label_px, kTextWhite, HudFont::kMono);
  }
}

void Hud::DrawHud(RgbImage& image, const HudState& state) {
  CheckImage(image);
  const std::size_t uavs = state.uav_soc.size();
  if (state.uav_charging.size() != uavs || state.uav_falling.size() != uavs ||
      state.uav_dead.size() != uavs) {
    throw std::invalid_argument("HUD: per-UAV vectors differ in length: uav_soc " +
                                std::to_string(uavs) + ", uav_charging " +
                                std::to_string(state.uav_charging.size()) + ", uav_falling " +
                                std::to_string(state.uav_falling.size()) + ", uav_dead " +
                                std::to_string(state.uav_dead.size()));
  }
  // Design sizes (for 1280 x 720) scaled by the tighter of the two axes, so nothing outgrows a
  // narrow or short image.
  const double scale = std::min(image.width / kDesignWidth, image.height / kDesignHeight);

  // Clock and policy, top left, and what the camera shows.
  std::vector<std::string> captions = {"policy: " + state.policy};
  if (!state.view.empty()) captions.push_back(state.view);
  const int clock_panel_h = DrawClockPanel(image, state.t_s, captions, scale);

  // The UAVs down the left below the clock, the towers at the bottom right.
  const int top = ScaledPx(16, scale) + clock_panel_h + ScaledPx(12, scale);
  if (uavs > static_cast<std::size_t>(kMostUavRows)) {
    DrawFleetSummary(image, state, top, scale);
  } else if (uavs > 0) {
    DrawBatteryRows(image, state, top, scale);
  }
  const std::size_t towers = state.tower_frames.size();
  if (towers > static_cast<std::size_t>(kMostTowerRows)) {
    DrawTowerSummary(image, state, scale);
  } else if (towers > 0) {
    DrawTowerRows(image, state, scale);
  }
}

void Hud::DrawBatteryRows(RgbImage& image, const HudState& state, int top, double scale) {
  auto px = [scale](double design) { return ScaledPx(design, scale); };
  auto font_px = [scale](double design) { return ScaledFontPx(design, scale); };
  const int margin = px(16), pad = px(10), gap = px(8);
  const int title_px = font_px(15);
  // Rows shrink to fit the fleet.
  const int n = static_cast<int>(state.uav_soc.size());
  const std::string title = "Battery";
  const TextExtent title_box = MeasureText(title, title_px);
  const int rows_h = image.height - margin - top - 2 * pad - title_box.height - gap;
  const int row_h = std::clamp(rows_h / n, 1, px(28));
  const int label_px = std::max(kMinFontPx, std::min(font_px(15), row_h * 3 / 4));
  const int label_w = MeasureText("UAV " + std::to_string(n - 1), label_px).width;
  const int value_w = std::max(MeasureText("100 %", label_px, HudFont::kMono).width,
                               MeasureText("dead", label_px, HudFont::kMono).width);
  const int bar_w = px(150), bar_h = std::max(1, row_h / 2);
  const int mark_h = std::max(1, row_h * 4 / 5), mark_w = std::max(1, mark_h * 3 / 5);
  const int x_label = margin + pad;
  const int x_bar = x_label + label_w + gap;
  const int x_value = x_bar + bar_w + gap;
  const int x_mark = x_value + value_w + gap;
  const int panel_w = std::max(x_mark + mark_w + pad - margin, title_box.width + 2 * pad);
  FillRect(image, margin, top, panel_w, 2 * pad + title_box.height + gap + n * row_h, kPanel,
           kPanelAlpha);
  DrawText(image, x_label, top + pad, title, title_px, kTextSoft);
  for (int i = 0; i < n; ++i) {
    const int row_y = top + pad + title_box.height + gap + i * row_h;
    const bool dead = state.uav_dead[i];
    const Rgb text_colour = dead ? kDeadGrey : kTextWhite;
    const std::string label = "UAV " + std::to_string(i);
    const TextExtent label_box = MeasureText(label, label_px);
    DrawText(image, x_label, row_y + (row_h - label_box.height) / 2, label, label_px, text_colour);
    DrawBatteryBar(image, x_bar, row_y + (row_h - bar_h) / 2, bar_w, bar_h, state.uav_soc[i], dead);
    const double soc = std::isnan(state.uav_soc[i]) ? 0.0 : std::clamp(state.uav_soc[i], 0.0, 1.0);
    char percent[16];
    std::snprintf(percent, sizeof percent, "%3d %%", static_cast<int>(std::lround(soc * 100)));
    const std::string value = dead ? "dead" : percent;
    DrawText(image, x_value, row_y + (row_h - label_box.height) / 2, value, label_px, text_colour,
             HudFont::kMono);
    if (!dead && state.uav_charging[i]) {
      DrawChargingMark(image, x_mark, row_y + (row_h - mark_h) / 2, mark_w, mark_h);
    }
  }
}

// The fleet in a panel as tall as the paper's ten rows of batteries: a title, one line of counts
// and a column per tenth of charge, its height the share of the fullest column, its count above
// it, in the battery colour of its middle (two red, three amber, five green).
void Hud::DrawFleetSummary(RgbImage& image, const HudState& state, int top, double scale) {
  auto px = [scale](double design) { return ScaledPx(design, scale); };
  auto font_px = [scale](double design) { return ScaledFontPx(design, scale); };
  const int margin = px(16), pad = px(10), gap = px(8);
  const int text_px = font_px(15), small_px = font_px(12);
  int alive = 0, charging = 0, falling = 0, dead = 0;
  std::array<int, kChargeBins> bins{};
  for (std::size_t i = 0; i < state.uav_soc.size(); ++i) {
    if (state.uav_dead[i]) {
      ++dead;
      continue;
    }
    ++alive;
    charging += state.uav_charging[i];
    falling += state.uav_falling[i];
    ++bins[ChargeBin(state.uav_soc[i])];
  }
  const std::string title = "Fleet of " + std::to_string(state.uav_soc.size()) + " UAVs";
  const std::string counts = "alive " + std::to_string(alive) + " \u00b7 charging " +
                             std::to_string(charging) + " \u00b7 falling " +
                             std::to_string(falling) + " \u00b7 dead " + std::to_string(dead);
  const std::string chart = "Charge of the UAVs alive";
  const TextExtent title_box = MeasureText(title, text_px);
  const TextExtent counts_box = MeasureText(counts, text_px);
  const TextExtent chart_box = MeasureText(chart, text_px);
  const int slot_w = px(26), column_w = px(20), column_h = px(100);
  const int chart_w = kChargeBins * slot_w - (slot_w - column_w);
  const int count_h = MeasureText("0123456789", small_px, HudFont::kMono).height;
  const std::string axis[3] = {"0 %", "50 %", "100 %"};
  const int axis_h = MeasureText(axis[2], small_px).height;

  const int x = margin + pad;
  const int title_y = top + pad;
  const int counts_y = title_y + title_box.height + gap;
  const int chart_y = counts_y + counts_box.height + gap;
  const int count_y = chart_y + chart_box.height + gap;
  const int column_y = count_y + count_h + px(2);
  const int axis_y = column_y + column_h + px(4);
  const int panel_w =
      2 * pad + std::max({title_box.width, counts_box.width, chart_box.width, chart_w});
  FillRect(image, margin, top, panel_w, axis_y + axis_h + pad - top, kPanel, kPanelAlpha);
  DrawText(image, x, title_y, title, text_px, kTextSoft);
  DrawText(image, x, counts_y, counts, text_px, kTextWhite);
  DrawText(image, x, chart_y, chart, text_px, kTextSoft);
  const int most = std::max(1, *std::max_element(bins.begin(), bins.end()));
  for (int b = 0; b < kChargeBins; ++b) {
    const int column_x = x + b * slot_w;
    FillRect(image, column_x, column_y, column_w, column_h, kTrack, kTrackAlpha);
    const int fill_h =
        static_cast<int>(std::lround(static_cast<double>(column_h) * bins[b] / most));
    FillRect(image, column_x, column_y + column_h - fill_h, column_w, fill_h,
             BatteryColour((b + 0.5) / kChargeBins), 1.0);
    const std::string count = std::to_string(bins[b]);
    const int count_w = MeasureText(count, small_px, HudFont::kMono).width;
    DrawText(image, column_x + (column_w - count_w) / 2, count_y, count, small_px, kTextWhite,
             HudFont::kMono);
  }
  // The axis under the columns' edges: empty, half and full charge.
  const int axis_x[3] = {x, x + chart_w / 2 - MeasureText(axis[1], small_px).width / 2,
                         x + chart_w - MeasureText(axis[2], small_px).width};
  for (int k = 0; k < 3; ++k) DrawText(image, axis_x[k], axis_y, axis[k], small_px, kTextSoft);
}

void Hud::DrawTowerRows(RgbImage& image, const HudState& state, double scale) {
  auto px = [scale](double design) { return ScaledPx(design, scale); };
  auto font_px = [scale](double design) { return ScaledFontPx(design, scale); };
  const int margin = px(16), pad = px(10), gap = px(8);
  const int title_px = font_px(15);
  // Data bars: frames each tower holds, against the run's scale.
  const int n = static_cast<int>(state.tower_frames.size());
  const std::string title = "Frames at towers";
  const TextExtent title_box = MeasureText(title, title_px);
  // At most half the image's height.
  const int row_h =
      std::clamp((image.height / 2 - 2 * pad - title_box.height - gap) / n, 1, px(28));
  const int label_px = std::max(kMinFontPx, std::min(font_px(15), row_h * 3 / 4));
  const int label_w = MeasureText("Tower " + std::to_string(n - 1), label_px).width;
  std::vector<std::string> counts;
  int count_w = 0;
  for (double frames : state.tower_frames) {
    counts.push_back(FrameCount(frames));
    count_w = std::max(count_w, MeasureText(counts.back(), label_px, HudFont::kMono).width);
  }
  const int bar_w = px(200), bar_h = std::max(1, row_h / 2);
  const int panel_w =
      std::max(pad + label_w + gap + bar_w + gap + count_w + pad, title_box.width + 2 * pad);
  const int panel_h = 2 * pad + title_box.height + gap + n * row_h;
  const int panel_x = image.width - margin - panel_w;
  const int panel_y = image.height - margin - panel_h;
  FillRect(image, panel_x, panel_y, panel_w, panel_h, kPanel, kPanelAlpha);
  DrawText(image, panel_x + pad, panel_y + pad, title, title_px, kTextSoft);
  const int x_label = panel_x + pad;
  const int x_bar = x_label + label_w + gap;
  const int x_count = x_bar + bar_w + gap;
  for (int i = 0; i < n; ++i) {
    const int row_y = panel_y + pad + title_box.height + gap + i * row_h;
    const std::string label = "Tower " + std::to_string(i);
    const TextExtent label_box = MeasureText(label, label_px);
    const int text_y = row_y + (row_h - label_box.height) / 2;
    DrawText(image, x_label, text_y, label, label_px, kTextWhite);
    DrawDataBar(image, x_bar, row_y + (row_h - bar_h) / 2, bar_w, bar_h, state.tower_frames[i],
                state.max_tower_frames);
    // Counts right-aligned, so their digits line up.
    const int width = MeasureText(counts[i], label_px, HudFont::kMono).width;
    DrawText(image, x_count + count_w - width, text_y, counts[i], label_px, kTextWhite,
             HudFont::kMono);
  }
}

// The towers in three rows of the paper's layout, on the run's scale: the most frames a tower
// holds (and which tower), the mean, the least; the total in the title.
void Hud::DrawTowerSummary(RgbImage& image, const HudState& state, double scale) {
  auto px = [scale](double design) { return ScaledPx(design, scale); };
  auto font_px = [scale](double design) { return ScaledFontPx(design, scale); };
  const int margin = px(16), pad = px(10), gap = px(8);
  const int text_px = font_px(15);
  std::vector<double> frames;
  for (double f : state.tower_frames) frames.push_back(std::isfinite(f) ? std::max(f, 0.0) : 0.0);
  // The first tower of the most and of the least, so ties name the lowest id.
  const auto most = std::max_element(frames.begin(), frames.end());
  const auto least = std::min_element(frames.begin(), frames.end());
  double total = 0;
  for (double f : frames) total += f;
  const double mean = total / static_cast<double>(frames.size());
  const std::string title =
      "Frames at " + std::to_string(frames.size()) + " towers, " + FrameCount(total) + " in all";
  const std::string labels[3] = {"most \u00b7 tower " + std::to_string(most - frames.begin()),
                                 "mean",
                                 "least \u00b7 tower " + std::to_string(least - frames.begin())};
  const double values[3] = {*most, mean, *least};
  const TextExtent title_box = MeasureText(title, text_px);
  int label_w = 0, count_w = 0;
  std::string counts[3];
  for (int k = 0; k < 3; ++k) {
    counts[k] = FrameCount(values[k]);
    label_w = std::max(label_w, MeasureText(labels[k], text_px).width);
    count_w = std::max(count_w, MeasureText(counts[k], text_px, HudFont::kMono).width);
  }
  const int row_h = px(28), bar_w = px(200), bar_h = std::max(1, row_h / 2);
  const int panel_w =
      std::max(pad + label_w + gap + bar_w + gap + count_w + pad, title_box.width + 2 * pad);
  const int panel_h = 2 * pad + title_box.height + gap + 3 * row_h;
  const int panel_x = image.width - margin - panel_w;
  const int panel_y = image.height - margin - panel_h;
  FillRect(image, panel_x, panel_y, panel_w, panel_h, kPanel, kPanelAlpha);
  DrawText(image, panel_x + pad, panel_y + pad, title, text_px, kTextSoft);
  const int x_bar = panel_x + pad + label_w + gap;
  const int x_count = x_bar + bar_w + gap;
  for (int k = 0; k < 3; ++k) {
    const int row_y = panel_y + pad + title_box.height + gap + k * row_h;
    const int text_y = row_y + (row_h - MeasureText(labels[k], text_px).height) / 2;
    DrawText(image, panel_x + pad, text_y, labels[k], text_px, kTextWhite);
    DrawDataBar(image, x_bar, row_y + (row_h - bar_h) / 2, bar_w, bar_h, values[k],
                state.max_tower_frames);
    const int width = MeasureText(counts[k], text_px, HudFont::kMono).width;
    DrawText(image, x_count + count_w - width, text_y, counts[k], text_px, kTextWhite,
             HudFont::kMono);
  }
}

}  // namespace uavsim::render
