// States shared by the scheduler tests: hand-built ones, seeded random small ones, and the paper's
// scenario as the scheduler sees it at the first epoch.
#pragma once

#include <cstdint>
#include <random>

#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler::testing {

/// Epoch, speed, reserve and power of the paper scenario (docs/scheduler.md section 1): u = 600 s,
/// v = 20 m/s, f_res = 0.05, P_0 = 128.92 W, P_v = 168.56 W; no towers or UAVs yet.
State PaperConstants();

/// A tower of the paper (150 W, eta_T = 0.9) with `panels` panels at `xyz` holding `frames`.
TowerSnapshot PaperTower(int id, const Eigen::Vector3d& xyz, int panels, double frames);

/// A UAV of the paper (capacity 367,697 J, eta_U = 0.9, alive) at `xyz`, heading for `next`.
UavSnapshot PaperUav(int id, const Eigen::Vector3d& xyz, const Eigen::Vector3d& next,
                     double energy_j, double buffer_frames);

/// A random small state for checking solvers against enumeration: `max_uavs` - 3 to `max_uavs`
/// UAVs (at least 1), 1-`max_towers` towers of 1-2 panels on a 2 km map, epochs of 150-600 s (so
/// some round trips do not fit),
/// energies anywhere in [0, capacity] (so some trips break the reserve), about one UAV in seven
/// dead, buffers of 0-60 frames (some 0, some fractional), towers holding 0-300 frames.
State RandomSmallState(std::mt19937_64& rng, int max_uavs, int max_towers);

/// A random fleet like the paper's at any size (as `bench scheduler` draws them): `towers` towers
/// of `panels` panels at 30.1 m on a square map grown to keep the paper's density (5 towers per
/// 1250 m x 1250 m), holding 0-300 frames; `uavs` UAVs at 100 m anywhere on it, each heading for
/// a waypoint up to 500 m away, batteries 30-100 %, buffers of 0-60 whole frames; `later_epochs`
/// later waypoints (each up to 500 m from the last) and 20-40 expected frames per epoch.
State RandomFleetState(std::uint64_t seed, int uavs, int towers, int panels, int later_epochs = 0);

/// The paper scenario at the start of epoch 1 (docs/model.md section 2): the 10 UAVs of the
/// waypoint table of assets/scenarios/paper.toml at 100 m, each at its row-1 waypoint with row 1 as
/// its next waypoint and rows 2-10 as later waypoints, fully charged, empty storage; the 5 towers
/// of the quincunx with one panel at 30.1 m, empty. Expected frames per epoch are drawn from
/// [20, 40] with `frames_seed` (about 30 per UAV per epoch).
State PaperEpochOneState(std::uint64_t frames_seed);

}  // namespace uavsim::scheduler::testing
