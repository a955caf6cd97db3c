#include "uavsim/bench/scheduler_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "statistics.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::bench {
namespace {

using Clock = std::chrono::steady_clock;
using scheduler::RewardKind;
using scheduler::State;

constexpr double kEpsilon = 0.5;
constexpr int kWarmupCalls = 2;
constexpr int kTimedSamples = 7;
constexpr double kMinSampleMs = 1.0;

// Wall time [ms] of `calls` calls in a row.
double TimeMs(const std::function<void()>& call, int calls) {
  const auto start = Clock::now();
  for (int i = 0; i < calls; ++i) call();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The latency of `call` on one instance [ms]: kWarmupCalls calls untimed (first-use allocations,
// caches and branch predictors warmed on this instance), then the median of kTimedSamples
// samples, each the mean of as many calls in a row as last kMinSampleMs (one call for the slow
// solvers; for the 0.05 ms exact search some 20, so the clock's own cost does not count).
double PerCallMs(const std::function<void()>& call) {
  double warm_ms = 0.0;
  for (int i = 0; i < kWarmupCalls; ++i) warm_ms = TimeMs(call, 1);
  const int calls =
      std::max(1, static_cast<int>(std::ceil(kMinSampleMs / std::max(warm_ms, 1e-6))));
  std::vector<double> samples;
  for (int k = 0; k < kTimedSamples; ++k) samples.push_back(TimeMs(call, calls) / calls);
  return Median(samples);
}

// SolveBruteForce without its per-matching overhead: the baseline to measure SolveExact's speed-up
// against. SolveBruteForce is the tests' reference: each of the 63,591 matchings of a 10 x 5
// state is handed to it through a std::function, and it calls Predict, which rebuilds the id
// index, re-checks every pair's feasibility and allocates the prediction, and Reward. This
// enumerates the same matchings in the same order (ForEachFeasibleMatching's: UAV ids in turn,
// not scheduled first, then the towers by id) but computes the feasible pairs and E'_j / E_j of
// every UAV idle and at every tower once per state, updates the prediction in place as the search
// descends, and sums each matching's reward in the order Reward sums it, so it returns what
// SolveBruteForce returns, bit for bit (RunSchedulerBench checks it on every instance).
class PrecomputedBruteForce {
 public:
  PrecomputedBruteForce(const State& state, double epsilon, RewardKind kind)
      : state_(state), epsilon_(epsilon), kind_(kind) {
    scheduler::ValidateState(state);  // as every solver does; ids are then 0..n-1 each once
    const int m = static_cast<int>(state.uavs.size()), n = static_cast<int>(state.towers.size());
    uav_of_id_.resize(m);
    tower_of_id_.resize(n);
    for (int j = 0; j < m; ++j) uav_of_id_[state.uavs[j].id] = j;
    for (int i = 0; i < n; ++i) tower_of_id_[state.towers[i].id] = i;
    pair_soc_.assign(static_cast<std::size_t>(m) * n, kInfeasible);
    for (int j = 0; j < m; ++j) {
      const scheduler::UavSnapshot& u = state.uavs[j];
      soc_.push_back(scheduler::UnscheduledEnergy(state, j) / u.capacity_j);
      buffers_.push_back(u.alive ? u.buffer_frames : 0.0);
      for (int i = 0; i < n; ++i) {
        if (scheduler::Feasible(state, j, i))
          pair_soc_[static_cast<std::size_t>(j) * n + i] =
              scheduler::ScheduledEnergy(state, j, i) / u.capacity_j;
      }
    }
    for (const scheduler::TowerSnapshot& t : state.towers) {
      tower_frames_.push_back(t.data_frames);
      free_panels_.push_back(t.panels);
    }
  }

  scheduler::Decision Solve() {
    Branch(0);
    return best_;
  }

 private:
  static constexpr double kInfeasible = std::numeric_limits<double>::quiet_NaN();

  void Branch(int uav_id) {
    if (uav_id == static_cast<int>(uav_of_id_.size())) {
      Visit();
      return;
    }
    Branch(uav_id + 1);
    const int j = uav_of_id_[uav_id];
    const int n = static_cast<int>(tower_of_id_.size());
    const double idle_soc = soc_[j], buffer = buffers_[j];
    for (int tower_id = 0; tower_id < n; ++tower_id) {
      const int i = tower_of_id_[tower_id];
      const double pair_soc = pair_soc_[static_cast<std::size_t>(j) * n + i];
      if (free_panels_[i] == 0 || std::isnan(pair_soc)) continue;
      const double frames = tower_frames_[i];
      --free_panels_[i];
      soc_[j] = pair_soc;
      buffers_[j] = 0.0;
      tower_frames_[i] = frames + state_.uavs[j].buffer_frames;
      matching_.push_back({uav_id, tower_id});
      Branch(uav_id + 1);
      matching_.pop_back();
      tower_frames_[i] = frames;  // restored, not subtracted: no rounding left behind
      buffers_[j] = buffer;
      soc_[j] = idle_soc;
      ++free_panels_[i];
    }
  }

  // Reward(state, Predict(state, matching_), epsilon, kind), the sums in Reward's order.
  void Visit() {
    double total_frames = 0.0;
    for (double d : tower_frames_) total_frames += d;
    for (double b : buffers_) total_frames += b;
    double soc_sum = 0.0;
    for (double soc : soc_) soc_sum += soc;
    const double r_data = scheduler::DataReward(kind_, tower_frames_, total_frames);
    const double r_power =
        kind_ == RewardKind::kNormalized ? soc_sum / static_cast<double>(soc_.size()) : soc_sum;
    const double reward = epsilon_ * r_data + (1.0 - epsilon_) * r_power;
    // Strictly better only, as SolveBruteForce: the first of equal matchings stays.
    if (found_ && !(reward > best_.reward)) return;
    found_ = true;
    best_.matching = matching_;
    best_.reward = reward;
    best_.r_data = r_data;
    best_.r_power = r_power;
  }

  const State& state_;
  double epsilon_;
  RewardKind kind_;
  std::vector<int> uav_of_id_, tower_of_id_, free_panels_;
  std::vector<double> pair_soc_;      ///< E'_j / E_j scheduled, [j * towers + i]; NaN: infeasible
  std::vector<double> soc_;           ///< E'_j / E_j of the matching so far, by UAV index
  std::vector<double> buffers_;       ///< b'_j of the matching so far
  std::vector<double> tower_frames_;  ///< d'_i of the matching so far
  std::vector<scheduler::Assignment> matching_;
  scheduler::Decision best_;
  bool found_ = false;
};

// A random state like the paper's (docs/model.md sections 2, 5 and 6; docs/scheduler.md section
// 1): the map grows with the towers so that their density stays the paper's (5 on 1250 m x
// 1250 m); towers anywhere on it with min_panels-max_panels panels at 30.1 m, UAVs at 100 m with
// the next waypoint up to 500 m away, batteries 30-100 % of 367,697 J, buffers of 0-60 frames,
// towers holding 0-300 frames; the default power figures and efficiencies.
// `later_epochs` later waypoints (each up to 500 m from the last) and 20-40 expected frames per
// epoch are added for lookahead.
State RandomPaperLikeState(int uavs, int towers, int min_panels, int max_panels, int later_epochs,
                           std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double side_m = 1250.0 * std::sqrt(towers / 5.0);
  const auto on_map = [&](double z) {
    return Eigen::Vector3d(side_m * unit(rng), side_m * unit(rng), z);
  };
  const auto step_from = [&](const Eigen::Vector3d& from) {
    Eigen::Vector3d to =
        from + Eigen::Vector3d(1000.0 * unit(rng) - 500.0, 1000.0 * unit(rng) - 500.0, 0.0);
    to.x() = std::clamp(to.x(), 0.0, side_m);
    to.y() = std::clamp(to.y(), 0.0, side_m);
    return to;
  };
  State s;
  s.epoch_s = 600.0;
  s.cruise_speed_mps = 20.0;
  s.reserve_fraction = 0.05;
  s.power.hover_w = 128.92;
  s.power.cruise_w = 168.56;
  for (int i = 0; i < towers; ++i) {
    scheduler::TowerSnapshot t;
    t.id = i;
    t.panel_xyz = on_map(30.1);
    t.panels = min_panels +
               static_cast<int>(rng() % static_cast<std::uint64_t>(max_panels - min_panels + 1));
    t.data_frames = std::floor(300.0 * unit(rng));
    t.tx_power_w = 150.0;
    t.eta_t = 0.9;
    s.towers.push_back(t);
  }
  constexpr double kCapacityJ = 367'697.0;
  for (int j = 0; j < uavs; ++j) {
    scheduler::UavSnapshot u;
    u.id = j;
    u.xyz = on_map(100.0);
    u.next_waypoint_xyz = step_from(u.xyz);
    u.capacity_j = kCapacityJ;
    u.energy_j = kCapacityJ * (0.3 + 0.7 * unit(rng));
    u.eta_u = 0.9;
    u.buffer_frames = std::floor(61.0 * unit(rng));
    Eigen::Vector3d last = u.next_waypoint_xyz;
    for (int k = 0; k < later_epochs; ++k) {
      last = step_from(last);
      u.later_waypoints_xyz.push_back(last);
    }
    if (later_epochs > 0) {
      for (int k = 0; k <= later_epochs; ++k) {
        u.expected_frames_per_epoch.push_back(std::floor(20.0 + 21.0 * unit(rng)));
      }
    }
    s.uavs.push_back(u);
  }
  return s;
}

}  // namespace

SchedulerBenchResult RunSchedulerBench(int repeats) {
  if (repeats < 1) throw std::invalid_argument("scheduler bench: repeats must be >= 1");
  SchedulerBenchResult r;
  r.repeats = repeats;
  r.warmup_calls = kWarmupCalls;
  r.timed_samples = kTimedSamples;
  std::vector<double> exact_10x5, paper_10x5, brute_10x5, precomputed_10x5, exact_20x10, large,
      gaps, lookahead, budgeted, budgeted_gaps;
  for (int k = 0; k < repeats; ++k) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(k);
    const State paper_size = RandomPaperLikeState(10, 5, 1, 1, 0, seed);
    exact_10x5.push_back(
        PerCallMs([&] { scheduler::SolveExact(paper_size, kEpsilon, RewardKind::kNormalized); }));
    paper_10x5.push_back(
        PerCallMs([&] { scheduler::SolveExact(paper_size, kEpsilon, RewardKind::kPaper); }));
    scheduler::Decision brute, precomputed;
    brute_10x5.push_back(PerCallMs([&] {
      brute = scheduler::SolveBruteForce(paper_size, kEpsilon, RewardKind::kNormalized);
    }));
    precomputed_10x5.push_back(PerCallMs([&] {
      precomputed = PrecomputedBruteForce(paper_size, kEpsilon, RewardKind::kNormalized).Solve();
    }));
    if (precomputed.matching != brute.matching || precomputed.reward != brute.reward) {
      throw std::logic_error(
          "scheduler bench: the precomputed brute force disagrees with SolveBruteForce on seed " +
          std::to_string(seed));
    }

    const State medium = RandomPaperLikeState(20, 10, 1, 2, 0, seed);
    scheduler::Decision exact;
    exact_20x10.push_back(PerCallMs(
        [&] { exact = scheduler::SolveExact(medium, kEpsilon, RewardKind::kNormalized); }));
    const scheduler::Decision heuristic =
        scheduler::SolveLargeFleet(medium, kEpsilon, RewardKind::kNormalized);
    gaps.push_back((exact.reward - heuristic.reward) / exact.reward);

    const State fleet = RandomPaperLikeState(1000, 100, 1, 2, 0, seed);
    large.push_back(
        PerCallMs([&] { scheduler::SolveLargeFleet(fleet, kEpsilon, RewardKind::kNormalized); }));

    const State planned = RandomPaperLikeState(10, 5, 1, 1, 3, seed);
    const auto policy = scheduler::MakePolicy("lookahead", kEpsilon, RewardKind::kNormalized, seed);
    lookahead.push_back(PerCallMs([&] { policy->Decide(planned); }));

    const State city = RandomPaperLikeState(1000, 100, 5, 5, 0, seed);
    const auto proposed = scheduler::MakePolicy("proposed", kEpsilon, RewardKind::kNormalized, seed,
                                                scheduler::kPolicyDefaultTimeBudgetS);
    scheduler::Decision anytime;
    budgeted.push_back(PerCallMs([&] { anytime = proposed->Decide(city); }));
    budgeted_gaps.push_back(anytime.gap);
  }
  r.exact_10x5_ms = Median(exact_10x5);
  r.exact_10x5_paper_ms = Median(paper_10x5);
  r.bruteforce_10x5_ms = Median(brute_10x5);
  r.bruteforce_precomputed_10x5_ms = Median(precomputed_10x5);
  r.exact_20x10_ms = Median(exact_20x10);
  r.large_1000x100_ms = Median(large);
  r.large_gap = *std::max_element(gaps.begin(), gaps.end());
  double gap_sum = 0.0;
  for (double g : gaps) gap_sum += g;
  r.large_gap_mean = gap_sum / static_cast<double>(gaps.size());
  r.large_gap_instances = "the exact_20x10 states (20 UAVs x 10 towers x 1-2 panels)";
  r.lookahead_10x5_ms = Median(lookahead);
  r.proposed_1000x100_ms = Median(budgeted);
  r.proposed_1000x100_gap = Median(budgeted_gaps);
  r.proposed_1000x100_gap_worst = *std::max_element(budgeted_gaps.begin(), budgeted_gaps.end());
  return r;
}

}  // namespace uavsim::bench
