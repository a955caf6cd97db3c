// PNG through libpng. Reading uses libpng's simplified API, which converts any PNG to 8-bit RGBA
// and reports errors as text. Writing uses the classic API for a fixed compression level and
// filter: the same image gives the same bytes.
#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "uavsim/records/writing.h"
#include "uavsim/render/image.h"

namespace uavsim::render {
namespace {

// zlib level 3 with the Sub filter: frames are written by the thousand, and this is about three
// times faster than libpng's defaults (level 6, adaptive filters) for files some 10% larger.
constexpr int kZlibLevel = 3;
/// A frame's file is tens of kilobytes.
constexpr std::size_t kPngBufferBytes = std::size_t{64} << 10;

/// libpng's classic error path is longjmp, so the setjmp frame holds no C++ objects with
/// destructors; it returns libpng's message, empty on success.
std::string WriteRows(std::FILE* out, int width, int height, int bit_depth, int color_type,
                      const png_byte* data, std::size_t row_bytes) {
  static thread_local char message[256];
  message[0] = '\0';
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, nullptr,
      [](png_structp p, png_const_charp what) {
        std::snprintf(message, sizeof message, "%s", what);
        png_longjmp(p, 1);
      },
      nullptr);
  if (png == nullptr) return "libpng could not start";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return message[0] ? message : "libpng failed";
  }
  png_init_io(png, out);
  png_set_compression_level(png, kZlibLevel);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  // PNG stores 16-bit samples big-endian; the buffer holds them in host order.
  if (bit_depth == 16) png_set_swap(png);
  for (int y = 0; y < height; ++y)
    png_write_row(png, data + static_cast<std::size_t>(y) * row_bytes);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return {};
}

void Write(const std::filesystem::path& file, int width, int height, int bit_depth, int color_type,
           int channels, const void* data, std::size_t size_bytes) {
  const std::size_t row_bytes = static_cast<std::size_t>(width) * channels * (bit_depth / 8);
  if (width <= 0 || height <= 0 || size_bytes != row_bytes * height) {
    throw std::invalid_argument("PNG " + file.string() + ": " + std::to_string(width) + " x " +
                                std::to_string(height) + " image with " +
                                std::to_string(size_bytes) + " bytes of pixels");
  }
  // A PNG is written whole or not at all: a file that fails keeps no truncated image.
  records::AtomicFile out(file, kPngBufferBytes);
  const std::string error = WriteRows(out.get(), width, height, bit_depth, color_type, static_cast<const png_byte*>(data), row_bytes);
  // libpng says only "Write Error"; the stream knows the system's reason (a full disk).
  if (!error.empty()) throw records::WriteError("cannot write " + file.string() + ": " + (out.error() != 0 ? std::strerror(out.error()) : error));
  out.Commit();
}

}  // namespace

void WritePng(const std::filesystem::path& file, const RgbImage& image) {
  Write(file, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, 3, image.rgb.data(),
        image.rgb.size());
}

void WritePng(const std::filesystem::path& file, const RgbaImage& image) {
  Write(file, image.width, image.height, 8, PNG_COLOR_TYPE_RGBA, 4, image.rgba.data(),
        image.rgba.size());
}

void WriteDepthPng(const std::filesystem::path& file, const DepthImage& image, double unit_m) {
  std::vector<std::uint16_t> counts(image.depth_m.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double d = std::round(static_cast<double>(image.depth_m[i]) / unit_m);
    counts[i] = d >= 65535.0 ? 65535 : d <= 0.0 ? 0 : static_cast<std::uint16_t>(d);
  }
  Write(file, image.width, image.height, 16, PNG_COLOR_TYPE_GRAY, 1, counts.data(),
        counts.size() * sizeof(std::uint16_t));
}

void WriteSegmentationPng(const std::filesystem::path& file, const SegmentationImage& image) {
  Write(file, image.width, image.height, 8, PNG_COLOR_TYPE_GRAY, 1, image.class_id.data(),
        image.class_id.size());
}

RgbaImage ReadPng(const std::filesystem::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) {
    throw std::runtime_error("cannot read " + file.string() + ": " + png.message);
  }
  png.format = PNG_FORMAT_RGBA;
  RgbaImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot read " + file.string() + ": " + reason);
  }
  return image;
}

}  // namespace uavsim::render
