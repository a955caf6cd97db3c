// The scenario loader with --set overrides: the input's first part is a scenario file, each line
// of the second a "key=value" override. A malformed input is a ScenarioError, what `uavsim`
// answers with exit status 2; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "fuzz_input.h"
#include "uavsim/engine/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> parts = uavsim::fuzz::Parts(data, size);
  try {
    std::vector<uavsim::engine::ScenarioOverride> overrides;
    if (parts.size() > 1) {
      std::istringstream lines(parts[1]);
      for (std::string line; std::getline(lines, line);)
        overrides.push_back(uavsim::engine::ParseOverride(line));
    }
    uavsim::engine::LoadScenarioText(parts[0], "fuzz.toml", overrides);
  } catch (const uavsim::engine::ScenarioError&) {
  }
  return 0;
}
