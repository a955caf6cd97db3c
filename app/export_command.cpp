// `uavsim export RUN`: a run folder's records read back through records/ (their one reader), as
// an overview or, with --json, as the document scripts/report reads (records/run_export.h).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "commands.h"
#include "uavsim/records/run_export.h"

namespace uavsim::app {
namespace {

struct ExportArgs {
  std::string run_dir;
  bool json = false;
};

/// The last value of a series, or 0 for an empty one.
double Last(const nlohmann::json& series) { return series.empty() ? 0.0 : series.back().get<double>(); }

void PrintOverview(const nlohmann::json& run) {
  const nlohmann::json& s = run.at("summary");
  const nlohmann::json& energy = run.at("fleet_energy");
  const nlohmann::json& towers = run.at("tower_frames");
  std::printf("run %s: scenario %s, policy %s, seed %s, %.0f s simulated\n",
              run.at("run").get<std::string>().c_str(), s.value("scenario", "?").c_str(),
              s.value("policy", "?").c_str(), s.contains("seed") ? s.at("seed").dump().c_str() : "?",
              s.value("sim_time_s", 0.0));
  std::printf("fleet:  %d UAVs, %zu times; energy at the end: mean %.1f kJ, lowest %.1f kJ, highest %.1f kJ\n",
              energy.at("uavs").get<int>(), energy.at("t_s").size(), Last(energy.at("mean_j")) / 1000.0,
              Last(energy.at("min_j")) / 1000.0, Last(energy.at("max_j")) / 1000.0);
  std::string frames;
  for (const nlohmann::json& tower : towers.at("frames")) {
    frames += (frames.empty() ? "" : ", ") + std::to_string(static_cast<long>(Last(tower)));
  }
  std::printf("towers: %zu, %zu times; frames at the end: %s\n", towers.at("frames").size(),
              towers.at("t_s").size(), frames.c_str());
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Read a run folder's records back: an overview, or with --json what the reports read");
  cmd->add_option("run_dir", a->run_dir, "A run folder written by `uavsim run`")->required();
  cmd->add_flag("--json", a->json,
                "Print one JSON object: the summary, the fleet's energy over time (mean, lowest, "
                "highest, battery size) and every tower's frames over time (docs/reports.md)");
  cmd->callback([a] {
    const std::string text = records::ExportRunJson(a->run_dir);
    if (a->json) {
      std::fputs(text.c_str(), stdout);
      return;
    }
    PrintOverview(nlohmann::json::parse(text));
  });
}

}  // namespace uavsim::app
