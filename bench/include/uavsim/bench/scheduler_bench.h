// `uavsim bench scheduler`: latency of the scheduler's solvers on seeded random paper-like states,
// with brute-force enumeration as the baseline in the same process, and the large-fleet gap.
#pragma once

#include <string>

namespace uavsim::bench {

/// Each latency is taken per instance, `warmup_calls` calls untimed and then the median of
/// `timed_samples` timed samples (each as many calls in a row as last 1 ms, at least one), and
/// reported as the median of those over the instances.
struct SchedulerBenchResult {
  int repeats = 0;             ///< instances per figure (seeds 1..repeats)
  int warmup_calls = 0;        ///< untimed calls per instance before its samples
  int timed_samples = 0;       ///< timed samples per instance
  double exact_10x5_ms = 0.0;  ///< SolveExact, 10 UAVs x 5 towers x 1 panel, normalized reward
  double exact_10x5_paper_ms = 0.0;  ///< the same states with the paper reward
  /// SolveBruteForce on the same states (63,591 matchings each), the tests' reference: Predict
  /// and Reward as the public API offers them, for every matching.
  double bruteforce_10x5_ms = 0.0;
  /// The same enumeration with per-pair energies computed once per state and the prediction
  /// updated in place (the baseline of the exact solver's speed-up); the same result, checked.
  double bruteforce_precomputed_10x5_ms = 0.0;
  double exact_20x10_ms = 0.0;     ///< SolveExact, 20 UAVs x 10 towers x 1-2 panels
  double large_1000x100_ms = 0.0;  ///< SolveLargeFleet, 1000 UAVs x 100 towers x 1-2 panels
  /// Largest relative gap (R_exact - R_large) / R_exact of SolveLargeFleet over the 20 x 10 states
  /// (the largest size where SolveExact is quick), and its mean.
  double large_gap = 0.0;
  double large_gap_mean = 0.0;
  std::string large_gap_instances;  ///< which states the gap was measured on
  double lookahead_10x5_ms = 0.0;   ///< lookahead policy, 10 x 5, 3 later waypoints known
  /// The proposed policy with the default 1 s time budget at 1000 UAVs x 100 towers x 5 panels
  /// (the city scenario's size; docs/scheduler.md section 11): its decision latency, and the
  /// median and worst relative gap it proved.
  double proposed_1000x100_ms = 0.0;
  double proposed_1000x100_gap = 0.0;
  double proposed_1000x100_gap_worst = 0.0;
};

/// Runs every figure on `repeats` seeded instances (all policies use epsilon 0.5 and, unless
/// named, the normalized reward). Throws std::logic_error if the precomputed brute force does
/// not return SolveBruteForce's matching and reward on an instance.
SchedulerBenchResult RunSchedulerBench(int repeats = 5);

}  // namespace uavsim::bench
