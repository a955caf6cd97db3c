// Scenario files compiled into the program.
#pragma once

#include <string_view>

namespace uavsim::assets {

/// Text of assets/scenarios/paper.toml, the base of every scenario.
std::string_view PaperScenarioToml();

}  // namespace uavsim::assets
