// Images as plain buffers (row-major, top row first) and their PNG files. PNG output is
// deterministic: the same image gives the same bytes (fixed compression, no time chunk).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace uavsim::render {

/// 8-bit RGB, 3 bytes a pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// 8-bit RGBA, 4 bytes a pixel, straight (not premultiplied) alpha.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;
};

/// Planar depth: distance along the optical axis to the nearest opaque surface [m]; +infinity
/// where the ray meets nothing (sky). Smoke and flames leave no depth.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;
};

/// One SegClass value a pixel.
struct SegmentationImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> class_id;
};

/// Writes 8-bit RGB, whole or not at all (through `<file>.tmp`). Throws records::WriteError naming
/// the file and the reason if it cannot be written.
void WritePng(const std::filesystem::path& file, const RgbImage& image);
/// Writes 8-bit RGBA (textures, overlays).
void WritePng(const std::filesystem::path& file, const RgbaImage& image);
/// Writes 16-bit grey in counts of `unit_m` metres (millimetres by default), rounded, clipped to
/// [0, 65535]; sky is 65535.
void WriteDepthPng(const std::filesystem::path& file, const DepthImage& image, double unit_m = 0.001);
/// Writes 8-bit grey class ids.
void WriteSegmentationPng(const std::filesystem::path& file, const SegmentationImage& image);

/// The mipmap levels below `image`: each half the last's size (rounded down, at least 1), a
/// texel the rounded mean of the 2 x 2 texels above it (repeating the last row or column of an
/// odd size), down to 1 x 1. Empty for a 1 x 1 image.
std::vector<RgbaImage> MipmapLevels(const RgbaImage& image);

/// Reads any PNG (grey, palette, RGB, with or without alpha, 8 or 16 bits) as 8-bit RGBA.
/// Throws std::runtime_error naming the file and libpng's reason.
RgbaImage ReadPng(const std::filesystem::path& file);

}  // namespace uavsim::render
