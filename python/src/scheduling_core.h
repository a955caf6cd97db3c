// The scheduling environment's engine (docs/python.md, "SchedulingEnv"): one episode of a
// scenario, an epoch a step, the action a tower index per UAV. Physical, the epoch is flown by the
// simulator and the reward is what it realised; fast, the epoch is the scheduler's own prediction
// (scheduler::Predict and AdvanceEpoch), for training. Plain C++: the module wraps it in numpy.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::python {

/// What one step did.
struct EpochOutcome {
  double reward = 0.0;  ///< the one-step reward realised (fast: predicted) over the epoch
  double r_data = 0.0;
  double r_power = 0.0;
  std::vector<scheduler::Assignment> matching;  ///< what the action came to, after masking
  std::vector<int> dropped;  ///< UAV indices whose choice was masked out: they stayed on course
};

class ScriptedPolicy;

class SchedulingCore {
 public:
  /// `load(seed)` gives the scenario flown with that seed.
  using ScenarioLoader = std::function<engine::Scenario(std::int64_t seed)>;

  SchedulingCore(ScenarioLoader load, bool fast, double epsilon, scheduler::RewardKind reward);
  ~SchedulingCore();
  SchedulingCore(const SchedulingCore&) = delete;
  SchedulingCore& operator=(const SchedulingCore&) = delete;

  /// Starts an episode of the scenario with `seed`: the state of its first decision.
  void Reset(std::int64_t seed);
  /// Decides the epoch under way with `action` (a tower index per UAV, -1 to stay) and flies it.
  /// A choice that is out of range, infeasible (mask false) or beyond its tower's panels (UAVs
  /// served in index order) is dropped: that UAV stays on course. Requires !terminated().
  EpochOutcome Step(const std::vector<int>& action);

  /// The state of the decision due now; after the last epoch, the state the episode ended in.
  const scheduler::State& state() const { return state_; }
  int epoch() const { return epoch_; }
  int epochs() const { return epochs_; }
  /// Every epoch flown, or no UAV alive.
  bool terminated() const;
  bool fast() const { return fast_; }
  /// The feasibility of UAV index j at tower index i now (scheduler::Feasible).
  bool Feasible(int j, int i) const;

 private:
  std::vector<scheduler::Assignment> Masked(const std::vector<int>& action,
                                            std::vector<int>& dropped) const;

  ScenarioLoader load_;
  bool fast_;
  double epsilon_;
  scheduler::RewardKind reward_;
  std::unique_ptr<engine::Simulation> sim_;  ///< physical only
  ScriptedPolicy* scripted_ = nullptr;       ///< sim_'s policy
  double epoch_s_ = 0.0;
  scheduler::State state_;
  int epoch_ = 0;
  int epochs_ = 0;
};

/// Steps every core with its action, on up to `threads` threads for physical cores (fast ones are
/// too quick to share out): what SchedulingVecEnv does with the GIL released.
std::vector<EpochOutcome> StepAll(const std::vector<SchedulingCore*>& cores,
                                  const std::vector<std::vector<int>>& actions, int threads);

}  // namespace uavsim::python
