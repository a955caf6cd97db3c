#include "cli.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "uavsim/records/run_folder.h"
#include "uavsim/records/writing.h"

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

namespace {

namespace fs = std::filesystem;

/// A folder claimed by this process and not yet finished.
struct Claim {
  fs::path dir;
  bool made = false;  ///< the claim created it
};

std::vector<Claim>& Claims() {
  static std::vector<Claim> claims;
  return claims;
}

/// The file a folder of `command`'s holds: run folders their scenario.toml, compare and sweep
/// folders their sweep.toml. None for render and train, which write beside what is there.
const char* SignatureOf(const std::string& command) {
  if (command == "run") return records::kScenarioToml;
  if (command == "compare" || command == "sweep") return "sweep.toml";
  return nullptr;
}

void EmptyFolder(const fs::path& dir) {
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
}

}  // namespace

void ClaimOutput(const fs::path& dir, const std::string& command, const std::string& named, bool force,
                 Restart restart, bool quiet) {
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir, error)) {
    throw UsageError(named + ": a file is in the way; give the path of a folder (new, or one uavsim wrote)");
  }
  const bool made = !fs::exists(dir, error);
  const std::optional<std::string> by = records::IncompleteBy(dir);
  const char* signature = SignatureOf(command);
  if (by && !force) {
    if (restart == Restart::kRefuse) throw UsageError(records::IncompleteMessage(dir, *by));
    if (!quiet) {
      std::fprintf(stderr, "note: %s is incomplete (`uavsim %s` stopped there before it finished): going on where it "
                   "stopped, the finished runs kept; --force starts afresh\n", dir.c_str(), by->c_str());
    }
  } else if (by && signature == nullptr && (*by == "run" || *by == "unknown")) {
    throw UsageError(records::IncompleteMessage(dir, *by));  // a run's records half written: no --force reads them
  } else if (!made && signature != nullptr && !by && !fs::is_empty(dir, error) && !fs::exists(dir / signature, error)) {
    throw UsageError(named + " holds files that are not a " + command +
                     " folder's (no " + signature + "): give a new or empty folder, or one `uavsim " + command +
                     "` wrote");
  }
  if (force && signature != nullptr && !made) EmptyFolder(dir);
  try {
    records::MarkIncomplete(dir, command);
  } catch (const records::WriteError& e) {
    throw UsageError(named + ": " + e.what());
  }
  Claims().push_back({dir, made});
}

void FinishOutput(const fs::path& dir) {
  records::ClearIncomplete(dir);
  std::erase_if(Claims(), [&](const Claim& c) { return c.dir == dir; });
}

void ReleaseClaims() {
  for (const Claim& claim : Claims()) {
    std::error_code ignored;
    fs::remove(claim.dir / records::kIncompleteMarker, ignored);
    if (claim.made) fs::remove(claim.dir, ignored);  // only if left empty
  }
  Claims().clear();
}

std::vector<std::string> UnfinishedClaims() {
  std::vector<std::string> lines;
  for (const Claim& claim : Claims()) {
    if (const std::optional<std::string> by = records::IncompleteBy(claim.dir)) lines.push_back(records::IncompleteMessage(claim.dir, *by));
  }
  return lines;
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
