// `uavsim policies`: every policy a run can fly, from the registry that --help, `uavsim compare`
// and the reports read (docs/scheduler.md section 5).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli.h"
#include "commands.h"
#include "uavsim/pipeline/compare.h"

namespace uavsim::app {

void AddPoliciesCommand(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "policies", "List every scheduling policy: name, what it does, its colour in the reports");
  cmd->add_flag("--json", *json,
                "Print one JSON array of objects with name, summary, colour and paper (what "
                "scripts/report reads)");
  cmd->callback([json] {
    if (*json) {
      std::printf("%s\n", pipeline::RunPoliciesJson().c_str());
      return;
    }
    const auto policies = pipeline::RunPolicies();
    size_t width = 0;
    for (const auto& p : policies) width = std::max(width, p.name.size());
    for (const auto& p : policies) {
      std::printf("%-*s  %s  %s%s\n", static_cast<int>(width), p.name.c_str(), p.colour.c_str(),
                  p.summary.c_str(), p.paper ? " (paper)" : "");
    }
  });
}

}  // namespace uavsim::app
