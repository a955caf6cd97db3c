// PNG files: what is written reads back, the same image gives the same bytes, depth is stored in
// millimetres and clipped, and unreadable files name themselves.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "support/files.h"
#include "support/png_grey16.h"
#include "uavsim/records/writing.h"
#include "uavsim/render/image.h"

namespace uavsim::render {
namespace {

using uavsim::testing::ReadFile;
using uavsim::testing::ReadGrey16;
using uavsim::testing::ScratchDir;

RgbImage Gradient(int w, int h) {
  RgbImage image{w, h, {}};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      image.rgb.insert(image.rgb.end(), {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y),
                                         static_cast<std::uint8_t>(x ^ y)});
    }
  }
  return image;
}

TEST(PngIo, RgbReadsBackAsWritten) {
  const ScratchDir dir("png_rgb");
  const RgbImage image = Gradient(37, 23);
  WritePng(dir / "a.png", image);
  const RgbaImage back = ReadPng(dir / "a.png");
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 23);
  for (int i = 0; i < 37 * 23; ++i) {
    ASSERT_EQ(back.rgba[4 * i], image.rgb[3 * i]);
    ASSERT_EQ(back.rgba[4 * i + 1], image.rgb[3 * i + 1]);
    ASSERT_EQ(back.rgba[4 * i + 2], image.rgb[3 * i + 2]);
    ASSERT_EQ(back.rgba[4 * i + 3], 255);
  }
}

TEST(PngIo, TheSameImageGivesTheSameBytes) {
  const ScratchDir dir("png_bytes");
  WritePng(dir / "a.png", Gradient(64, 64));
  WritePng(dir / "b.png", Gradient(64, 64));
  const std::string a = ReadFile(dir / "a.png");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadFile(dir / "b.png"));
  EXPECT_EQ(a.find("tIME"), std::string::npos);  // no time stamp
}

TEST(PngIo, DepthIsMillimetresRoundedAndClipped) {
  const ScratchDir dir("png_depth");
  const float inf = std::numeric_limits<float>::infinity();
  const DepthImage depth{5, 1, {1.2344f, 1.2346f, -1.0f, 70.0f, inf}};
  WriteDepthPng(dir / "d.png", depth);
  const std::vector<std::uint16_t> mm = ReadGrey16(dir / "d.png");
  ASSERT_EQ(mm.size(), 5u);
  EXPECT_EQ(mm[0], 1234);
  EXPECT_EQ(mm[1], 1235);
  EXPECT_EQ(mm[2], 0);
  EXPECT_EQ(mm[3], 65535);
  EXPECT_EQ(mm[4], 65535);
  // In centimetres, as the dataset writes depth: 70 m fits.
  WriteDepthPng(dir / "cm.png", depth, 0.01);
  const std::vector<std::uint16_t> cm = ReadGrey16(dir / "cm.png");
  ASSERT_EQ(cm.size(), 5u);
  EXPECT_EQ(cm[0], 123);
  EXPECT_EQ(cm[3], 7000);
  EXPECT_EQ(cm[4], 65535);
}

TEST(PngIo, SegmentationIsOneByteAPixel) {
  const ScratchDir dir("png_seg");
  WriteSegmentationPng(dir / "s.png", SegmentationImage{3, 1, {0, 1, 9}});
  const RgbaImage back = ReadPng(dir / "s.png");
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 1);
  ASSERT_EQ(back.rgba.size(), 12u);
  EXPECT_EQ(back.rgba[0], 0);
  EXPECT_EQ(back.rgba[4], 1);
  EXPECT_EQ(back.rgba[8], 9);
}

TEST(PngIo, ErrorsNameTheFile) {
  const ScratchDir dir("png_errors");
  try {
    ReadPng(dir / "missing.png");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePng(dir / "no_such_folder" / "a.png", Gradient(2, 2)), std::runtime_error);
  EXPECT_THROW(WritePng(dir / "a.png", RgbImage{4, 4, std::vector<std::uint8_t>(5)}),
               std::invalid_argument);
}

// A full disk (/dev/full answers every write with ENOSPC): libpng's own message is only "Write
// Error"; the error names the reason, and no truncated image is left under the name. Noise does
// not compress, so its writes fail inside libpng; the gradient's fail when the file is flushed.
TEST(PngIo, AFullDiskIsAWriteErrorNamingTheReasonAndLeavesNoImage) {
  const ScratchDir dir("png_full");
  RgbImage noise{256, 256, std::vector<std::uint8_t>(256 * 256 * 3)};
  std::uint32_t state = 1;
  for (std::uint8_t& v : noise.rgb) v = static_cast<std::uint8_t>((state = state * 1664525u + 1013904223u) >> 24);
  for (const RgbImage& image : {noise, Gradient(64, 64)}) {
    std::filesystem::create_symlink("/dev/full", dir / "a.png.tmp");
    try {
      WritePng(dir / "a.png", image);
      ADD_FAILURE() << "no error on a full disk";
    } catch (const records::WriteError& e) {
      const std::string message = e.what();
      EXPECT_TRUE(message.starts_with("cannot write " + (dir / "a.png").string())) << message;
      EXPECT_TRUE(message.ends_with(": No space left on device")) << message;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
    EXPECT_FALSE(std::filesystem::is_symlink(dir / "a.png.tmp"));
  }
}

}  // namespace
}  // namespace uavsim::render
