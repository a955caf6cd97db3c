// Scenario files compiled into the program.
#pragma once

#include <string_view>

namespace uavsim::assets {

/// Text of assets/scenarios/paper.toml, the base of every scenario.
std::string_view PaperScenarioToml();

/// Text of assets/scenarios/city.toml, laid over the paper's like any scenario file.
std::string_view CityScenarioToml();

}  // namespace uavsim::assets
