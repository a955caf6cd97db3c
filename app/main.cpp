// uavsim: the command-line program. Thin by design: each subcommand (commands.h) parses,
// validates, calls the library and reports. Bad input exits with status 2 and a message that says
// what was wrong and what is allowed.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "uavsim/engine/data_dir.h"
#include "uavsim/engine/python_policy.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/records/run_folder.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/sweep/sweep.h"

namespace {

using AddCommand = void (*)(CLI::App&);

// Every subcommand, in the order of `uavsim --help`.
constexpr AddCommand kCommands[] = {
    uavsim::app::AddRunCommand,   uavsim::app::AddScenarioCommand, uavsim::app::AddRenderCommand,
    uavsim::app::AddPowerCommand, uavsim::app::AddScheduleCommand, uavsim::app::AddBenchCommand,
    uavsim::app::AddTrainCommand, uavsim::app::AddCompareCommand,  uavsim::app::AddPoliciesCommand,
    uavsim::app::AddExportCommand, uavsim::app::AddSweepCommand,
};

/// Input the user can fix: its message, and exit status 2. Bad input is found before anything is
/// written, so the output folders claimed are given back.
int BadInput(const std::exception& e) {
  uavsim::app::ReleaseClaims();
  std::cerr << "uavsim: " << e.what() << "\n";
  return uavsim::app::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  using uavsim::app::kBadInput;
  uavsim::sweep::FollowParentSweep();
  CLI::App app{
      "uavsim: physics-backed simulator of infrastructure-assisted multi-UAV surveillance "
      "networks"};
  app.require_subcommand(1);
  // The version, and the data (assets, report script) this program uses: an installed program's
  // own share/uavsim, or the source tree it was built from.
  app.set_version_flag("--version", std::string("uavsim " UAVSIM_VERSION "\ndata: ") + uavsim::engine::DataDir().string(),
                       "The version and where the data is (assets, the report script)");
  app.set_help_all_flag("--help-all", "Help for every command");
  for (const AddCommand add : kCommands) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (const uavsim::engine::ScenarioError& e) {
    return BadInput(e);
  } catch (const uavsim::records::RunFolderError& e) {
    return BadInput(e);
  } catch (const uavsim::app::UsageError& e) {
    return BadInput(e);
  } catch (const uavsim::scheduler::MatchingError& e) {
    return BadInput(e);
  } catch (const uavsim::engine::PythonPolicyError& e) {
    return BadInput(e);
  } catch (const std::exception& e) {
    std::cerr << "uavsim: error: " << e.what() << "\n";
    for (const std::string& line : uavsim::app::UnfinishedClaims()) std::cerr << "uavsim: " << line << "\n";
    return 1;
  }
  return 0;
}
