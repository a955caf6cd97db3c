// Mipmaps on the CPU: llvmpipe's glGenerateMipmap draws each level with a blit, which costs a
// video's set-up more than its textures' decoding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "uavsim/render/image.h"

namespace uavsim::render {

std::vector<RgbaImage> MipmapLevels(const RgbaImage& image) {
  std::vector<RgbaImage> levels;
  const RgbaImage* above = &image;
  while (above->width > 1 || above->height > 1) {
    RgbaImage level;
    level.width = std::max(above->width / 2, 1);
    level.height = std::max(above->height / 2, 1);
    level.rgba.resize(static_cast<std::size_t>(level.width) * level.height * 4);
    const auto at = [above](int x, int y, int c) {
      return static_cast<int>(
          above->rgba[(static_cast<std::size_t>(y) * above->width + x) * 4 + c]);
    };
    for (int y = 0; y < level.height; ++y) {
      const int y0 = 2 * y, y1 = std::min(2 * y + 1, above->height - 1);
      for (int x = 0; x < level.width; ++x) {
        const int x0 = 2 * x, x1 = std::min(2 * x + 1, above->width - 1);
        for (int c = 0; c < 4; ++c) {
          const int sum = at(x0, y0, c) + at(x1, y0, c) + at(x0, y1, c) + at(x1, y1, c);
          level.rgba[(static_cast<std::size_t>(y) * level.width + x) * 4 + c] =
              static_cast<std::uint8_t>((sum + 2) / 4);
        }
      }
    }
    levels.push_back(std::move(level));
    above = &levels.back();
  }
  return levels;
}

}  // namespace uavsim::render
