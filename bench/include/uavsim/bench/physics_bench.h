// `uavsim bench physics`: a run of the simulator as `uavsim run --no-render --no-report` makes it,
// against a raw Bullet loop on the same bodies.
#pragma once

namespace uavsim::bench {

struct PhysicsBenchResult {
  double simulated_s = 0.0;     ///< simulated time of each timed run [s]
  long steps = 0;               ///< physics steps of each timed run
  int repeats = 0;              ///< timed runs of each loop; the figures are medians
  int decisions = 0;            ///< the scheduler's decisions in each run, one an epoch begun
  int charging_sessions = 0;    ///< landings on a tower's panel, all UAVs, in each run
  int contents_delivered = 0;   ///< contents uploaded to a tower, in each run
  double sim_rtf = 0.0;         ///< the run: simulated / wall time
  double raw_bullet_rtf = 0.0;  ///< raw Bullet loop: simulated / wall time
  double ratio = 0.0;           ///< sim_rtf / raw_bullet_rtf
};

/// The paper scenario (10 UAVs, 240 Hz physics, 48 Hz control, no cameras) with policy
/// `proposed`, run for `simulated_s` through engine::RunToFolder as `uavsim run --no-render
/// --no-report` runs it: decisions each epoch, charging trips, landings and charging, telemetry,
/// towers, decisions, events, contents and summary written to a temporary folder removed
/// afterwards; each wall time includes building the simulation and writing the records. In the
/// same process a raw Bullet loop steps 10 bare rigid bodies with applied forces for the same
/// number of steps. The two loops alternate `repeats` times. The default covers three epochs of
/// 600 s: three decisions and the trips, landings and charging they schedule.
PhysicsBenchResult RunPhysicsBench(double simulated_s = 1800.0, int repeats = 5);

}  // namespace uavsim::bench
