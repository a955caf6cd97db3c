// The subcommands of the uavsim program, one file each (app/<name>_command.cpp). Each
// registers its options on the application and runs from CLI11's callback once they are parsed;
// main.cpp's table lists them in the order `uavsim --help` shows them.
#pragma once

#include <CLI/CLI.hpp>

namespace uavsim::app {

void AddRunCommand(CLI::App& app);
void AddScenarioCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddPowerCommand(CLI::App& app);
void AddScheduleCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddTrainCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddPoliciesCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);

}  // namespace uavsim::app
