// Video files for tests: what a decoder (libavformat/libavcodec) sees in one, every frame back in
// RGB, so that tests check a video's frames against what was drawn.
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/render/image.h"

namespace uavsim::testing {

/// What a decoder sees in a video file.
struct DecodedVideo {
  AVCodecID codec = AV_CODEC_ID_NONE;
  int pixel_format = AV_PIX_FMT_NONE;
  int width = 0, height = 0;
  double duration_s = 0;
  /// Every frame in display order, converted back to RGB with BT.709 from limited range (how
  /// VideoWriter encodes).
  std::vector<render::RgbImage> frames;
};

/// Decodes `file` whole; std::runtime_error naming the file and the step if libav fails.
inline DecodedVideo DecodeVideo(const std::filesystem::path& file) {
  const auto fail = [&](const std::string& step) {
    throw std::runtime_error("decoding " + file.string() + ": " + step + " failed");
  };
  DecodedVideo out;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, file.c_str(), nullptr, nullptr) < 0) fail("avformat_open_input");
  const AVCodec* decoder = nullptr;
  const int stream_index =
      avformat_find_stream_info(format, nullptr) < 0
          ? -1
          : av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (stream_index < 0 || decoder == nullptr) {
    avformat_close_input(&format);
    fail("finding a video stream");
  }
  const AVStream* stream = format->streams[stream_index];
  out.codec = stream->codecpar->codec_id;
  out.pixel_format = stream->codecpar->format;
  out.width = stream->codecpar->width;
  out.height = stream->codecpar->height;
  out.duration_s = stream->duration * av_q2d(stream->time_base);

  AVCodecContext* codec = avcodec_alloc_context3(decoder);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  bool ok = avcodec_parameters_to_context(codec, stream->codecpar) >= 0 &&
            avcodec_open2(codec, decoder, nullptr) >= 0;
  const auto receive = [&] {
    while (avcodec_receive_frame(codec, frame) >= 0) {
      render::RgbImage rgb{
          frame->width, frame->height,
          std::vector<std::uint8_t>(static_cast<std::size_t>(frame->width) * frame->height * 3)};
      SwsContext* scaler =
          sws_getContext(frame->width, frame->height, static_cast<AVPixelFormat>(frame->format),
                         frame->width, frame->height, AV_PIX_FMT_RGB24,
                         SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
      sws_setColorspaceDetails(scaler, sws_getCoefficients(SWS_CS_ITU709), 0,
                               sws_getCoefficients(SWS_CS_ITU709), 1, 0, 1 << 16, 1 << 16);
      std::uint8_t* const planes[] = {rgb.rgb.data()};
      const int stride[] = {3 * frame->width};
      sws_scale(scaler, frame->data, frame->linesize, 0, frame->height, planes, stride);
      sws_freeContext(scaler);
      out.frames.push_back(std::move(rgb));
    }
  };
  while (ok && av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == stream_index) {
      ok = avcodec_send_packet(codec, packet) >= 0;
      receive();
    }
    av_packet_unref(packet);
  }
  if (ok) {
    avcodec_send_packet(codec, nullptr);  // drain
    receive();
  }
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
  if (!ok) fail("opening the decoder or decoding a packet");
  return out;
}

}  // namespace uavsim::testing
