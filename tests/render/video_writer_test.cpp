// VideoWriter: what it writes decodes (frame count, size, codec, pixel format, duration, colours)
// through libavformat/libavcodec, the same frames give the same bytes, and bad input fails loudly.
#include "uavsim/render/video_writer.h"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "support/files.h"

namespace uavsim::render {
namespace {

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

/// What a decoder sees in a video file.
struct Decoded {
  AVCodecID codec = AV_CODEC_ID_NONE;
  int pixel_format = AV_PIX_FMT_NONE;
  int width = 0, height = 0;
  double duration_s = 0;
  int frames = 0;
  RgbImage last_frame;  // converted back to RGB with BT.709, limited range
};

Decoded Decode(const std::filesystem::path& file) {
  Decoded out;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, file.c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "cannot open " << file;
    return out;
  }
  EXPECT_GE(avformat_find_stream_info(format, nullptr), 0);
  const AVCodec* decoder = nullptr;
  const int stream_index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  EXPECT_GE(stream_index, 0);
  if (stream_index < 0 || decoder == nullptr) {
    avformat_close_input(&format);
    return out;
  }
  const AVStream* stream = format->streams[stream_index];
  out.codec = stream->codecpar->codec_id;
  out.pixel_format = stream->codecpar->format;
  out.width = stream->codecpar->width;
  out.height = stream->codecpar->height;
  out.duration_s = stream->duration * av_q2d(stream->time_base);

  AVCodecContext* codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(codec, stream->codecpar);
  EXPECT_GE(avcodec_open2(codec, decoder, nullptr), 0);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(codec, frame) >= 0) {
      ++out.frames;
      out.last_frame = RgbImage{frame->width, frame->height,
                                std::vector<std::uint8_t>(frame->width * frame->height * 3)};
      SwsContext* scaler =
          sws_getContext(frame->width, frame->height, static_cast<AVPixelFormat>(frame->format),
                         frame->width, frame->height, AV_PIX_FMT_RGB24,
                         SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
      sws_setColorspaceDetails(scaler, sws_getCoefficients(SWS_CS_ITU709), 0,
                               sws_getCoefficients(SWS_CS_ITU709), 1, 0, 1 << 16, 1 << 16);
      std::uint8_t* const rgb[] = {out.last_frame.rgb.data()};
      const int stride[] = {3 * frame->width};
      sws_scale(scaler, frame->data, frame->linesize, 0, frame->height, rgb, stride);
      sws_freeContext(scaler);
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == stream_index) {
      EXPECT_GE(avcodec_send_packet(codec, packet), 0);
      receive();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(codec, nullptr);  // drain
  receive();
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
  return out;
}

void WriteMovingVideo(const std::filesystem::path& file, int frames) {
  VideoWriter writer(file, kWidth, kHeight, kFps);
  for (int i = 0; i < frames; ++i) writer.AddFrame(MovingFrame(i));
  EXPECT_EQ(writer.frames_written(), frames);
  writer.Finish();
}

TEST(VideoWriterTest, FramesDecodeWithSizeCodecAndDuration) {
  ScratchDir dir("video_decode");
  const auto file = dir / "run.mp4";
  WriteMovingVideo(file, 45);
  const Decoded video = Decode(file);
  EXPECT_EQ(video.frames, 45);
  EXPECT_EQ(video.width, kWidth);
  EXPECT_EQ(video.height, kHeight);
  EXPECT_EQ(video.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(video.pixel_format, AV_PIX_FMT_YUV420P);
  // 45 frames at 30 frames/s; the container's duration may round to its time base, never by as
  // much as a frame.
  EXPECT_NEAR(video.duration_s, 1.5, 1.0 / kFps);
}

TEST(VideoWriterTest, SolidColoursSurviveEncoding) {
  ScratchDir dir("video_colour");
  const auto file = dir / "quadrants.mp4";
  {
    VideoWriter writer(file, kWidth, kHeight, kFps);
    const RgbImage frame = QuadrantFrame();
    for (int i = 0; i < 30; ++i) writer.AddFrame(frame);
  }  // the destructor finishes the file
  const Decoded video = Decode(file);
  ASSERT_EQ(video.frames, 30);
  ASSERT_EQ(video.last_frame.width, kWidth);
  // Mean colour of each quadrant's interior, 16 pixels clear of the quadrant edges: 4:2:0 chroma
  // and the 16 x 16 macroblocks blur colour across an edge, not inside a flat area.
  constexpr int kInset = 16;
  for (int q = 0; q < 4; ++q) {
    const int x0 = (q % 2) * kWidth / 2 + kInset, x1 = (q % 2 + 1) * kWidth / 2 - kInset;
    const int y0 = (q / 2) * kHeight / 2 + kInset, y1 = (q / 2 + 1) * kHeight / 2 - kInset;
    std::array<double, 3> sum{};
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        for (int k = 0; k < 3; ++k) sum[k] += video.last_frame.rgb[(y * kWidth + x) * 3 + k];
      }
    }
    const double count = static_cast<double>(x1 - x0) * (y1 - y0);
    for (int k = 0; k < 3; ++k) {
      // 6 levels of 255: RGB -> limited-range YUV -> RGB rounds by about 1 level a channel, and
      // H.264 at CRF 23 quantizes a flat block's DC coefficient by a few levels (measured: at
      // most 3 low, all quadrants); a wrong colour matrix or range is off by 10 to 40 levels.
      EXPECT_NEAR(sum[k] / count, kQuadrants[q][k], 6.0) << "quadrant " << q << " channel " << k;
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
