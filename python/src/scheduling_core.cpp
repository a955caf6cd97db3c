#include "scheduling_core.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/prediction.h"

namespace uavsim::python {

/// The environment's policy in a physical episode: the matching the step was given.
class ScriptedPolicy : public scheduler::ExternalPolicy {
 public:
  ScriptedPolicy(double epsilon, scheduler::RewardKind reward)
      : ExternalPolicy("env", epsilon, reward) {}
  void Set(std::vector<scheduler::Assignment> matching) { next_ = std::move(matching); }

 private:
  std::vector<scheduler::Assignment> Match(const scheduler::State&, int) override { return next_; }
  std::vector<scheduler::Assignment> next_;
};

SchedulingCore::SchedulingCore(ScenarioLoader load, bool fast, double epsilon,
                               scheduler::RewardKind reward)
    : load_(std::move(load)), fast_(fast), epsilon_(epsilon), reward_(reward) {}

SchedulingCore::~SchedulingCore() = default;

void SchedulingCore::Reset(std::int64_t seed) {
  const engine::Scenario scenario = load_(seed);
  epoch_s_ = scenario.plan.epoch_s;
  epochs_ = scenario.plan.epochs();
  epoch_ = 0;
  auto policy = std::make_unique<ScriptedPolicy>(epsilon_, reward_);
  ScriptedPolicy* scripted = policy.get();
  // One thread: a vectorised environment shares its episodes over the cores instead.
  auto sim = std::make_unique<engine::Simulation>(scenario, std::move(policy), 1);
  state_ = sim->BeginDueEpoch();
  if (fast_) {
    sim_.reset();  // the first decision's state holds all a fast episode needs
    scripted_ = nullptr;
  } else {
    sim_ = std::move(sim);
    scripted_ = scripted;
  }
}

bool SchedulingCore::terminated() const {
  return epoch_ >= epochs_ || std::none_of(state_.uavs.begin(), state_.uavs.end(),
                                           [](const scheduler::UavSnapshot& u) { return u.alive; });
}

bool SchedulingCore::Feasible(int j, int i) const {
  return scheduler::Feasible(state_, j, i);
}

std::vector<scheduler::Assignment> SchedulingCore::Masked(const std::vector<int>& action,
                                                          std::vector<int>& dropped) const {
  const int towers = static_cast<int>(state_.towers.size());
  std::vector<int> free(state_.towers.size());
  for (int i = 0; i < towers; ++i) free[i] = state_.towers[i].panels;
  std::vector<scheduler::Assignment> matching;
  for (int j = 0; j < static_cast<int>(action.size()); ++j) {
    const int i = action[j];
    if (i < 0) continue;
    if (i >= towers || !Feasible(j, i) || free[i] == 0) {
      dropped.push_back(j);
      continue;
    }
    --free[i];
    matching.push_back({state_.uavs[j].id, state_.towers[i].id});
  }
  std::sort(
      matching.begin(), matching.end(),
      [](const scheduler::Assignment& a, const scheduler::Assignment& b) { return a.uav < b.uav; });
  return matching;
}

EpochOutcome SchedulingCore::Step(const std::vector<int>& action) {
  if (terminated()) throw std::logic_error("step: the episode has ended; call reset()");
  if (action.size() != state_.uavs.size()) {
    throw std::invalid_argument("action: " + std::to_string(action.size()) +
                                " entries; expected one per UAV, " +
                                std::to_string(state_.uavs.size()));
  }
  EpochOutcome out;
  out.matching = Masked(action, out.dropped);
  scheduler::RewardTerms terms;
  if (fast_) {
    const scheduler::Prediction prediction = scheduler::Predict(state_, out.matching);
    terms = scheduler::Reward(state_, prediction, epsilon_, reward_);
    state_ = scheduler::AdvanceEpoch(state_, prediction);
  } else {
    scripted_->Set(out.matching);
    sim_->RunUntil((epoch_ + 1) * epoch_s_);
    const scheduler::State end = sim_->Snapshot(epoch_);
    terms = scheduler::Reward(state_, scheduler::Realized(end), epsilon_, reward_);
    state_ = epoch_ + 1 < epochs_ ? sim_->BeginDueEpoch() : end;
  }
  ++epoch_;
  out.reward = terms.reward;
  out.r_data = terms.r_data;
  out.r_power = terms.r_power;
  return out;
}

std::vector<EpochOutcome> StepAll(const std::vector<SchedulingCore*>& cores,
                                  const std::vector<std::vector<int>>& actions, int threads) {
  std::vector<EpochOutcome> out(cores.size());
  const bool physical =
      std::any_of(cores.begin(), cores.end(), [](const SchedulingCore* c) { return !c->fast(); });
  const int workers = physical ? std::clamp(threads, 1, static_cast<int>(cores.size())) : 1;
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (std::size_t k; (k = next++) < cores.size();) {
      try {
        out[k] = cores[k]->Step(actions[k]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < workers; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& h : helpers) h.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace uavsim::python
