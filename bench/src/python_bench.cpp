#include "uavsim/bench/python_bench.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "statistics.h"
#include "temp_folder.h"
#include "uavsim/engine/python_policy.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"

namespace uavsim::bench {
namespace {

namespace fs = std::filesystem;

/// One flight of `seconds` in Python, timed inside the interpreter (engine::PythonProgram).
double PythonFlight(const fs::path& module_dir, double seconds) {
  const std::string command = "PYTHONPATH='" + module_dir.string() +
                              "' " + engine::PythonProgram() + " -c 'import sys, time, uavsim\n"
                              "sim = uavsim.Simulation()\n"
                              "start = time.perf_counter()\n"
                              "sim.run_until(float(sys.argv[1]))\n"
                              "print(time.perf_counter() - start)' " +
                              std::to_string(seconds);
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot start " + engine::PythonProgram());
  double wall_s = -1.0;
  const int read = std::fscanf(pipe, "%lf", &wall_s);
  if (pclose(pipe) != 0 || read != 1 || !(wall_s >= 0.0)) {
    throw std::runtime_error("the Python flight failed (" + command + ")");
  }
  return wall_s;
}

}  // namespace

PythonBenchResult RunPythonBench(const PythonBenchOptions& options) {
  PythonBenchResult r;
  r.simulated_s = options.seconds;
  r.repeats = options.repeats;
  r.module_dir = engine::PythonModuleDir();
  const engine::Scenario paper = engine::LoadPaperScenario();
  const TempFolder scratch("python");
  std::vector<double> cli, python;
  // Alternating, so a change in the machine's load falls on both.
  for (int k = 0; k < options.repeats; ++k) {
    const auto start = std::chrono::steady_clock::now();
    engine::RunToFolder(paper, {scratch.path() / "run", options.seconds});
    cli.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    python.push_back(PythonFlight(r.module_dir, options.seconds));
  }
  r.cli_s = Median(cli);
  r.python_s = Median(python);
  r.ratio = r.python_s / r.cli_s;
  return r;
}

}  // namespace uavsim::bench
