// Scenario files compiled into the program.
#pragma once

#include <string_view>

namespace uavsim::assets {

/// Text of assets/scenarios/city.toml, laid over the paper's like any scenario file (the paper's,
/// the base of every scenario, is uavsim::engine::PaperScenarioToml()).
std::string_view CityScenarioToml();
/// Text of assets/scenarios/realistic.toml: the paper's scenario with energy beyond the paper.
std::string_view RealisticScenarioToml();

}  // namespace uavsim::assets
