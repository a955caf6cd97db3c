#include "uavsim/engine/data_dir.h"

#include <cstdlib>
#include <system_error>

namespace uavsim::engine {

namespace fs = std::filesystem;

fs::path RunningProgram() {
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : program;
}

fs::path DataDir() {
  if (const char* env = std::getenv("UAVSIM_DATA_DIR"); env != nullptr && *env != '\0') return env;
  const fs::path program = RunningProgram();
  if (!program.empty()) {
    const fs::path installed = program.parent_path().parent_path() / "share" / "uavsim";
    std::error_code error;
    if (fs::is_directory(installed / "assets", error)) return installed;
  }
  return UAVSIM_SOURCE_DIR;
}

fs::path AssetsDir() { return DataDir() / "assets"; }

fs::path ReportScript() { return DataDir() / "scripts" / "report"; }

}  // namespace uavsim::engine
