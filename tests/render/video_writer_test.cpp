// VideoWriter: what it writes decodes (frame count, size, codec, pixel format, duration, colours)
// through libavformat/libavcodec, every frame's content in its place, the same frames give the same
// bytes, and bad input fails loudly.
#include "uavsim/render/video_writer.h"

#include <gtest/gtest.h>

extern "C" {
#include <libavutil/log.h>
}

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "support/files.h"
#include "support/video.h"

namespace uavsim::render {
namespace {

using uavsim::testing::DecodedVideo;
using uavsim::testing::DecodeVideo;
using uavsim::testing::ReadFile;
using uavsim::testing::ScratchDir;

// x264 reports its settings and statistics at info level for every video; keep the test log to
// warnings and errors.
const int kQuietLibav = (av_log_set_level(AV_LOG_WARNING), 0);

constexpr int kWidth = 320;   // [pixels]
constexpr int kHeight = 180;  // [pixels]
constexpr int kFps = 30;      // [frames/s]

/// Frame `index` of a moving pattern: a gradient background and a bright square sliding right,
/// so the encoder has motion and texture to code.
RgbImage MovingFrame(int index) {
  RgbImage image{kWidth, kHeight, std::vector<std::uint8_t>(kWidth * kHeight * 3)};
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      std::uint8_t* p = &image.rgb[(y * kWidth + x) * 3];
      p[0] = static_cast<std::uint8_t>(x * 255 / kWidth);
      p[1] = static_cast<std::uint8_t>(y * 255 / kHeight);
      p[2] = 96;
      if (x >= 4 * index && x < 4 * index + 40 && y >= 70 && y < 110) p[0] = p[1] = p[2] = 250;
    }
  }
  return image;
}

/// Four solid quadrants in mid-saturated colours (away from the gamut's edge, where YUV clipping
/// would add its own error).
constexpr std::array<std::array<int, 3>, 4> kQuadrants = {
    {{200, 40, 40}, {40, 160, 60}, {50, 70, 200}, {220, 220, 220}}};

RgbImage QuadrantFrame() {
  RgbImage image{kWidth, kHeight, std::vector<std::uint8_t>(kWidth * kHeight * 3)};
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const auto& c = kQuadrants[(y < kHeight / 2 ? 0 : 2) + (x < kWidth / 2 ? 0 : 1)];
      for (int k = 0; k < 3; ++k)
        image.rgb[(y * kWidth + x) * 3 + k] = static_cast<std::uint8_t>(c[k]);
    }
  }
  return image;
}

void WriteMovingVideo(const std::filesystem::path& file, int frames) {
  VideoWriter writer(file, kWidth, kHeight, kFps);
  for (int i = 0; i < frames; ++i) writer.AddFrame(MovingFrame(i));
  EXPECT_EQ(writer.frames_written(), frames);
  writer.Finish();
}

/// The mean of channel k over [x0, x1) x [y0, y1) of `image`.
double MeanOf(const RgbImage& image, int x0, int x1, int y0, int y1, int k) {
  double sum = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x)
      sum += image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + k];
  }
  return sum / (static_cast<double>(x1 - x0) * (y1 - y0));
}

TEST(VideoWriterTest, FramesDecodeWithSizeCodecAndDuration) {
  ScratchDir dir("video_decode");
  const auto file = dir / "run.mp4";
  WriteMovingVideo(file, 45);
  const DecodedVideo video = DecodeVideo(file);
  EXPECT_EQ(video.width, kWidth);
  EXPECT_EQ(video.height, kHeight);
  EXPECT_EQ(video.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(video.pixel_format, AV_PIX_FMT_YUV420P);
  // 45 frames at 30 frames/s; the container's duration may round to its time base, never by as
  // much as a frame.
  EXPECT_NEAR(video.duration_s, 1.5, 1.0 / kFps);
  // Every frame where it was added, in order: frame i's white square spans x from 4 i to 4 i + 40
  // (rows 70 to 110), the only pixels bright in all three channels (the background's blue is 96).
  ASSERT_EQ(video.frames.size(), 45u);
  for (int i = 0; i < 45; ++i) {
    const RgbImage& frame = video.frames[i];
    ASSERT_EQ(frame.width, kWidth);
    ASSERT_EQ(frame.height, kHeight);
    double sum_x = 0;
    int bright = 0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const std::uint8_t* p = &frame.rgb[(static_cast<std::size_t>(y) * kWidth + x) * 3];
        if (p[0] > 200 && p[1] > 200 && p[2] > 200) {
          sum_x += x + 0.5;
          ++bright;
        }
      }
    }
    // 40 x 40 pixels give or take its blurred rim; its centre to a pixel (a frame's shift is 4).
    EXPECT_NEAR(bright, 1600, 160) << "frame " << i;
    EXPECT_NEAR(sum_x / std::max(bright, 1), 4 * i + 20, 1.0) << "frame " << i;
    // Its inside, 4 pixels clear of its edges, is the white it was drawn in.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(MeanOf(frame, 4 * i + 4, 4 * i + 36, 74, 106, k), 250, 6.0) << "frame " << i;
    }
  }
}

TEST(VideoWriterTest, SolidColoursSurviveEncoding) {
  ScratchDir dir("video_colour");
  const auto file = dir / "quadrants.mp4";
  {
    VideoWriter writer(file, kWidth, kHeight, kFps);
    const RgbImage frame = QuadrantFrame();
    for (int i = 0; i < 30; ++i) writer.AddFrame(frame);
  }  // the destructor finishes the file
  const DecodedVideo video = DecodeVideo(file);
  ASSERT_EQ(video.frames.size(), 30u);
  // Mean colour of each quadrant's interior, 16 pixels clear of the quadrant edges: 4:2:0 chroma
  // and the 16 x 16 macroblocks blur colour across an edge, not inside a flat area. Every frame:
  // the first is coded on its own, the others from it.
  constexpr int kInset = 16;
  for (std::size_t i = 0; i < video.frames.size(); ++i) {
    ASSERT_EQ(video.frames[i].width, kWidth);
    ASSERT_EQ(video.frames[i].height, kHeight);
    for (int q = 0; q < 4; ++q) {
      const int x0 = (q % 2) * kWidth / 2 + kInset, x1 = (q % 2 + 1) * kWidth / 2 - kInset;
      const int y0 = (q / 2) * kHeight / 2 + kInset, y1 = (q / 2 + 1) * kHeight / 2 - kInset;
      for (int k = 0; k < 3; ++k) {
        // 6 levels of 255: RGB -> limited-range YUV -> RGB rounds by about 1 level a channel, and
        // H.264 at CRF 23 quantizes a flat block's DC coefficient by a few levels (measured: at
        // most 3 low, all quadrants); a wrong colour matrix or range is off by 10 to 40 levels.
        EXPECT_NEAR(MeanOf(video.frames[i], x0, x1, y0, y1, k), kQuadrants[q][k], 6.0)
            << "frame " << i << " quadrant " << q << " channel " << k;
      }
    }
  }
}

TEST(VideoWriterTest, AVideoAnErrorStopsHalfWayIsRemoved) {
  ScratchDir dir("video_unwound");
  const auto file = dir / "stopped.mp4";
  try {
    VideoWriter writer(file, kWidth, kHeight, kFps);
    writer.AddFrame(QuadrantFrame());
    throw std::runtime_error("the renderer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(dir / "stopped.mp4.tmp"));
}

TEST(VideoWriterTest, SameFramesGiveIdenticalBytes) {
  ScratchDir dir("video_determinism");
  WriteMovingVideo(dir / "a.mp4", 45);
  WriteMovingVideo(dir / "b.mp4", 45);
  const std::string a = ReadFile(dir / "a.mp4");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == ReadFile(dir / "b.mp4"));
}

TEST(VideoWriterTest, WrongFrameSizeThrows) {
  ScratchDir dir("video_size");
  VideoWriter writer(dir / "v.mp4", kWidth, kHeight, kFps);
  RgbImage small{100, 100, std::vector<std::uint8_t>(100 * 100 * 3)};
  EXPECT_THROW(writer.AddFrame(small), std::invalid_argument);
  RgbImage short_buffer{kWidth, kHeight, std::vector<std::uint8_t>(10)};
  EXPECT_THROW(writer.AddFrame(short_buffer), std::invalid_argument);
  EXPECT_EQ(writer.frames_written(), 0);
  EXPECT_THROW(VideoWriter(dir / "odd.mp4", 321, 180, kFps), std::invalid_argument);
  EXPECT_THROW(VideoWriter(dir / "still.mp4", kWidth, kHeight, 0), std::invalid_argument);
}

TEST(VideoWriterTest, WritesTmpUntilFinishThenRenames) {
  ScratchDir dir("video_tmp");
  const auto file = dir / "v.mp4";
  const auto tmp = dir / "v.mp4.tmp";
  VideoWriter writer(file, kWidth, kHeight, kFps);
  for (int i = 0; i < 5; ++i) writer.AddFrame(MovingFrame(i));
  EXPECT_TRUE(std::filesystem::exists(tmp));
  EXPECT_FALSE(std::filesystem::exists(file));
  writer.Finish();
  EXPECT_FALSE(std::filesystem::exists(tmp));
  EXPECT_TRUE(std::filesystem::exists(file));
  writer.Finish();  // idempotent
  EXPECT_THROW(writer.AddFrame(MovingFrame(0)), std::logic_error);
}

TEST(VideoWriterTest, BadPathThrowsNamingIt) {
  const std::filesystem::path file = "/nonexistent_uavsim_folder/run/video.mp4";
  try {
    VideoWriter writer(file, kWidth, kHeight, kFps);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace uavsim::render
