#include "uavsim/engine/atomic_file.h"

#include <stdexcept>
#include <system_error>

namespace uavsim::engine {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot write " + tmp_.string());
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::error_code ignored;
    fs::remove(tmp_, ignored);  // never committed: leave no partial file behind
  }
}

void AtomicFile::Commit() {
  const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) throw std::runtime_error("cannot write " + tmp_.string());
  fs::rename(tmp_, path_);
}

void WriteTextAtomically(const fs::path& path, const std::string& text) {
  AtomicFile file(path);
  std::fwrite(text.data(), 1, text.size(), file.get());
  file.Commit();
}

}  // namespace uavsim::engine
