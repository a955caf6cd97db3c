#include "uavsim/records/writing.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "uavsim/records/run_folder.h"

namespace uavsim::records {

namespace fs = std::filesystem;

namespace {

/// The marker's one line; IncompleteBy reads the command back from it.
constexpr const char* kMarkerPrefix = "uavsim ";
constexpr const char* kMarkerSuffix =
    " did not finish writing this folder: it was killed, or a write failed (docs/faults.md)\n";

std::string Failed(const fs::path& file, int error) {
  return "cannot write " + file.string() + ": " + std::strerror(error);
}

}  // namespace

AtomicFile::AtomicFile(fs::path path, std::size_t buffer_bytes)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp"), buffer_(new char[buffer_bytes]) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(Failed(tmp_, errno));
  file_ = fopencookie(
      this, "w",
      cookie_io_functions_t{.read = nullptr, .write = Write, .seek = nullptr, .close = Close});
  if (!file_) {
    const int error = errno;
    ::close(fd_);
    fs::remove(tmp_);
    throw WriteError(Failed(tmp_, error));
  }
  std::setvbuf(file_, buffer_.get(), _IOFBF, buffer_bytes);
}

ssize_t AtomicFile::Write(void* self, const char* data, std::size_t size) {
  AtomicFile& file = *static_cast<AtomicFile*>(self);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(file.fd_, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (file.error_ == 0) file.error_ = n < 0 ? errno : EIO;
      return 0;  // what a cookie stream's write returns on an error
    }
    done += static_cast<std::size_t>(n);
  }
  return static_cast<ssize_t>(size);
}

int AtomicFile::Close(void* self) {
  AtomicFile& file = *static_cast<AtomicFile*>(self);
  if (::close(file.fd_) != 0 && file.error_ == 0) file.error_ = errno;
  file.fd_ = -1;
  return file.error_ == 0 ? 0 : -1;
}

AtomicFile::~AtomicFile() {
  if (file_) Discard();  // never committed: leave no partial file behind
}

void AtomicFile::Discard() {
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ignored;
  fs::remove(tmp_, ignored);
}

void AtomicFile::Commit() {
  std::fflush(file_);
  if (error_ == 0 && std::ferror(file_)) error_ = EIO;
  // Close keeps what close(2) reports: a late ENOSPC or EIO on some file systems.
  std::fclose(file_);
  file_ = nullptr;
  std::error_code error;
  if (error_ != 0) {
    fs::remove(tmp_, error);
    throw WriteError(Failed(tmp_, error_));
  }
  fs::rename(tmp_, path_, error);
  if (error) {
    fs::remove(tmp_, error);
    throw WriteError("cannot rename " + tmp_.string() + " to " + path_.string() + ": " +
                     error.message());
  }
}

void WriteTextAtomically(const fs::path& path, const std::string& text) {
  AtomicFile file(path);
  std::fwrite(text.data(), 1, text.size(), file.get());
  file.Commit();
}

void MarkIncomplete(const fs::path& dir, const std::string& command) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw WriteError("cannot create the folder " + dir.string() + ": " + error.message());
  WriteTextAtomically(dir / kIncompleteMarker, kMarkerPrefix + command + kMarkerSuffix);
}

void ClearIncomplete(const fs::path& dir) {
  std::error_code error;
  fs::remove(dir / kIncompleteMarker, error);
  if (error)
    throw WriteError("cannot remove " + (dir / kIncompleteMarker).string() + ": " +
                     error.message());
}

std::optional<std::string> IncompleteBy(const fs::path& dir) {
  std::error_code error;
  if (!fs::exists(dir / kIncompleteMarker, error)) return std::nullopt;
  std::ifstream in(dir / kIncompleteMarker);
  std::string word, command;
  in >> word >> command;
  if (word + " " != kMarkerPrefix || command.empty()) return "unknown";
  return command;
}

std::string IncompleteMessage(const fs::path& dir, const std::string& by) {
  const std::string command = by == "unknown" ? "run" : by;
  const std::string force = command == "render"  ? "renders the dataset again"
                            : command == "train" ? "trains again"
                            : command == "run"
                                ? "flies the run again into the emptied folder"
                                : "starts afresh (without it, it goes on where it stopped)";
  return dir.string() + " is incomplete: `uavsim " + by +
         "` stopped there before it finished (killed, or a write " + "failed; its " +
         kIncompleteMarker +
         " file says so), so its files may be missing or from before; the same `uavsim " + command +
         "` command with --force " + force;
}

void RefuseIncompleteRun(const fs::path& dir) {
  const std::optional<std::string> by = IncompleteBy(dir);
  if (by == "run" || by == "unknown") throw RunFolderError(IncompleteMessage(dir, *by));
}

}  // namespace uavsim::records
