// `uavsim scenario`: the scenario schema's reference, the paper scenario it writes, and any
// scenario resolved as a run would load it (docs/scenario-keys.md).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/scenario_schema.h"

namespace uavsim::app {
namespace {

struct ScenarioArgs {
  std::string scenario;
  std::vector<std::string> sets;
  bool keys = false;
  bool markdown = false;
  bool base = false;
};

void PrintScenario(const ScenarioArgs& a) {
  if (a.markdown && !a.keys)
    throw engine::ScenarioError("--markdown formats the reference of --keys; add --keys");
  if (a.keys) {
    std::cout << (a.markdown ? engine::ScenarioKeysMarkdown() : engine::ScenarioKeysText());
    return;
  }
  if (a.base) {
    std::cout << engine::PaperScenarioToml();
    return;
  }
  std::vector<engine::ScenarioOverride> overrides;
  for (const std::string& s : a.sets) overrides.push_back(engine::ParseOverride(s));
  std::cout << engine::LoadScenarioArgument(a.scenario, overrides).resolved_toml;
}

}  // namespace

void AddScenarioCommand(CLI::App& app) {
  auto args = std::make_shared<ScenarioArgs>();
  CLI::App* cmd = app.add_subcommand("scenario",
                                     "Print a scenario as a run resolves it, the paper scenario's "
                                     "base, or the reference of every key");
  cmd->add_option(
         "scenario", args->scenario,
         "Scenario TOML laid over the paper's, or a built-in scenario: paper (the default), city, realistic")
      ->check(ScenarioFileOrName());
  cmd->add_option("--set", args->sets,
                  "Override a scenario key, e.g. --set fleet.altitude_m=120 (repeatable)");
  CLI::Option* keys = cmd->add_flag(
      "--keys", args->keys,
      "Print every scenario key: type, unit, default (the paper's), allowed values, what it sets");
  cmd->add_flag("--markdown", args->markdown,
                "With --keys: as Markdown (docs/scenario-keys.md is this text)");
  cmd->add_flag("--base", args->base,
                "Print the paper scenario as the schema writes it, the base of every scenario "
                "(assets/scenarios/paper.toml is this text)")
      ->excludes(keys);
  cmd->callback([args] { PrintScenario(*args); });
}

}  // namespace uavsim::app
