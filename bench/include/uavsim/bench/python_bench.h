// `uavsim bench python`: the paper scenario stepped from Python (the `uavsim` module) against the
// same flight inside the program, `uavsim run --no-render` as the baseline run in this process;
// and the scheduling environments' epochs a second, fast against physical (docs/python.md).
#pragma once

#include <filesystem>

namespace uavsim::bench {

struct PythonBenchOptions {
  double seconds = 6000.0;  ///< simulated seconds of each flight (the paper's ten epochs)
  int repeats = 3;          ///< timed flights of each (medians are reported)
  int vec_envs = 8;         ///< environments of the SchedulingVecEnv timed
  double vec_seconds = 3.0; ///< wall time each mode of it is stepped, at least [s]
};

struct PythonBenchResult {
  double simulated_s = 0.0;
  int repeats = 0;
  double cli_s = 0.0;     ///< wall time of engine::RunToFolder, what `uavsim run --no-render` flies
  double python_s = 0.0;  ///< wall time of Simulation.run_until in Python, the interpreter's start aside
  double ratio = 0.0;     ///< python_s / cli_s
  std::filesystem::path module_dir;  ///< where the module was imported from
  int vec_envs = 0;
  double vec_fast_epochs_per_s = 0.0;      ///< SchedulingVecEnv(vec_envs, fast=True), summed
  double vec_physical_epochs_per_s = 0.0;  ///< the same, physical: the fast mode's baseline
};

/// Throws std::runtime_error when the module is not found beside the program (build/python, or an
/// installed prefix's lib/python3/dist-packages) or Python fails.
PythonBenchResult RunPythonBench(const PythonBenchOptions& options);

}  // namespace uavsim::bench
