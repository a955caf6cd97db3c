// Stepping on several threads against stepping on one: ForkJoin covers every index once, and a
// fleet stepped on three threads ends in the bits one thread gives it, through charging trips,
// landings, empty batteries, falls and numerical faults (docs/model.md section 7, "Cost at scale").
#include <atomic>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "uavsim/engine/fork_join.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "support/simulation_hook.h"

namespace uavsim::engine {
namespace {

TEST(ForkJoin, EveryIndexRunsOnceInRangesOfAtMostTheGrain) {
  for (const int threads : {1, 2, 3}) {
    ForkJoin parallel(threads);
    EXPECT_EQ(parallel.threads(), threads);
    for (const int n : {0, 1, 7, 64, 1000, 100003}) {
      for (const int grain : {1, 5, 64, 200000}) {
        std::vector<std::atomic<int>> runs(n);
        std::atomic<int> too_long{0};
        parallel.For(n, grain, [&](int begin, int end) {
          if (end - begin > grain) ++too_long;
          for (int i = begin; i < end; ++i) ++runs[i];
        });
        int wrong = 0;
        for (const std::atomic<int>& r : runs) wrong += r != 1;
        EXPECT_EQ(wrong, 0) << threads << " threads, n " << n << ", grain " << grain;
        // One thread takes [0, n) at once; 100003 indices in ranges of 1 would need more ranges
        // than a loop counts, so they grow.
        if (threads > 1 && static_cast<long>(n) <= 0xffffL * grain) {
          EXPECT_EQ(too_long, 0) << n << " " << grain;
        }
      }
    }
  }
}

TEST(ForkJoin, SharingWherePaysStillRunsEveryIndexOnce) {
  // Enough loops for windows timed shared, timed alone and kept, whichever way they go.
  ForkJoin parallel(3, ForkJoin::Sharing::kWherePays);
  const int n = 300;
  std::vector<int> runs(n, 0);
  for (int loop = 0; loop < 8000; ++loop) {
    parallel.For(n, 8, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) ++runs[i];
    });
  }
  int wrong = 0;
  for (const int r : runs) wrong += r != 8000;
  EXPECT_EQ(wrong, 0);
}

TEST(ForkJoin, EachLoopSeesEveryWriteOfTheLoopBefore) {
  // Each loop reads a neighbour's value from the last one: a loop overlapping the one before it
  // would read a stale value somewhere.
  ForkJoin parallel(3);
  const int n = 5000;
  std::vector<long> now(n, 0);
  std::vector<long> next(n, 0);
  for (int loop = 0; loop < 300; ++loop) {
    parallel.For(n, 16, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) next[i] = now[(i + 997) % n] + 1;
    });
    now.swap(next);
  }
  int wrong = 0;
  for (const long v : now) wrong += v != 300;
  EXPECT_EQ(wrong, 0);
}

void ExpectSameUav(const UavState& a, const UavState& b) {
  SCOPED_TRACE("UAV " + std::to_string(a.id));
  EXPECT_EQ(a.body.p_W, b.body.p_W);
  EXPECT_EQ(a.body.v_W, b.body.v_W);
  EXPECT_EQ(a.body.q_WB.coeffs(), b.body.q_WB.coeffs());
  EXPECT_EQ(a.body.w_B, b.body.w_B);
  EXPECT_EQ(a.battery.energy_j, b.battery.energy_j);
  EXPECT_EQ(a.control.velocity_error_integral, b.control.velocity_error_integral);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.trip.phase, b.trip.phase);
  EXPECT_EQ(a.trip.tower, b.trip.tower);
  EXPECT_EQ(a.trip.panel, b.trip.panel);
  EXPECT_EQ(a.trip.depart_s, b.trip.depart_s);
  EXPECT_EQ(a.power_w, b.power_w);
  EXPECT_EQ(a.thrust_n, b.thrust_n);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.death_time_s, b.death_time_s);
  EXPECT_EQ(a.death_cause, b.death_cause);
  EXPECT_EQ(a.struck, b.struck);
  EXPECT_EQ(a.impact_speed_mps, b.impact_speed_mps);
  EXPECT_EQ(a.charged_j, b.charged_j);
  EXPECT_EQ(a.charging_sessions, b.charging_sessions);
  EXPECT_EQ(a.region, b.region);
  EXPECT_EQ(a.last_content_s, b.last_content_s);
  EXPECT_EQ(a.buffer, b.buffer);
}

/// Everything a run records, from a simulation on one thread and one on three.
void ExpectSame(const Simulation& one, const Simulation& three) {
  ASSERT_EQ(one.uavs().size(), three.uavs().size());
  for (size_t j = 0; j < one.uavs().size(); ++j) ExpectSameUav(one.uavs()[j], three.uavs()[j]);
  ASSERT_EQ(one.contents().size(), three.contents().size());
  for (size_t c = 0; c < one.contents().size(); ++c) {
    const world::Content& a = one.contents()[c];
    const world::Content& b = three.contents()[c];
    EXPECT_EQ(a.uav, b.uav) << c;
    EXPECT_EQ(a.region, b.region) << c;
    EXPECT_EQ(a.t_s, b.t_s) << c;
    EXPECT_EQ(a.p_W, b.p_W) << c;
    EXPECT_EQ(a.tower, b.tower) << c;
    EXPECT_EQ(a.delivered_t_s, b.delivered_t_s) << c;
  }
  ASSERT_EQ(one.towers().size(), three.towers().size());
  for (size_t i = 0; i < one.towers().size(); ++i) {
    EXPECT_EQ(one.towers()[i].frames, three.towers()[i].frames) << i;
    EXPECT_EQ(one.towers()[i].panel_uav, three.towers()[i].panel_uav) << i;
  }
  ASSERT_EQ(one.numerical_faults().size(), three.numerical_faults().size());
  for (size_t f = 0; f < one.numerical_faults().size(); ++f) {
    EXPECT_EQ(one.numerical_faults()[f].uav, three.numerical_faults()[f].uav) << f;
    EXPECT_EQ(one.numerical_faults()[f].t_s, three.numerical_faults()[f].t_s) << f;
    EXPECT_EQ(one.numerical_faults()[f].what, three.numerical_faults()[f].what) << f;
  }
  ASSERT_EQ(one.uav_collisions().size(), three.uav_collisions().size());
  ASSERT_EQ(one.decisions().size(), three.decisions().size());
  for (size_t k = 0; k < one.decisions().size(); ++k) {
    EXPECT_EQ(one.decisions()[k].decision.matching, three.decisions()[k].decision.matching) << k;
  }
}

/// `s` stepped to `t_s` on one thread and on three, compared; returns the three-thread one.
std::unique_ptr<Simulation> ExpectSameOnThreeThreads(const Scenario& s, double t_s) {
  Simulation one(s, 1);
  auto three = std::make_unique<Simulation>(s, 3);
  one.RunUntil(t_s);
  three->RunUntil(t_s);
  ExpectSame(one, *three);
  return three;
}

/// 128 UAVs over 2 km with 16 towers of 4 panels, 3 % of a charge and no reserve required of a
/// trip: most of the 64 sent to a panel land and charge; the batteries of the others are empty
/// within 80 s, and they fall and die.
Scenario TripsAndFalls() {
  return LoadPaperScenario({{"fleet.uavs", "128"},
                            {"fleet.trajectory", "random"},
                            {"fleet.epoch_s", "40"},
                            {"towers.layout", "grid"},
                            {"towers.count", "16"},
                            {"towers.panels", "4"},
                            {"map.size_m", "2000"},
                            {"map.regions_per_side", "16"},
                            {"fleet.initial_soc", "0.03"},
                            {"charging.reserve_fraction", "0"},
                            {"scheduler.policy", "nearest"}});
}

TEST(ParallelStep, ChargingTripsLandingsAndFallsMatchOneThread) {
  const std::unique_ptr<Simulation> sim = ExpectSameOnThreeThreads(TripsAndFalls(), 85.0);
  // The paths the comparison went through.
  int landed = 0;
  int fell = 0;
  for (const UavState& u : sim->uavs()) {
    landed += u.charging_sessions > 0;
    fell += u.mode == FlightMode::kDead;
  }
  EXPECT_GT(landed, 0);
  EXPECT_GT(fell, 0);
  EXPECT_FALSE(sim->contents().empty());
}

TEST(ParallelStep, UnstableLoopsAndNumericalFaultsMatchOneThread) {
  // 100 UAVs under the diverging gains of Deaths.ADivergingLoopIsUnstableControlBeforeItCrashes
  // (flown from the struct: loading refuses them), and a non-finite state injected into one.
  Scenario s = LoadPaperScenario({{"fleet.uavs", "100"},
                                  {"fleet.trajectory", "random"},
                                  {"scheduler.policy", "none"},
                                  {"fleet.epoch_s", "2"}});
  s.controller.rate_gain = 1000.0;
  s.controller.attitude_gain = 500.0;
  Simulation one(s, 1);
  Simulation three(s, 3);
  for (Simulation* sim : {&one, &three}) {
    sim->RunUntil(1.0);
    SimulationTestHook::SpoilNextStep(*sim, 7);
    sim->RunUntil(10.0);
  }
  ExpectSame(one, three);
  EXPECT_GT(three.deaths(DeathCause::kUnstableControl), 0);
  EXPECT_EQ(three.numerical_faults().size(), 1u);
}

}  // namespace
}  // namespace uavsim::engine
