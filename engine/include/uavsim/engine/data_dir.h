// Where the program's data is: the assets it renders with (models, textures) and the report
// script. An installed uavsim keeps them in <prefix>/share/uavsim/, found from the program's own
// path, so a prefix can be moved as a whole; a uavsim run from its build tree uses the source tree
// it was built from (docs/architecture.md, "Installing").
#pragma once

#include <filesystem>

namespace uavsim::engine {

/// The folder holding assets/ and scripts/, the first of: $UAVSIM_DATA_DIR if set and not empty;
/// share/uavsim beside the bin/ folder of the running program if it holds assets/; the source
/// tree this was built from.
std::filesystem::path DataDir();

/// The running program's own file (/proc/self/exe), or empty if it cannot be told.
std::filesystem::path RunningProgram();

/// DataDir()/assets: models/, textures/, scenarios/.
std::filesystem::path AssetsDir();

/// DataDir()/scripts/report, the HTML report of run folders and comparisons.
std::filesystem::path ReportScript();

}  // namespace uavsim::engine
