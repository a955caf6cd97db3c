#include "uavsim/bench/python_bench.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "statistics.h"
#include "temp_folder.h"
#include "uavsim/engine/python_policy.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"

namespace uavsim::bench {
namespace {

namespace fs = std::filesystem;

/// Runs `script` in Python with the module importable (engine::PythonProgram) and returns the
/// numbers it prints, one a line; `count` of them are expected.
std::vector<double> RunPython(const fs::path& module_dir, const std::string& script, const std::string& args,
                              std::size_t count) {
  const std::string command =
      "PYTHONPATH='" + module_dir.string() + "' " + engine::PythonProgram() + " -c '" + script + "' " + args;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot start " + engine::PythonProgram());
  std::vector<double> numbers;
  for (double x; numbers.size() < count && std::fscanf(pipe, "%lf", &x) == 1;) numbers.push_back(x);
  if (pclose(pipe) != 0 || numbers.size() != count) throw std::runtime_error("Python failed (" + command + ")");
  return numbers;
}

/// One flight of `seconds` in Python, timed inside the interpreter.
double PythonFlight(const fs::path& module_dir, double seconds) {
  const char* script =
      "import sys, time, uavsim\n"
      "sim = uavsim.Simulation()\n"
      "start = time.perf_counter()\n"
      "sim.run_until(float(sys.argv[1]))\n"
      "print(time.perf_counter() - start)";
  return RunPython(module_dir, script, std::to_string(seconds), 1).front();
}

/// SchedulingVecEnv(n) of the paper, fast then physical, each stepped with random actions (a
/// tower index or -1 per UAV, the masked ones dropped) for at least `seconds`: epochs a second,
/// summed over the environments.
std::pair<double, double> VecEnvEpochsPerSecond(const fs::path& module_dir, int n, double seconds) {
  const char* script =
      "import sys, time, numpy as np\n"
      "from uavsim.env import SchedulingVecEnv\n"
      "n, budget = int(sys.argv[1]), float(sys.argv[2])\n"
      "for fast in (True, False):\n"
      "    vec = SchedulingVecEnv(n, fast=fast)\n"
      "    vec.reset(seed=1000)\n"
      "    rng = np.random.default_rng(1)\n"
      "    steps, start = 0, time.perf_counter()\n"
      "    while steps < 2 or time.perf_counter() - start < budget:\n"
      "        vec.step(rng.integers(-1, vec.towers, size=(n, vec.uavs)))\n"
      "        steps += 1\n"
      "    print(steps * n / (time.perf_counter() - start))";
  const std::vector<double> rates = RunPython(module_dir, script, std::to_string(n) + " " + std::to_string(seconds), 2);
  return {rates[0], rates[1]};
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
  r.vec_envs = options.vec_envs;
  std::tie(r.vec_fast_epochs_per_s, r.vec_physical_epochs_per_s) =
      VecEnvEpochsPerSecond(r.module_dir, options.vec_envs, options.vec_seconds);
  return r;
}

}  // namespace uavsim::bench
