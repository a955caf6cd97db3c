// `uavsim bench physics`: the full simulator against a raw Bullet loop on the same bodies.
#pragma once

namespace uavsim::bench {

struct PhysicsBenchResult {
  double simulated_s = 0.0;     ///< simulated time of each timed run [s]
  long steps = 0;               ///< physics steps of each timed run
  int repeats = 0;              ///< timed runs of each loop; the figures are medians
  double sim_rtf = 0.0;         ///< full simulator: simulated / wall time
  double raw_bullet_rtf = 0.0;  ///< raw Bullet loop: simulated / wall time
  double ratio = 0.0;           ///< sim_rtf / raw_bullet_rtf
};

/// Paper scenario, 10 UAVs, 240 Hz physics, 48 Hz control, no cameras, `simulated_s` of flight;
/// in the same process a raw Bullet loop steps 10 bare rigid bodies with applied forces for the
/// same number of steps. The two loops alternate `repeats` times.
PhysicsBenchResult RunPhysicsBench(double simulated_s = 600.0, int repeats = 5);

}  // namespace uavsim::bench
