// Video files: RGB frames encoded in process to H.264 in an MP4 container (libavcodec's libx264,
// libavformat's mp4 muxer). libav types stay inside render/src/video_writer.cpp.
//
// Determinism is a feature: the same frames give a byte-identical file, because the encoder runs
// single-threaded (x264's frame threads and lookahead thread would otherwise make rate control
// depend on scheduling), the GOP is fixed (no scene-cut keyframes), and encoder and muxer run
// bit-exact (no library version strings, no creation time in the container).
//
// The encoding runs on one thread of the writer's own: AddFrame copies the frame into a queue of
// two and returns, so the caller draws the next frame while x264 codes this one, on another core.
// That thread takes the frames in order and is the only one that touches libav until Finish.
#pragma once

#include <filesystem>
#include <memory>

#include "uavsim/render/image.h"

namespace uavsim::render {

/// Writes an MP4 file frame by frame. The video is written to `<file>.tmp` and renamed to `file`
/// by Finish, so a run that stops half-way leaves no half-written video under the final name.
/// Not thread-safe: calls must not overlap (threads may take turns under a lock, as the frames
/// of pipeline::RunVideo's render threads do). A moved-from writer may only be destroyed
/// or assigned to.
class VideoWriter {
 public:
  /// libav logs every encode's settings and statistics by default; this keeps it to warnings and
  /// errors for the whole process (a program-wide choice, so the program makes it, not the writer).
  static void QuietLibraryLogs();

  /// Opens `<file>.tmp` and the encoder. `width` and `height` [pixels] must be even and positive
  /// (4:2:0 chroma covers 2 x 2 pixels) and `fps` [frames/s] positive: std::invalid_argument
  /// otherwise, with the value. A libav failure (folder missing, encoder unavailable) throws
  /// std::runtime_error with libav's reason and the path.
  explicit VideoWriter(const std::filesystem::path& file, int width = 1280, int height = 720,
                       int fps = 30);
  /// Finishes the file if Finish has not run, unless an exception is unwinding the writer's
  /// scope: the video it stopped half-way is then removed (`<file>.tmp`, never renamed). Never
  /// throws (an error finishing removes `<file>.tmp` too).
  ~VideoWriter();
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Queues one frame for encoding (waiting while two are queued); it is shown for 1 / fps
  /// seconds. The image must be width x height with 3 bytes a pixel: std::invalid_argument
  /// otherwise, with both sizes. After Finish: std::logic_error. A libav failure throws
  /// std::runtime_error with its reason and the path, from the AddFrame or Finish after it.
  void AddFrame(const RgbImage& frame);

  /// Flushes the encoder, writes the MP4 trailer and renames `<file>.tmp` to `file`. Idempotent.
  /// On a libav failure `<file>.tmp` is removed and std::runtime_error names the reason and path.
  void Finish();

  /// Frames accepted by AddFrame so far.
  int frames_written() const;

  int width() const;                          ///< [pixels]
  int height() const;                         ///< [pixels]
  int fps() const;                            ///< [frames/s]
  const std::filesystem::path& path() const;  ///< the final file, written by Finish

 private:
  struct Encoder;  // libav state
  std::unique_ptr<Encoder> encoder_;
};

}  // namespace uavsim::render
