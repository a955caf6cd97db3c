// A test's hand inside a running simulation: faults no scenario key can cause, injected where a
// real one would appear (docs/testing.md, "Injected faults").
#pragma once

#include <Eigen/Core>
#include <limits>

#include "uavsim/engine/physics_world.h"
#include "uavsim/engine/simulation.h"

namespace uavsim::engine {

class SimulationTestHook {
 public:
  /// Adds `force_W` to what acts on UAV `uav`'s body in the next physics step only.
  static void Push(Simulation& sim, int uav, const Eigen::Vector3d& force_W) {
    vehicles::Wrench wrench;
    wrench.force_W = force_W;
    sim.physics_->ApplyWrench(uav, wrench);
  }
  /// A NaN force on UAV `uav` in the next physics step: its state goes non-finite, as in a
  /// numerical blow-up.
  static void SpoilNextStep(Simulation& sim, int uav) {
    Push(sim, uav, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  }
};

}  // namespace uavsim::engine
