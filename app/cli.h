// What every uavsim subcommand shares: bad input reported as UsageError (exit status 2),
// scenarios loaded with the command line's overrides, option validators and the progress lines.
#pragma once

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/learning/classifier.h"
#include "uavsim/sweep/sweep.h"

namespace uavsim::app {

inline constexpr int kBadInput = 2;

/// Input the user can fix; reported as "uavsim: <message>" with exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// "a,b,c"
std::string CommaList(const std::vector<std::string>& names);

/// "a, b, c": `names` in order, the first marked "(default)", with `before` ahead of them.
std::string NameList(const std::string& before, const std::vector<std::string>& names);

/// The scenario `path` (a file, a built-in name, or "" for the paper's) with the `--set` texts,
/// then the options' own overrides, then the seed.
engine::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& sets,
                              std::optional<std::int64_t> seed,
                              const std::vector<engine::ScenarioOverride>& flags = {});

/// A scenario argument: a file, or a built-in scenario's name.
CLI::Validator ScenarioFileOrName();

/// A validator for a strictly positive number, with a message that says so.
CLI::Validator Positive(const std::string& what);

/// The --seed value: empty for "the scenario's", else an integer in [0, 2^63 - 1].
std::optional<std::int64_t> ParseSeed(const std::string& text);

/// What a command does when its output folder holds an INCOMPLETE marker (docs/faults.md).
enum class Restart {
  kRefuse,  ///< refuse, unless --force (run, render, train)
  kResume,  ///< go on where it stopped, unless --force starts afresh (compare, sweep)
};

/// Claims the folder `uavsim <command>` writes into, before any work: a file in the way, a folder
/// of something else, or one an earlier command left incomplete is refused with a message saying
/// what --force does (UsageError); with --force, run, compare and sweep start from an emptied
/// folder. The folder is then created if missing and marked incomplete, which proves it writable
/// (a read-only file system is refused here, before simulating). `named` is how the command line
/// names it, e.g. "--out runs/x".
void ClaimOutput(const std::filesystem::path& dir, const std::string& command, const std::string& named,
                 bool force, Restart restart, bool quiet);

/// The claimed folder's command has finished: its marker goes.
void FinishOutput(const std::filesystem::path& dir);

/// For main, when a command ended with bad input (nothing is written then): the folders it claimed
/// are given back, their markers removed and those it made removed again.
void ReleaseClaims();

/// For main, when a command failed otherwise: a line for each folder it leaves incomplete, saying
/// how to redo the work.
std::vector<std::string> UnfinishedClaims();

/// A one-line progress display, redrawn at most four times a second, on a terminal only.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled, double duration_s)
      : enabled_(enabled && isatty(STDERR_FILENO)), duration_(duration_s) {}
  void Update(const engine::Simulation& sim) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    int charging = 0;
    for (const engine::UavState& u : sim.uavs()) {
      charging += u.trip.phase != engine::TripPhase::kNone;
    }
    const double decide_ms = sim.decisions().empty() ? 0.0 : 1e3 * sim.decisions().back().wall_s;
    const std::string deaths = engine::DeathsText(sim);
    std::fprintf(stderr,
                 "\r  t = %5.0f / %.0f s  (%3.0f %%)  %4.0fx real time  %d/%zu UAVs alive%s%s%s, %d on "
                 "charging trips, "
                 "last decision %.0f ms ",
                 sim.time_s(), duration_, 100.0 * sim.time_s() / duration_, sim.time_s() / wall,
                 sim.uavs_alive(), sim.uavs().size(), deaths.empty() ? "" : " (dead: ", deaths.c_str(),
                 deaths.empty() ? "" : ")", charging, decide_ms);
    drawn_ = true;
  }
  ~ProgressLine() {
    if (drawn_) std::fprintf(stderr, "\r%160s\r", "");
  }

 private:
  bool enabled_;
  double duration_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

/// A sweep's progress (done / running / failed / left, time to go): redrawn in place on a
/// terminal, a line each time a run ends otherwise.
class SweepProgressLine {
 public:
  explicit SweepProgressLine(bool enabled) : enabled_(enabled), terminal_(enabled && isatty(STDERR_FILENO)) {}
  void Update(const sweep::SweepProgress& p);
  /// Ends the redrawn line, so that what is printed next starts on a line of its own.
  ~SweepProgressLine() {
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool terminal_;
};

/// A progress bar redrawn after every batch, on a terminal only.
class TrainingBar {
 public:
  explicit TrainingBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void Update(const std::string& what, int epoch, int epochs, std::int64_t done, std::int64_t total,
              const uavsim::learning::EpochStats& running) {
    if (!enabled_) return;
    constexpr int kCells = 24;
    const int filled = static_cast<int>(kCells * done / std::max<std::int64_t>(total, 1));
    std::fprintf(stderr, "\r  %s  epoch %2d/%d [%s%s] %4lld/%lld  loss %.3f  accuracy %5.1f %% ",
                 what.c_str(), epoch + 1, epochs, std::string(filled, '#').c_str(),
                 std::string(kCells - filled, '.').c_str(), static_cast<long long>(done),
                 static_cast<long long>(total), running.loss, 100.0 * running.accuracy);
    drawn_ = true;
  }
  /// Clears the bar, so that what is printed next starts on a clean line.
  void Clear() {
    if (drawn_) std::fprintf(stderr, "\r%100s\r", "");
    drawn_ = false;
  }
  ~TrainingBar() { Clear(); }

 private:
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace uavsim::app
