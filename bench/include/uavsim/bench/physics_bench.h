// `uavsim bench physics`: a run of the simulator as `uavsim run --no-render --no-report` makes it,
// against a raw Bullet loop on the same number of bodies.
#pragma once

namespace uavsim::bench {

struct PhysicsBenchResult {
  int uavs = 0;                 ///< M, the bodies of both loops
  int towers = 0;               ///< towers of the scenario flown
  int panels = 0;               ///< charging panels, all towers
  double map_size_m = 0.0;      ///< side of the square map [m]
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

/// The fleet size whose scenario is the paper's own.
constexpr int kPaperBenchUavs = 10;

/// Simulated seconds of each timed run when none are given: for the paper's 10 UAVs three epochs
/// of 600 s (three decisions and the trips, landings and charging they schedule); for any other
/// fleet 620 s, the decisions at 0 s and 600 s and the first 20 s of the flights the second one
/// starts, which keeps a 1,000-UAV bench to about five minutes.
double DefaultPhysicsBenchSeconds(int uavs);
/// Timed runs of each loop when none are given: 5 for the paper's fleet, 3 for any other.
int DefaultPhysicsBenchRepeats(int uavs);

/// M UAVs flown with policy `proposed`, 240 Hz physics and 48 Hz control, no cameras. For M = 10
/// the paper scenario itself; otherwise a generated city-like one: random trajectories, max(1,
/// M / 10) towers on a grid with 5 panels each (the paper's one panel for two UAVs), a map of side
/// 1,250 m sqrt(M / 10) with regions of about 125 m (the paper's density of UAVs and towers), the
/// default bounded altitude layers. Each run goes through engine::RunToFolder as `uavsim run
/// --no-render --no-report` runs it: decisions each epoch, charging trips, landings and charging,
/// telemetry, towers, decisions, events, contents and summary written to a temporary folder
/// removed afterwards; each wall time includes building the simulation and writing the records.
/// In the same process a raw Bullet loop steps M bare rigid bodies with applied forces for the
/// same number of steps. The two loops alternate `repeats` times. `realistic`: the same with the
/// realistic preset's energy models laid over it (assets/scenarios/realistic.toml: the ECM
/// battery, CC-CV, the drivetrain, thrust-coupled power, uploads, wind with turbulence and gusts).
PhysicsBenchResult RunPhysicsBench(int uavs, double simulated_s, int repeats, bool realistic = false);

}  // namespace uavsim::bench
