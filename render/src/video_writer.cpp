// H.264 in MP4 through libavcodec (libx264) and libavformat; RGB to 4:2:0 YUV through libswscale.
// The pipeline: RgbImage -> sws_scale (BT.709, limited range) -> AVFrame -> libx264 -> packets
// rescaled from the encoder's 1/fps time base to the stream's -> mp4 muxer -> <file>.tmp.
// AddFrame copies the frame into a short queue; one encoding thread of the writer's own takes the
// frames in order and runs everything after the copy, so the caller renders the next frame while
// this one is encoded. One thread, frames in order, x264 single-threaded: the same bytes as
// encoding in the caller.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cerrno>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "uavsim/render/video_writer.h"

namespace uavsim::render {
namespace {

// Encoder settings, fixed so that a video's size and look do not depend on the machine.
// veryfast: single-threaded x264 at 1280 x 720 must keep up with the renderer (the video target is
// 30 frames/s including rendering, on 2 cores); slower presets buy little on flat synthetic scenes.
constexpr const char* kPreset = "veryfast";
// CRF 23 is x264's default quality; HUD text stays sharp and a 60x-compressed run stays small.
constexpr const char* kCrf = "23";
// Keyframe every 2 s of video, never in between: scenecut=0 stops x264 placing extra keyframes
// where the picture changes, so the GOP is the same for every video (seeking costs at most 2 s of
// decoding).
constexpr int kGopSeconds = 2;
constexpr const char* kX264Params = "scenecut=0";
// Frames copied but not yet encoded: two keep the encoder busy while the caller renders, and
// bound the memory (2.8 MB a 1280 x 720 frame).
constexpr std::size_t kQueuedFrames = 2;

std::string AvError(int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof text);
  return text;
}

/// Throws std::runtime_error naming the libav call, the file and libav's reason.
void Check(int error, const char* call, const std::filesystem::path& file) {
  if (error >= 0) return;
  throw std::runtime_error("VideoWriter: " + std::string(call) + " failed for " + file.string() +
                           ": " + AvError(error));
}

struct FormatCloser {
  void operator()(AVFormatContext* format) const {
    if (format->pb != nullptr) avio_closep(&format->pb);
    avformat_free_context(format);
  }
};
struct CodecCloser {
  void operator()(AVCodecContext* codec) const { avcodec_free_context(&codec); }
};
struct FrameCloser {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct PacketCloser {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
struct ScalerCloser {
  void operator()(SwsContext* scaler) const { sws_freeContext(scaler); }
};

/// An AVDictionary built from key-value pairs; libav consumes the entries it knows.
class Options {
 public:
  Options() = default;
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  ~Options() { av_dict_free(&entries_); }

  void Set(const char* key, const char* value) { av_dict_set(&entries_, key, value, 0); }
  AVDictionary** get() { return &entries_; }
  /// The keys libav did not consume, comma-separated ("" if all were used).
  std::string Unused() const {
    std::string keys;
    const AVDictionaryEntry* entry = nullptr;
    while ((entry = av_dict_get(entries_, "", entry, AV_DICT_IGNORE_SUFFIX)) != nullptr) {
      keys += (keys.empty() ? "" : ", ") + std::string(entry->key);
    }
    return keys;
  }

 private:
  AVDictionary* entries_ = nullptr;
};

std::filesystem::path TmpPath(const std::filesystem::path& file) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  return tmp;
}

}  // namespace

struct VideoWriter::Encoder {
  std::filesystem::path file;
  std::filesystem::path tmp_file;
  int width = 0;   // [pixels]
  int height = 0;  // [pixels]
  int fps = 0;     // [frames/s]
  int frames = 0;
  bool finished = false;
  int uncaught_at_open = 0;  // std::uncaught_exceptions() when the writer was made

  std::unique_ptr<AVFormatContext, FormatCloser> format;
  std::unique_ptr<AVCodecContext, CodecCloser> codec;
  AVStream* stream = nullptr;  // owned by `format`
  std::unique_ptr<AVFrame, FrameCloser> yuv;
  std::unique_ptr<AVPacket, PacketCloser> packet;
  std::unique_ptr<SwsContext, ScalerCloser> scaler;

  // The encoding thread and what it shares with the caller, under `mutex`.
  std::thread worker;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<std::uint8_t>> queued;  // RGB frames in order, oldest first
  std::vector<std::vector<std::uint8_t>> spare;  // encoded frames' buffers, for reuse
  bool closing = false;                          // no more frames: the thread ends when drained
  std::exception_ptr failure;                    // the thread's first error; it then stops
  std::int64_t encoded = 0;                      // frames given to x264, by the thread

  ~Encoder() {
    try {
      Drain();
    } catch (...) {
      // reported by Finish already, or the writer is being discarded
    }
  }

  void Open();
  void OpenCodec();       // Open's steps: the encoder,
  void AllocateFrames();  // and the frame and scaler that feed it
  void Encode(const std::vector<std::uint8_t>& rgb);  // on the encoding thread
  void Run() noexcept;                                // the encoding thread's loop
  void Enqueue(const RgbImage& frame);
  /// Waits for every queued frame to be encoded and ends the thread; rethrows its error.
  void Drain();
  void Send(const AVFrame* frame);  // nullptr flushes
  void Close();
  void Discard() noexcept;
};

void VideoWriter::Encoder::Encode(const std::vector<std::uint8_t>& rgb) {
  // The encoder may still hold the previous frame's buffer (lookahead); take a fresh one if so.
  Check(av_frame_make_writable(yuv.get()), "av_frame_make_writable", file);
  const std::uint8_t* const source[] = {rgb.data()};
  const int source_stride[] = {3 * width};
  sws_scale(scaler.get(), source, source_stride, 0, height, yuv->data, yuv->linesize);
  yuv->pts = encoded++;  // in 1/fps ticks
  Send(yuv.get());
}

void VideoWriter::Encoder::Run() noexcept {
  std::unique_lock lock(mutex);
  for (;;) {
    changed.wait(lock, [&] { return !queued.empty() || closing; });
    if (queued.empty()) return;  // closing and drained
    std::vector<std::uint8_t> rgb = std::move(queued.front());
    queued.pop_front();
    lock.unlock();
    std::exception_ptr error;
    try {
      Encode(rgb);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    spare.push_back(std::move(rgb));
    changed.notify_all();
    if (error) {
      failure = error;
      queued.clear();
      return;
    }
  }
}

void VideoWriter::Encoder::Enqueue(const RgbImage& frame) {
  if (!worker.joinable()) worker = std::thread([this] { Run(); });
  std::unique_lock lock(mutex);
  changed.wait(lock, [&] { return queued.size() < kQueuedFrames || failure; });
  if (failure) {
    lock.unlock();
    Drain();  // rethrows
  }
  std::vector<std::uint8_t> rgb;
  if (!spare.empty()) {
    rgb = std::move(spare.back());
    spare.pop_back();
  }
  lock.unlock();
  rgb.assign(frame.rgb.begin(), frame.rgb.end());  // the copy runs outside the lock
  lock.lock();
  queued.push_back(std::move(rgb));
  changed.notify_all();
}

void VideoWriter::Encoder::Drain() {
  if (worker.joinable()) {
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    changed.notify_all();
    worker.join();
  }
  // Kept: a writer whose thread failed stays failed, so Finish discards the file.
  if (failure) std::rethrow_exception(failure);
}

void VideoWriter::Encoder::Open() {
  // The muxer is named, not guessed from the extension: the file being written ends in ".tmp".
  AVFormatContext* raw_format = nullptr;
  Check(avformat_alloc_output_context2(&raw_format, nullptr, "mp4", tmp_file.c_str()),
        "avformat_alloc_output_context2", file);
  format.reset(raw_format);
  format->flags |= AVFMT_FLAG_BITEXACT;  // no "Lavf" version string, no creation time

  OpenCodec();
  stream = avformat_new_stream(format.get(), nullptr);
  if (stream == nullptr) Check(AVERROR(ENOMEM), "avformat_new_stream", file);
  stream->time_base = codec->time_base;  // a hint; the muxer may pick a finer one
  stream->avg_frame_rate = codec->framerate;
  Check(avcodec_parameters_from_context(stream->codecpar, codec.get()),
        "avcodec_parameters_from_context", file);

  AllocateFrames();
  Check(avio_open(&format->pb, tmp_file.c_str(), AVIO_FLAG_WRITE), "avio_open", file);
  Options muxer_options;
  // moov before mdat, so a browser plays the README's video before it has all of it.
  muxer_options.Set("movflags", "+faststart");
  Check(avformat_write_header(format.get(), muxer_options.get()), "avformat_write_header", file);
  if (const std::string unused = muxer_options.Unused(); !unused.empty()) {
    throw std::logic_error("VideoWriter: the mp4 muxer ignored the options " + unused);
  }
}

// libx264 at the settings the header states, bit-exact and tagged BT.709.
void VideoWriter::Encoder::OpenCodec() {
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (x264 == nullptr) {
    throw std::runtime_error("VideoWriter: this libavcodec has no libx264 encoder (writing " +
                             file.string() + ")");
  }
  codec.reset(avcodec_alloc_context3(x264));
  if (codec == nullptr) Check(AVERROR(ENOMEM), "avcodec_alloc_context3", file);
  codec->width = width;
  codec->height = height;
  codec->pix_fmt = AV_PIX_FMT_YUV420P;
  codec->time_base = AVRational{1, fps};
  codec->framerate = AVRational{fps, 1};
  codec->gop_size = kGopSeconds * fps;
  codec->thread_count = 1;  // determinism: see the header
  codec->flags |= AV_CODEC_FLAG_BITEXACT;
  if ((format->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
    codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;  // mp4 keeps SPS/PPS in the avcC box
  }
  // Rendered frames are sRGB; tag the video as BT.709 (HD) limited range, which the scaler below
  // produces, so players convert it back with the same matrix.
  codec->color_range = AVCOL_RANGE_MPEG;
  codec->colorspace = AVCOL_SPC_BT709;
  codec->color_primaries = AVCOL_PRI_BT709;
  codec->color_trc = AVCOL_TRC_BT709;

  Options encoder_options;
  encoder_options.Set("preset", kPreset);
  encoder_options.Set("crf", kCrf);
  encoder_options.Set("x264-params", kX264Params);
  // No "tune": x264's defaults for its preset.
  Check(avcodec_open2(codec.get(), x264, encoder_options.get()), "avcodec_open2 (libx264)", file);
  if (const std::string unused = encoder_options.Unused(); !unused.empty()) {
    throw std::logic_error("VideoWriter: libx264 ignored the options " + unused);
  }
}

// The YUV frame x264 is given and the scaler that fills it from RGB.
void VideoWriter::Encoder::AllocateFrames() {
  yuv.reset(av_frame_alloc());
  packet.reset(av_packet_alloc());
  if (yuv == nullptr || packet == nullptr) Check(AVERROR(ENOMEM), "av_frame_alloc", file);
  yuv->format = AV_PIX_FMT_YUV420P;
  yuv->width = width;
  yuv->height = height;
  yuv->color_range = codec->color_range;
  yuv->colorspace = codec->colorspace;
  Check(av_frame_get_buffer(yuv.get(), 0), "av_frame_get_buffer", file);

  // Same size, so no scaling filter runs; BITEXACT and ACCURATE_RND pick swscale's exact code
  // paths, so the YUV planes (and the file) do not depend on which SIMD the CPU has.
  scaler.reset(sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                              SWS_BILINEAR | SWS_BITEXACT | SWS_ACCURATE_RND, nullptr, nullptr,
                              nullptr));
  if (scaler == nullptr) Check(AVERROR(EINVAL), "sws_getContext", file);
  // Full-range RGB in, BT.709 limited-range YUV out (brightness 0, contrast and saturation 1.0 in
  // 16.16 fixed point).
  // (Returns -1, not an AVERROR code, when the conversion does not support colour details.)
  if (sws_setColorspaceDetails(scaler.get(), sws_getCoefficients(SWS_CS_ITU709), 1,
                               sws_getCoefficients(SWS_CS_ITU709), 0, 0, 1 << 16, 1 << 16) < 0) {
    throw std::runtime_error("VideoWriter: swscale cannot convert RGB24 to BT.709 YUV 4:2:0 for " +
                             file.string());
  }
}

void VideoWriter::Encoder::Send(const AVFrame* frame) {
  Check(avcodec_send_frame(codec.get(), frame), "avcodec_send_frame", file);
  for (;;) {
    const int received = avcodec_receive_packet(codec.get(), packet.get());
    if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
    Check(received, "avcodec_receive_packet", file);
    // Every frame lasts one tick of 1/fps; libx264 leaves the duration unset, and the muxer needs
    // it for the last sample (otherwise the video is a frame short).
    if (packet->duration == 0) packet->duration = 1;
    av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    // Takes the packet's reference and leaves it blank for the next receive.
    Check(av_interleaved_write_frame(format.get(), packet.get()), "av_interleaved_write_frame",
          file);
  }
}

void VideoWriter::Encoder::Close() {
  Drain();
  Send(nullptr);  // drain x264's lookahead and B-frame delay
  Check(av_write_trailer(format.get()), "av_write_trailer", file);
  Check(avio_closep(&format->pb), "avio_closep", file);
  std::error_code error;
  std::filesystem::rename(tmp_file, file, error);
  if (error) {
    throw std::runtime_error("VideoWriter: cannot rename " + tmp_file.string() + " to " +
                             file.string() + ": " + error.message());
  }
}

void VideoWriter::Encoder::Discard() noexcept {
  finished = true;
  try {
    Drain();  // the thread must stop using the encoder before it goes
  } catch (...) {
    // the file is removed anyway
  }
  format.reset();  // closes the file before it is removed
  std::error_code ignored;
  std::filesystem::remove(tmp_file, ignored);
}

void VideoWriter::QuietLibraryLogs() { av_log_set_level(AV_LOG_WARNING); }

VideoWriter::VideoWriter(const std::filesystem::path& file, int width, int height, int fps)
    : encoder_(std::make_unique<Encoder>()) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw std::invalid_argument(
        "VideoWriter: width and height must be even and positive (4:2:0 chroma), got " +
        std::to_string(width) + " x " + std::to_string(height));
  }
  if (fps <= 0) {
    throw std::invalid_argument("VideoWriter: fps must be positive, got " + std::to_string(fps));
  }
  encoder_->file = file;
  encoder_->tmp_file = TmpPath(file);
  encoder_->width = width;
  encoder_->height = height;
  encoder_->fps = fps;
  encoder_->uncaught_at_open = std::uncaught_exceptions();
  try {
    encoder_->Open();
  } catch (...) {
    encoder_->Discard();
    throw;
  }
}

VideoWriter::~VideoWriter() {
  if (encoder_ == nullptr || encoder_->finished) return;
  if (std::uncaught_exceptions() > encoder_->uncaught_at_open) {
    encoder_->Discard();  // an error stopped the video half-way
    return;
  }
  try {
    Finish();
  } catch (...) {
    // Finish has removed the temporary file; a destructor has nowhere to report the reason.
  }
}

VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&& other) noexcept {
  if (this != &other) {
    VideoWriter finishing(std::move(*this));  // finishes the file this writer held
    encoder_ = std::move(other.encoder_);
  }
  return *this;
}

void VideoWriter::AddFrame(const RgbImage& frame) {
  Encoder& e = *encoder_;
  if (e.finished) {
    throw std::logic_error("VideoWriter: AddFrame after Finish on " + e.file.string());
  }
  const std::size_t expected_bytes = static_cast<std::size_t>(e.width) * e.height * 3;
  if (frame.width != e.width || frame.height != e.height || frame.rgb.size() != expected_bytes) {
    throw std::invalid_argument(
        "VideoWriter: frame is " + std::to_string(frame.width) + " x " +
        std::to_string(frame.height) + " (" + std::to_string(frame.rgb.size()) + " bytes), " +
        e.file.string() + " takes " + std::to_string(e.width) + " x " + std::to_string(e.height) +
        " (" + std::to_string(expected_bytes) + " bytes)");
  }
  e.Enqueue(frame);
  ++e.frames;
}

void VideoWriter::Finish() {
  Encoder& e = *encoder_;
  if (e.finished) return;
  try {
    e.Close();
  } catch (...) {
    e.Discard();
    throw;
  }
  e.finished = true;
  e.format.reset();
  e.codec.reset();
}

int VideoWriter::frames_written() const {
  return encoder_->frames;
}
int VideoWriter::width() const {
  return encoder_->width;
}
int VideoWriter::height() const {
  return encoder_->height;
}
int VideoWriter::fps() const {
  return encoder_->fps;
}
const std::filesystem::path& VideoWriter::path() const {
  return encoder_->file;
}

}  // namespace uavsim::render
