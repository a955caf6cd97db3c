// `uavsim scenario`: the scenario schema's reference, the paper scenario it writes, and any
// scenario resolved as a run would load it (docs/scenario-keys.md).
#pragma once

#include <CLI/CLI.hpp>

namespace uavsim::app {

/// Adds the subcommand to `app`; it runs from CLI11's callback during parsing.
void AddScenarioCommand(CLI::App& app);

}  // namespace uavsim::app
