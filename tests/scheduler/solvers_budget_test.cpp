// The time budget (docs/scheduler.md section 11): the node limit it becomes, the anytime search's
// proven bound against the exact optimum, determinism, and the policies at city scale.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scheduler_fixtures.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

// A budget no search of these sizes comes near: the unlimited search, through the policies.
constexpr double kAmpleBudgetS = 1e9;

// The matching is feasible, its reward terms are Reward(Predict(matching)), and the proof fields
// agree with each other: upper_bound >= reward, gap = (upper_bound - reward) / upper_bound.
void ExpectConsistent(const State& s, const Decision& d, double epsilon, RewardKind kind) {
  ASSERT_NO_THROW(CheckMatching(s, d.matching));
  EXPECT_EQ(d.reward, Reward(s, Predict(s, d.matching), epsilon, kind).reward);
  ASSERT_FALSE(std::isnan(d.upper_bound));
  EXPECT_GE(d.upper_bound, d.reward);
  EXPECT_DOUBLE_EQ(d.gap, (d.upper_bound - d.reward) / std::abs(d.upper_bound));
}

TEST(NodeLimit, GrowsWithTheBudgetShrinksWithSizeAndSolves) {
  const State small = testing::RandomFleetState(1, 10, 5, 1);
  const State large = testing::RandomFleetState(1, 1000, 100, 5);
  EXPECT_LT(NodeLimit(small, 0.1), NodeLimit(small, 1.0));
  EXPECT_LT(NodeLimit(large, 1.0), NodeLimit(small, 1.0));
  EXPECT_LT(NodeLimit(small, 1.0, 10), NodeLimit(small, 1.0));
  // Roughly proportional to the budget once the fixed part is paid.
  EXPECT_NEAR(static_cast<double>(NodeLimit(small, 2.0)) / NodeLimit(small, 1.0), 2.0, 0.01);
  // A budget too small for the fixed part still evaluates the root.
  EXPECT_EQ(NodeLimit(large, 1e-6), 1);
  EXPECT_EQ(NodeLimit(small, 1e300), kUnlimitedNodes);
}

TEST(NodeLimit, RejectsBadBudgets) {
  const State s = testing::RandomFleetState(1, 10, 5, 1);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(NodeLimit(s, bad), std::invalid_argument) << bad;
    EXPECT_THROW(MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1, bad),
                 std::invalid_argument)
        << bad;
  }
  EXPECT_THROW(NodeLimit(s, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(SolveExact(s, 0.5, RewardKind::kNormalized, 0), std::invalid_argument);
  EXPECT_THROW(SolveTopMatchings(s, 0.5, RewardKind::kNormalized, 3, 0), std::invalid_argument);
  try {
    MakePolicy("nearest", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1, -2.0);
    FAIL() << "a negative budget was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "time budget = -2 s: must be a finite number of seconds > 0");
  }
}

// Every limit below the nodes the exact search needs stops it; the bound it proves must be at
// least the optimum and its reward at most the optimum. Returns the number of stopped searches.
int CheckStoppedSearches(const State& s, double epsilon, RewardKind kind) {
  const Decision exact = SolveExact(s, epsilon, kind);
  EXPECT_EQ(exact.solver, "exact");
  EXPECT_EQ(exact.upper_bound, exact.reward);
  EXPECT_EQ(exact.gap, 0.0);
  const double heuristic = SolveLargeFleet(s, epsilon, kind).reward;
  int stopped = 0;
  for (std::int64_t limit = 1; limit < exact.nodes; limit += 1 + limit / 2) {
    SCOPED_TRACE("limit " + std::to_string(limit));
    const Decision d = SolveExact(s, epsilon, kind, limit);
    EXPECT_EQ(d.solver, "anytime");
    EXPECT_EQ(d.nodes, limit);
    ExpectConsistent(s, d, epsilon, kind);
    EXPECT_GE(d.upper_bound, exact.reward);
    EXPECT_LE(d.reward, exact.reward);
    EXPECT_GE(d.reward, heuristic);  // the incumbent starts as the large-fleet matching
    ++stopped;
  }
  // The nodes the search needs are enough: the same decision as without a limit.
  const Decision enough = SolveExact(s, epsilon, kind, exact.nodes);
  EXPECT_EQ(enough.solver, "exact");
  EXPECT_EQ(enough.matching, exact.matching);
  EXPECT_EQ(enough.nodes, exact.nodes);
  return stopped;
}

TEST(AnytimeSearch, ItsBoundHoldsAgainstTheExactOptimum) {
  // 30 random states up to 14 UAVs x 5 towers, both rewards, epsilon cycling through 0.5, 0, 1
  // and 0.3; and two 20 x 10 fleets whose exact searches take 17,468 and 214,769 nodes.
  std::mt19937_64 rng(7);
  int stopped = 0;
  for (int k = 0; k < 30; ++k) {
    const State s = testing::RandomSmallState(rng, 14, 5);
    const double epsilon = std::vector<double>{0.5, 0.0, 1.0, 0.3}[k % 4];
    for (RewardKind kind : {RewardKind::kNormalized, RewardKind::kPaper}) {
      SCOPED_TRACE("state " + std::to_string(k) +
                   (kind == RewardKind::kPaper ? ", paper" : ", normalized"));
      stopped += CheckStoppedSearches(s, epsilon, kind);
    }
  }
  for (std::uint64_t seed : {3, 4}) {
    SCOPED_TRACE("20 x 10, seed " + std::to_string(seed));
    stopped += CheckStoppedSearches(testing::RandomFleetState(seed, 20, 10, 2), 0.5,
                                    RewardKind::kNormalized);
  }
  EXPECT_GE(stopped, 300);
  RecordProperty("stopped_searches", stopped);
}

TEST(AnytimeSearch, ThroughThePolicyASmallBudgetStopsItAndTheDefaultDoesNot) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 6; ++k) {
    const State s = testing::RandomSmallState(rng, 12, 4);
    const Decision exact = SolveExact(s, 0.5, RewardKind::kNormalized);
    const Decision full =
        MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)->Decide(s);
    EXPECT_EQ(full.solver, "exact");
    EXPECT_EQ(full.gap, 0.0);
    EXPECT_EQ(full.upper_bound, full.reward);
    EXPECT_EQ(full.matching, exact.matching);
    // The smallest budget whose limit is below what the search needs.
    double budget = 1e-3;
    while (budget > 1e-7 && NodeLimit(s, budget) >= exact.nodes) budget /= 2;
    const Decision small =
        MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1, budget)
            ->Decide(s);
    if (exact.nodes > 1) {
      EXPECT_EQ(small.solver, "anytime") << "state " << k;
      EXPECT_EQ(small.nodes, NodeLimit(s, budget));
    }
    EXPECT_GE(small.upper_bound, exact.reward);
    EXPECT_LE(small.reward, exact.reward);
  }
}

TEST(AnytimeSearch, TwoHundredByFortyIsStoppedByItsLimitAndDeterministic) {
  const State s = testing::RandomFleetState(3, 200, 40, 2);
  auto policy = MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1);
  const Decision a = policy->Decide(s);
  const Decision b =
      MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)->Decide(s);
  EXPECT_EQ(a.solver, "anytime");
  EXPECT_EQ(a.nodes, NodeLimit(s, kPolicyDefaultTimeBudgetS));
  ExpectConsistent(s, a, 0.5, RewardKind::kNormalized);
  EXPECT_GT(a.gap, 0.0);
  EXPECT_LT(a.gap, 0.05);
  EXPECT_GE(a.reward, SolveLargeFleet(s, 0.5, RewardKind::kNormalized).reward);
  EXPECT_EQ(a.matching, b.matching);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.upper_bound, b.upper_bound);
  EXPECT_EQ(a.nodes, b.nodes);
}

TEST(AnytimeSearch, TopMatchingsStoppedEarlyStillOfferTheLargeFleetMatching) {
  const State s = testing::RandomFleetState(4, 60, 10, 2);
  const std::vector<Decision> top = SolveTopMatchings(s, 0.5, RewardKind::kNormalized, 4, 50);
  ASSERT_FALSE(top.empty());
  const Decision large = SolveLargeFleet(s, 0.5, RewardKind::kNormalized);
  bool has_large = false;
  for (const Decision& d : top) {
    EXPECT_EQ(d.solver, "anytime");
    EXPECT_EQ(d.upper_bound, top.front().upper_bound);
    ExpectConsistent(s, d, 0.5, RewardKind::kNormalized);
    has_large = has_large || d.matching == large.matching;
  }
  // 50 nodes do not reach a leaf at depth 60: the heuristic's matching is all there is.
  EXPECT_TRUE(has_large);
}

TEST(Policies, AtCityScaleEveryRewardBasedOneStopsWithinItsLimit) {
  // 1000 UAVs x 100 towers x 5 panels (the city scenario's size) with the default budget: a few
  // thousand nodes. Lookahead plans with fewer matchings and stages where its searches would get
  // too few nodes each; here, with two later waypoints given, it keeps one stage.
  const State s = testing::RandomFleetState(5, 1000, 100, 5, 2);
  constexpr double kBudgetS = kPolicyDefaultTimeBudgetS;
  const std::int64_t limit = NodeLimit(s, kBudgetS);
  EXPECT_GT(limit, 1000);
  for (const std::string name : {"proposed", "comp1", "comp2", "exact", "lookahead"}) {
    SCOPED_TRACE(name);
    const Decision d = MakePolicy(name, 0.5, RewardKind::kNormalized, 1, kBudgetS)->Decide(s);
    EXPECT_EQ(d.solver, name == "lookahead" ? "lookahead" : "anytime");
    EXPECT_EQ(d.nodes, limit);
    ExpectConsistent(s, d, 0.5, RewardKind::kNormalized);
    EXPECT_GT(d.gap, 0.0);
    EXPECT_FALSE(d.matching.empty());
  }
}

TEST(Policies, ThePaperSizeDecidesAsWithoutABudget) {
  // docs/scheduler.md section 11: at 10 x 5 the searches need far fewer nodes than the default
  // budget buys, so the paper scenario's decisions do not move.
  for (std::uint64_t seed : {1, 2}) {
    State s = testing::PaperEpochOneState(seed);
    auto budgeted = MakePolicy("lookahead", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1);
    auto ample =
        MakePolicy("lookahead", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1, kAmpleBudgetS);
    for (int epoch = 0; epoch < 10; ++epoch) {
      const Decision d = budgeted->Decide(s);
      EXPECT_EQ(d.matching, ample->Decide(s).matching) << "seed " << seed << " epoch " << epoch;
      EXPECT_EQ(d.solver, "lookahead");
      for (const std::string name : {"proposed", "comp1", "comp2"}) {
        const Decision one =
            MakePolicy(name, kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)->Decide(s);
        EXPECT_EQ(one.solver, "exact") << name;
        EXPECT_EQ(one.gap, 0.0) << name;
      }
      s = AdvanceEpoch(s, Predict(s, d.matching));
    }
  }
}

TEST(Policies, ReportWhoDecided) {
  const State s = testing::RandomFleetState(6, 8, 3, 1);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"proposed", "exact"}, {"comp1", "exact"},  {"comp2", "exact"},   {"exact", "exact"},
      {"comp3", "random"},   {"nearest", "rule"}, {"threshold", "rule"}};
  for (const auto& [name, solver] : expected) {
    const Decision d = MakePolicy(name, 0.5, RewardKind::kNormalized, 1)->Decide(s);
    EXPECT_EQ(d.solver, solver) << name;
    if (solver == "exact") {
      EXPECT_EQ(d.upper_bound, d.reward) << name;
      EXPECT_EQ(d.gap, 0.0) << name;
      EXPECT_GE(d.nodes, 1) << name;
    } else {
      EXPECT_TRUE(std::isnan(d.upper_bound)) << name;
      EXPECT_TRUE(std::isnan(d.gap)) << name;
      EXPECT_EQ(d.nodes, 0) << name;
    }
  }
  const Decision large = SolveLargeFleet(s, 0.5, RewardKind::kNormalized);
  EXPECT_EQ(large.solver, "heuristic");
  EXPECT_TRUE(std::isnan(large.gap));
}

}  // namespace
}  // namespace uavsim::scheduler
