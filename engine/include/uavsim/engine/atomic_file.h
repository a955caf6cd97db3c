// Files that appear under their final name only once complete: written to `<name>.tmp`, renamed on
// Commit. An interrupted or failed write leaves no partial file behind.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

namespace uavsim::engine {

class AtomicFile {
 public:
  /// Opens `<path>.tmp`. Throws std::runtime_error naming it if it cannot be opened.
  explicit AtomicFile(std::filesystem::path path);
  /// Without a Commit, removes the temporary file.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return file_; }
  /// Flushes, closes and renames to the final name. Throws std::runtime_error if a write failed.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::FILE* file_ = nullptr;
};

/// Writes `text` to `path` through an AtomicFile.
void WriteTextAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace uavsim::engine
