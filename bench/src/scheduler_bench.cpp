#include "uavsim/bench/scheduler_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/solvers.h"
#include "statistics.h"

namespace uavsim::bench {
namespace {

using Clock = std::chrono::steady_clock;
using scheduler::RewardKind;
using scheduler::State;

constexpr double kEpsilon = 0.5;

// Wall time of one call [ms].
double TimeMs(const std::function<void()>& call) {
  const auto start = Clock::now();
  call();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A random state like the paper's (DESIGN 3.1-3.4): the map grows with the towers so that their
// density stays the paper's (5 on 1250 m x 1250 m); towers anywhere on it with panels at 30.1 m,
// UAVs at 100 m with the next waypoint up to 500 m away, batteries 30-100 % of 367,697 J, buffers
// of 0-60 frames, towers holding 0-300 frames; the default power figures and efficiencies.
// `later_epochs` later waypoints (each up to 500 m from the last) and 20-40 expected frames per
// epoch are added for lookahead.
State RandomPaperLikeState(int uavs, int towers, int max_panels, int later_epochs,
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
  s.power = {128.92, 168.56};
  for (int i = 0; i < towers; ++i) {
    scheduler::TowerSnapshot t;
    t.id = i;
    t.panel_xyz = on_map(30.1);
    t.panels = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(max_panels));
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
  std::vector<double> exact_10x5, paper_10x5, brute_10x5, exact_20x10, large, gaps, lookahead;
  for (int k = 0; k < repeats; ++k) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(k);
    const State paper_size = RandomPaperLikeState(10, 5, 1, 0, seed);
    exact_10x5.push_back(
        TimeMs([&] { scheduler::SolveExact(paper_size, kEpsilon, RewardKind::kNormalized); }));
    paper_10x5.push_back(
        TimeMs([&] { scheduler::SolveExact(paper_size, kEpsilon, RewardKind::kPaper); }));
    brute_10x5.push_back(
        TimeMs([&] { scheduler::SolveBruteForce(paper_size, kEpsilon, RewardKind::kNormalized); }));

    const State medium = RandomPaperLikeState(20, 10, 2, 0, seed);
    scheduler::Decision exact;
    exact_20x10.push_back(
        TimeMs([&] { exact = scheduler::SolveExact(medium, kEpsilon, RewardKind::kNormalized); }));
    const scheduler::Decision heuristic =
        scheduler::SolveLargeFleet(medium, kEpsilon, RewardKind::kNormalized);
    gaps.push_back((exact.reward - heuristic.reward) / exact.reward);

    const State fleet = RandomPaperLikeState(1000, 100, 2, 0, seed);
    large.push_back(
        TimeMs([&] { scheduler::SolveLargeFleet(fleet, kEpsilon, RewardKind::kNormalized); }));

    const State planned = RandomPaperLikeState(10, 5, 1, 3, seed);
    const auto policy = scheduler::MakePolicy("lookahead", kEpsilon, RewardKind::kNormalized, seed);
    lookahead.push_back(TimeMs([&] { policy->Decide(planned); }));
  }
  r.exact_10x5_ms = Median(exact_10x5);
  r.exact_10x5_paper_ms = Median(paper_10x5);
  r.bruteforce_10x5_ms = Median(brute_10x5);
  r.exact_20x10_ms = Median(exact_20x10);
  r.large_1000x100_ms = Median(large);
  r.large_gap = *std::max_element(gaps.begin(), gaps.end());
  double gap_sum = 0.0;
  for (double g : gaps) gap_sum += g;
  r.large_gap_mean = gap_sum / static_cast<double>(gaps.size());
  r.large_gap_instances = "the exact_20x10 states (20 UAVs x 10 towers x 1-2 panels)";
  r.lookahead_10x5_ms = Median(lookahead);
  return r;
}

}  // namespace uavsim::bench
