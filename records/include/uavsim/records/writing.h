// How the files of an output folder (a run, its dataset, a sweep) are written so that a fault
// loses nothing (docs/faults.md): each file appears under its final name only once complete, and a
// folder being written holds an INCOMPLETE marker naming the command writing it until that command
// has finished. A full disk, a failed write or a `kill -9` leaves either complete files or the
// marker, never a truncated file under a final name.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace uavsim::records {

/// A file or folder that could not be written: the message names it and the system's reason
/// ("No space left on device", "Read-only file system").
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that appears under its final name only once complete: written to `<name>.tmp`, renamed
/// on Commit. A failed write, or one never committed, leaves no file behind. The stream keeps the
/// reason of the first write that failed, which a plain FILE loses (docs/faults.md).
class AtomicFile {
 public:
  /// Opens `<path>.tmp`, buffered by `buffer_bytes`. Throws WriteError if it cannot be opened.
  explicit AtomicFile(std::filesystem::path path, std::size_t buffer_bytes = std::size_t{1} << 20);
  /// Without a Commit, removes the temporary file.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return file_; }
  /// The errno of the first write that failed so far, 0 if none.
  int error() const { return error_; }
  /// Flushes, closes and renames to the final name. Throws WriteError naming the reason, the
  /// temporary file removed, if any write failed.
  void Commit();

 private:
  static ssize_t Write(void* self, const char* data, std::size_t size);
  static int Close(void* self);
  void Discard();

  std::filesystem::path path_;
  std::filesystem::path tmp_;
  int fd_ = -1;
  int error_ = 0;
  std::unique_ptr<char[]> buffer_;
  std::FILE* file_ = nullptr;
};

/// Writes `text` to `path` through an AtomicFile.
void WriteTextAtomically(const std::filesystem::path& path, const std::string& text);

/// The marker of a folder being written.
inline constexpr const char* kIncompleteMarker = "INCOMPLETE";

/// Creates `dir` if missing and marks it as being written by `uavsim <command>` ("run", "render",
/// "train", "compare", "sweep"). Throws WriteError if the folder cannot be made or written.
void MarkIncomplete(const std::filesystem::path& dir, const std::string& command);

/// Removes the marker of `dir`, if any: the command writing it has finished.
void ClearIncomplete(const std::filesystem::path& dir);

/// The command whose marker `dir` holds ("unknown" for a marker it cannot read), or none.
std::optional<std::string> IncompleteBy(const std::filesystem::path& dir);

/// "runs/x is incomplete: `uavsim run` stopped there ...", for `dir` marked by `by`, with what
/// the same command with --force does about it.
std::string IncompleteMessage(const std::filesystem::path& dir, const std::string& by);

/// Throws RunFolderError if `dir` holds the marker of a run that did not finish: its records may
/// be missing or from an earlier run, so nothing is read from them.
void RefuseIncompleteRun(const std::filesystem::path& dir);

}  // namespace uavsim::records
