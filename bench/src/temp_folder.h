// A scratch folder for what a benchmark's runs write.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace uavsim::bench {

/// `uavsim-bench-<name>-<pid>` under the system's temporary directory, made empty on
/// construction and removed with everything in it when it goes out of scope, an exception
/// included. The process id keeps two benchmarks running at once apart.
class TempFolder {
 public:
  explicit TempFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("uavsim-bench-" + name + "-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;  // nothing to do about a file that cannot go
    std::filesystem::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace uavsim::bench
