#include "cli.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

namespace uavsim::app {

std::string CommaList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  return list;
}

std::string NameList(const std::string& before, const std::vector<std::string>& names) {
  std::string list = before;
  for (std::size_t k = 0; k < names.size(); ++k) {
    list += (list.empty() ? "" : ", ") + names[k] + (k == 0 ? " (default)" : "");
  }
  return list;
}

engine::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& sets,
                              std::optional<std::int64_t> seed,
                              const std::vector<engine::ScenarioOverride>& flags) {
  std::vector<engine::ScenarioOverride> overrides;
  for (const std::string& s : sets) overrides.push_back(engine::ParseOverride(s));
  overrides.insert(overrides.end(), flags.begin(), flags.end());
  if (seed)
    overrides.push_back(
        {"scenario.seed", std::to_string(*seed), "--seed " + std::to_string(*seed)});
  return engine::LoadScenarioArgument(path, overrides);
}

CLI::Validator ScenarioFileOrName() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto names = engine::BuiltinScenarioNames();
        if (std::filesystem::is_regular_file(text) ||
            std::find(names.begin(), names.end(), text) != names.end()) {
          return {};
        }
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        return "'" + text + "' is neither a scenario file nor a built-in scenario (" + list + ")";
      },
      "FILE or " +
          [] {
            std::string list;
            for (const std::string& n : engine::BuiltinScenarioNames())
              list += (list.empty() ? "" : "|") + n;
            return list;
          }());
}

CLI::Validator Positive(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) {
          return "'" + text + "' is not allowed; expected " + what + " > 0";
        }
        return {};
      },
      "> 0");
}

/// The --seed value: empty for "the scenario's", else an integer in [0, 2^63 - 1].
std::optional<std::int64_t> ParseSeed(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::int64_t seed = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (error != std::errc() || end != text.data() + text.size() || seed < 0) {
    throw UsageError("--seed " + text + ": expected an integer in [0, " +
                     std::to_string(std::numeric_limits<std::int64_t>::max()) + "]");
  }
  return seed;
}

void SweepProgressLine::Update(const sweep::SweepProgress& p) {
  if (!enabled_) return;
  char to_go[32] = "?";
  if (p.to_go_s >= 0.0) std::snprintf(to_go, sizeof to_go, "%.0f s", p.to_go_s);
  std::fprintf(stderr, "%s  %d done, %d running, %d failed, %d left; %.0f s so far, about %s to go%s",
               terminal_ ? "\r" : "", p.done, p.running, p.failed, p.left, p.elapsed_s, to_go,
               terminal_ ? "   " : "\n");
}

}  // namespace uavsim::app
