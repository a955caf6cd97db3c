// 16-bit grey PNGs read back for tests (depth files), with libpng's simplified API.
#pragma once

#include <png.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

namespace uavsim::testing {

/// The 16-bit grey samples of a PNG, row by row.
inline std::vector<std::uint16_t> ReadGrey16(const std::filesystem::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&png, file.c_str())) << png.message;
  png.format = PNG_FORMAT_LINEAR_Y;
  std::vector<std::uint16_t> samples(PNG_IMAGE_SIZE(png) / 2);
  EXPECT_TRUE(png_image_finish_read(&png, nullptr, samples.data(), 0, nullptr)) << png.message;
  return samples;
}

}  // namespace uavsim::testing
