// Feasible matchings: the action constraints of docs/scheduler.md section 2 and the paper-size
// count.
#include "uavsim/scheduler/matching.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scheduler_fixtures.h"

namespace uavsim::scheduler {
namespace {

using testing::PaperConstants;
using testing::PaperTower;
using testing::PaperUav;

// Every UAV can reach every tower: `uavs` UAVs, `towers` towers of `panels` panels.
State AllFeasible(int uavs, int towers, int panels) {
  State s = PaperConstants();
  for (int i = 0; i < towers; ++i) s.towers.push_back(PaperTower(i, {100.0 * i, 0, 30}, panels, 0));
  for (int j = 0; j < uavs; ++j) {
    s.uavs.push_back(PaperUav(j, {0, 100.0 * j, 100}, {0, 0, 100}, 300'000, 10.0));
  }
  return s;
}

std::string CheckMessage(const State& s, const std::vector<Assignment>& matching) {
  try {
    CheckMatching(s, matching);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CheckMatching, PanelCapacity) {
  const State one_panel = AllFeasible(2, 1, 1);
  EXPECT_EQ(CheckMessage(one_panel, {{0, 0}, {1, 0}}),
            "matching entry {uav 1, tower 0}: the tower has only 1 panel(s)");
  EXPECT_EQ(CheckMessage(AllFeasible(2, 1, 2), {{0, 0}, {1, 0}}), "");
}

TEST(CheckMatching, OneTowerPerUav) {
  EXPECT_EQ(CheckMessage(AllFeasible(1, 2, 1), {{0, 0}, {0, 1}}),
            "matching entry {uav 0, tower 1}: the UAV is matched twice");
}

TEST(CheckMatching, UnknownIdsAndInfeasiblePairs) {
  State s = AllFeasible(2, 2, 1);
  EXPECT_EQ(CheckMessage(s, {{2, 0}}), "matching entry {uav 2, tower 0}: no UAV has this id");
  EXPECT_EQ(CheckMessage(s, {{0, -1}}), "matching entry {uav 0, tower -1}: no tower has this id");
  s.uavs[1].alive = false;
  EXPECT_NE(CheckMessage(s, {{1, 0}}).find("infeasible pair"), std::string::npos);
}

// 1 + sum_k C(N, k) M! / (M - k)! over k = 1..min(M, N) for one panel per tower.
double OnePanelCount(int uavs, int towers) {
  double total = 0.0;
  for (int k = 0; k <= std::min(uavs, towers); ++k) {
    double ways = 1.0;
    for (int m = 0; m < k; ++m) ways *= static_cast<double>(towers - m) * (uavs - m) / (m + 1);
    total += ways;  // C(N, k) k! C(M, k) = C(N, k) M! / (M - k)!
  }
  return total;
}

TEST(CountFeasibleMatchings, PaperSizeIs63591) {
  // sum_k C(5, k) 10! / (10 - k)! = 1 + 50 + 900 + 7200 + 25200 + 30240 = 63591.
  EXPECT_EQ(OnePanelCount(10, 5), 63'591.0);
  const State paper = testing::PaperEpochOneState(1);
  EXPECT_EQ(CountFeasibleMatchings(paper), 63'591.0);
  long visited = 0;
  ForEachFeasibleMatching(paper, [&](const std::vector<Assignment>&) { ++visited; });
  EXPECT_EQ(visited, 63'591);
}

TEST(CountFeasibleMatchings, TwoPanelsAndInfeasiblePairs) {
  // Two UAVs, one tower of two panels: {}, {0}, {1}, {0, 1}.
  EXPECT_EQ(CountFeasibleMatchings(AllFeasible(2, 1, 2)), 4.0);
  State s = AllFeasible(3, 2, 1);
  EXPECT_EQ(CountFeasibleMatchings(s), OnePanelCount(3, 2));  // 1 + 6 + 6 = 13
  s.uavs[2].alive = false;                                    // leaves 2 x 2: 1 + 4 + 2 = 7
  EXPECT_EQ(CountFeasibleMatchings(s), 7.0);
}

TEST(ForEachFeasibleMatching, EveryMatchingPassesCheckMatchingOnce) {
  std::mt19937_64 rng(7);
  std::size_t total = 0;
  for (int k = 0; k < 20; ++k) {
    const State s = testing::RandomSmallState(rng, 5, 3);
    std::set<std::vector<std::pair<int, int>>> seen;
    ForEachFeasibleMatching(s, [&](const std::vector<Assignment>& matching) {
      EXPECT_NO_THROW(CheckMatching(s, matching));
      std::vector<std::pair<int, int>> key;
      for (const Assignment& a : matching) key.emplace_back(a.uav, a.tower);
      EXPECT_TRUE(seen.insert(key).second);
    });
    EXPECT_EQ(static_cast<double>(seen.size()), CountFeasibleMatchings(s));
    total += seen.size();
  }
  // The states must hold more than empty matchings: 660 in all, 3 to 217 a state.
  EXPECT_GT(total, 500u);
}

}  // namespace
}  // namespace uavsim::scheduler
