// What the fuzz targets share: an input cut into parts at "\n%%\n" lines, and a scratch file for
// the loaders that read a path (docs/testing.md, "Fuzzing").
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace uavsim::fuzz {

/// The input's parts, in order: split at each line that is exactly "%%".
inline std::vector<std::string> Parts(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kCut = "\n%%\n";
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t at = text.find(kCut); at != std::string_view::npos; at = text.find(kCut, from)) {
    parts.emplace_back(text.substr(from, at - from));
    from = at + kCut.size();
  }
  parts.emplace_back(text.substr(from));
  return parts;
}

/// `text` written to a file of this process named `name`, under the system's temporary folder.
inline std::filesystem::path Scratch(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("uavsim_fuzz_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

}  // namespace uavsim::fuzz
