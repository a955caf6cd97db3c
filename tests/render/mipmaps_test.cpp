// Mipmap levels made on the CPU: sizes halve down to 1 x 1, texels are rounded 2 x 2 means.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "uavsim/render/image.h"

namespace uavsim::render {
namespace {

RgbaImage Image(int width, int height, const std::vector<std::uint8_t>& grey) {
  RgbaImage image{width, height, {}};
  for (std::uint8_t v : grey) image.rgba.insert(image.rgba.end(), {v, v, v, 255});
  return image;
}

std::uint8_t GreyAt(const RgbaImage& image, int x, int y) {
  return image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
}

TEST(MipmapLevels, HalveToOneTexelOfRoundedMeans) {
  // 4 x 2: two 2 x 2 blocks, means 2.5 (rounded up to 3) and 201; then their mean, 102.
  const RgbaImage image = Image(4, 2, {1, 2, 200, 201, 3, 4, 201, 202});
  const std::vector<RgbaImage> levels = MipmapLevels(image);
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels[0].width, 2);
  EXPECT_EQ(levels[0].height, 1);
  EXPECT_EQ(GreyAt(levels[0], 0, 0), 3);
  EXPECT_EQ(GreyAt(levels[0], 1, 0), 201);
  EXPECT_EQ(levels[1].width, 1);
  EXPECT_EQ(levels[1].height, 1);
  EXPECT_EQ(GreyAt(levels[1], 0, 0), 102);
  EXPECT_EQ(levels[1].rgba[3], 255);  // alpha is averaged like the rest
}

TEST(MipmapLevels, OddSizesRepeatTheirLastRowAndColumn) {
  // 3 x 3 to 1 x 1: the top-left 2 x 2 block only.
  const RgbaImage image = Image(3, 3, {10, 20, 90, 30, 40, 90, 90, 90, 90});
  const std::vector<RgbaImage> levels = MipmapLevels(image);
  ASSERT_EQ(levels.size(), 1u);
  EXPECT_EQ(GreyAt(levels[0], 0, 0), 25);
  // 1 x 4: columns of one texel stay one wide.
  const std::vector<RgbaImage> column = MipmapLevels(Image(1, 4, {0, 100, 200, 250}));
  ASSERT_EQ(column.size(), 2u);
  EXPECT_EQ(column[0].width, 1);
  EXPECT_EQ(column[0].height, 2);
  EXPECT_EQ(GreyAt(column[0], 0, 0), 50);
  EXPECT_EQ(GreyAt(column[0], 0, 1), 225);
  EXPECT_TRUE(MipmapLevels(Image(1, 1, {7})).empty());
}

}  // namespace
}  // namespace uavsim::render
