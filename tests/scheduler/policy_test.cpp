// The policies: names and arguments, what each decides, comp3's randomness, and lookahead
// against proposed on a rollout of the prediction model over the paper's ten epochs.
#include "uavsim/scheduler/policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "scheduler_fixtures.h"
#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

using testing::PaperConstants;
using testing::PaperTower;
using testing::PaperUav;

std::string InvalidArgumentOf(const std::string& name, double epsilon) {
  try {
    MakePolicy(name, epsilon, RewardKind::kNormalized, 1);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MakePolicy, NamesAndArguments) {
  EXPECT_EQ(PaperPolicyNames(), (std::vector<std::string>{"proposed", "comp1", "comp2", "comp3"}));
  EXPECT_EQ(PolicyNames(), (std::vector<std::string>{"proposed", "comp1", "comp2", "comp3", "exact",
                                                     "lookahead", "nearest", "threshold"}));
  for (const std::string& name : PolicyNames()) {
    EXPECT_EQ(MakePolicy(name, 0.5, RewardKind::kNormalized, 1)->name(), name);
  }
  EXPECT_EQ(InvalidArgumentOf("greedy", kPolicyDefaultEpsilon),
            "unknown policy 'greedy'; allowed: proposed, comp1, comp2, comp3, exact, lookahead, "
            "nearest, threshold");
  EXPECT_EQ(InvalidArgumentOf("proposed", 1.5),
            "epsilon = 1.5: must be in [0, 1], or negative for the policy's default");
  EXPECT_NE(InvalidArgumentOf("comp1", std::nan("")), "");
  EXPECT_NE(InvalidArgumentOf("exact", kPolicyDefaultEpsilon).find("needs an epsilon"),
            std::string::npos);
}

TEST(PolicyRegistry, EveryPolicyHasADistinctColourAndASummary) {
  std::set<std::string> colours;
  for (const PolicyInfo& p : PolicyRegistry()) {
    EXPECT_TRUE(std::regex_match(p.colour, std::regex("#[0-9a-f]{6}"))) << p.name << ": " << p.colour;
    EXPECT_TRUE(colours.insert(p.colour).second) << p.name << " shares its colour";
    EXPECT_FALSE(p.summary.empty()) << p.name;
  }
}

// A paper-like state at a later epoch: drained batteries, stored frames, towers with data.
State MidRunState(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  State s = testing::PaperEpochOneState(seed);
  for (UavSnapshot& u : s.uavs) {
    u.energy_j = u.capacity_j * (0.2 + 0.8 * unit(rng));
    u.buffer_frames = std::floor(60 * unit(rng));
  }
  for (TowerSnapshot& t : s.towers) t.data_frames = std::floor(300 * unit(rng));
  return s;
}

TEST(ExactPolicies, AreTheExactOptimumWithTheirEpsilon) {
  const State s = MidRunState(4);
  const std::map<std::string, double> paper_epsilon = {
      {"proposed", 0.5}, {"comp1", 0.0}, {"comp2", 1.0}};
  for (const auto& [name, epsilon] : paper_epsilon) {
    const Decision d =
        MakePolicy(name, kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)->Decide(s);
    EXPECT_EQ(d.reward, SolveExact(s, epsilon, RewardKind::kNormalized).reward) << name;
  }
  // A given epsilon overrides the paper's.
  const Decision comp1 = MakePolicy("comp1", 0.3, RewardKind::kPaper, 1)->Decide(s);
  EXPECT_EQ(comp1.reward, SolveExact(s, 0.3, RewardKind::kPaper).reward);
  const Decision exact = MakePolicy("exact", 0.7, RewardKind::kNormalized, 1)->Decide(s);
  EXPECT_EQ(exact.reward, SolveExact(s, 0.7, RewardKind::kNormalized).reward);
}

TEST(Comp3, SameSeedSameSequenceOtherSeedOther) {
  const State s = MidRunState(5);
  auto a = MakePolicy("comp3", kPolicyDefaultEpsilon, RewardKind::kNormalized, 17);
  auto b = MakePolicy("comp3", kPolicyDefaultEpsilon, RewardKind::kNormalized, 17);
  auto c = MakePolicy("comp3", kPolicyDefaultEpsilon, RewardKind::kNormalized, 18);
  bool differs = false;
  for (int epoch = 0; epoch < 5; ++epoch) {
    const Decision da = a->Decide(s);
    EXPECT_EQ(da.matching, b->Decide(s).matching);
    EXPECT_NO_THROW(CheckMatching(s, da.matching));
    differs = differs || da.matching != c->Decide(s).matching;
  }
  EXPECT_TRUE(differs);
}

TEST(Comp3, DrawsEveryMatchingEquallyOften) {
  // Two UAVs, one tower with one panel: {}, {0 -> 0}, {1 -> 0}, each 1/3. 30,000 draws give each
  // 10,000 +- 81.6 (binomial standard deviation); 5 deviations, 408, would be missed by chance
  // about once in 10^6 seeds, and the seed is fixed.
  State s = PaperConstants();
  s.towers.push_back(PaperTower(0, {0, 0, 30}, 1, 0));
  for (int j = 0; j < 2; ++j) s.uavs.push_back(PaperUav(j, {0, 0, 100}, {0, 0, 100}, 300'000, 1));
  auto policy = MakePolicy("comp3", kPolicyDefaultEpsilon, RewardKind::kNormalized, 3);
  std::map<int, int> count;  // -1: none, else the UAV matched
  for (int k = 0; k < 30'000; ++k) {
    const Decision d = policy->Decide(s);
    ++count[d.matching.empty() ? -1 : d.matching.front().uav];
  }
  for (int key : {-1, 0, 1}) EXPECT_NEAR(count[key], 10'000, 408) << key;
}

// Three UAVs at states of charge 0.9, 0.2 and 0.45 next to two one-panel towers: tower 0 at the
// origin, tower 1 1 km east; UAVs 0 and 1 near tower 0, UAV 2 near tower 1.
State NearestCase() {
  State s = PaperConstants();
  s.towers.push_back(PaperTower(0, {0, 0, 30}, 1, 0));
  s.towers.push_back(PaperTower(1, {1000, 0, 30}, 1, 0));
  const double e = 367'697;
  s.uavs.push_back(PaperUav(0, {10, 0, 100}, {10, 0, 100}, 0.9 * e, 5));
  s.uavs.push_back(PaperUav(1, {20, 0, 100}, {20, 0, 100}, 0.2 * e, 5));
  s.uavs.push_back(PaperUav(2, {990, 0, 100}, {990, 0, 100}, 0.45 * e, 5));
  return s;
}

TEST(Nearest, LowestChargeFirstToTheNearestFreeTower) {
  // UAV 1 (0.2) takes tower 0, UAV 2 (0.45) tower 1, UAV 0 (0.9) finds no free panel.
  const Decision d = MakePolicy("nearest", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)
                         ->Decide(NearestCase());
  EXPECT_EQ(d.matching, (std::vector<Assignment>{{1, 0}, {2, 1}}));
}

TEST(Threshold, OnlyBelowHalfCharge) {
  State s = NearestCase();
  s.uavs[2].energy_j = 0.6 * s.uavs[2].capacity_j;
  const Decision d =
      MakePolicy("threshold", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)->Decide(s);
  EXPECT_EQ(d.matching, (std::vector<Assignment>{{1, 0}}));
}

TEST(Policies, RejectBadStates) {
  State s = NearestCase();
  s.uavs[0].capacity_j = 0;
  for (const std::string& name : PolicyNames()) {
    EXPECT_THROW(MakePolicy(name, 0.5, RewardKind::kNormalized, 1)->Decide(s), StateError) << name;
  }
}

TEST(Policies, NobodyAliveNobodyScheduled) {
  State s = testing::PaperEpochOneState(1);
  for (UavSnapshot& u : s.uavs) u.alive = false;
  for (const std::string& name : PolicyNames()) {
    const Decision d = MakePolicy(name, 0.5, RewardKind::kNormalized, 1)->Decide(s);
    EXPECT_TRUE(d.matching.empty()) << name;
    EXPECT_EQ(d.r_power, 0.0) << name;
  }
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Policies, AnswerInTheIdsTheStateGives) {
  // A fleet that numbers its UAVs 1000, 1007, ... downwards-listed and its towers 90, 80, ...: every
  // policy decides as on the same state numbered 0..n-1, and answers in the fleet's ids.
  const State plain = testing::PaperEpochOneState(4);
  State named = plain;
  const auto uav_id = [](int j) { return 1000 + 7 * j; };
  const auto tower_id = [](int i) { return 90 - 10 * i; };
  for (size_t j = 0; j < named.uavs.size(); ++j) named.uavs[j].id = uav_id(static_cast<int>(j));
  for (size_t i = 0; i < named.towers.size(); ++i) named.towers[i].id = tower_id(static_cast<int>(i));
  for (const std::string& name : PolicyNames()) {
    const Decision a = MakePolicy(name, 0.5, RewardKind::kNormalized, 1)->Decide(plain);
    const Decision b = MakePolicy(name, 0.5, RewardKind::kNormalized, 1)->Decide(named);
    std::set<std::pair<int, int>> expected, got;
    for (const Assignment& x : a.matching) expected.insert({uav_id(x.uav), tower_id(x.tower)});
    for (const Assignment& x : b.matching) got.insert({x.uav, x.tower});
    EXPECT_EQ(got, expected) << name;
    EXPECT_EQ(b.reward, a.reward) << name;
  }
  EXPECT_EQ(CountFeasibleMatchings(named), CountFeasibleMatchings(plain));
  // A matching that names an id the state lacks, or one UAV twice, is refused, naming it.
  const std::string unknown = ErrorOf([&] { CheckMatching(named, {{1001, 90}}); });
  EXPECT_NE(unknown.find("uav 1001"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("no UAV has this id"), std::string::npos) << unknown;
  EXPECT_NE(ErrorOf([&] { CheckMatching(named, {{1000, 85}}); }).find("no tower has this id"), std::string::npos);
}

TEST(Lookahead, WithoutLaterWaypointsIsTheOneStepOptimum) {
  State s = MidRunState(6);
  for (UavSnapshot& u : s.uavs) {
    u.later_waypoints_xyz.clear();
    u.expected_frames_per_epoch.clear();
  }
  const Decision d =
      MakePolicy("lookahead", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1)->Decide(s);
  EXPECT_EQ(d.reward, SolveExact(s, 0.5, RewardKind::kNormalized).reward);
}

// Time average of the one-step normalized reward (epsilon 0.5) over `epochs` epochs when `policy`
// decides every epoch and the prediction model is the world.
double RolloutAverage(Policy& policy, State s, int epochs) {
  double total = 0.0;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    const Decision d = policy.Decide(s);
    total += Reward(s, Predict(s, d.matching), 0.5, RewardKind::kNormalized).reward;
    s = AdvanceEpoch(s, Predict(s, d.matching));
  }
  return total / epochs;
}

// One one-panel tower and two UAVs, all at one point in the first epoch, so its legs are 0 m:
// u = 100 s, v = 10 m/s, P_0 = P_v = 3 W (300 J an epoch, flying or hovering), 4 W x 1 x 1 into
// the battery (400 J an epoch), capacity 1000 J, no reserve and no frames (the normalized R_data
// is 0, so R = 0.5 x the mean state of charge). UAV 0 (500 J) stays at the tower; UAV 1 (800 J)
// leaves it: 1000 m east in the second epoch (the round trip leaves 0 s to charge: it gains
// nothing) and still there in the third (the round trip does not fit).
State LeavingUavCase() {
  State s = PaperConstants();
  s.epoch_s = 100.0;
  s.cruise_speed_mps = 10.0;
  s.reserve_fraction = 0.0;
  s.power.hover_w = s.power.cruise_w = 3.0;
  TowerSnapshot tower = PaperTower(0, {0, 0, 30}, 1, 0);
  tower.tx_power_w = 4.0;
  tower.eta_t = 1.0;
  s.towers.push_back(tower);
  for (const auto& [id, energy, away] : {std::tuple{0, 500.0, 0.0}, std::tuple{1, 800.0, 1000.0}}) {
    UavSnapshot u = PaperUav(id, {0, 0, 30}, {0, 0, 30}, energy, 0);
    u.capacity_j = 1000.0;
    u.eta_u = 1.0;
    u.later_waypoints_xyz = {{away, 0, 30}, {away, 0, 30}};
    s.uavs.push_back(u);
  }
  return s;
}

TEST(Lookahead, ChargesTheLeavingUavAndBeatsProposedByHand) {
  // Charging now gains UAV 0 900 - 200 = 700 J and UAV 1 1000 - 500 = 500 J (capped), so proposed
  // charges UAV 0: socs (0.9, 0.5), then UAV 0 twice more, (1.0, 0.2) and (1.0, 0.0) with UAV 1
  // dead: R = 0.35, 0.30, 0.25, mean 0.3. Lookahead sees that UAV 1 can only charge now: (0.2,
  // 1.0), then UAV 0, (0.6, 0.7) and (1.0, 0.4): R = 0.30, 0.325, 0.35, mean 0.325. Its plan is
  // worth 0.3 + 0.95 x 0.325 + 0.95^2 x 0.35 = 0.924625 against 0.860625 for the best plan that
  // starts with proposed's choice, so a lookahead that fell back to the one-step solver fails here.
  const State start = LeavingUavCase();
  auto lookahead = MakePolicy("lookahead", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1);
  auto proposed = MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1);
  EXPECT_EQ(proposed->Decide(start).matching, (std::vector<Assignment>{{0, 0}}));
  EXPECT_EQ(lookahead->Decide(start).matching, (std::vector<Assignment>{{1, 0}}));
  // Hand arithmetic on short decimals: equal up to a few ulp.
  EXPECT_NEAR(RolloutAverage(*proposed, start, 3), 0.3, 1e-14);
  EXPECT_NEAR(RolloutAverage(*lookahead, start, 3), 0.325, 1e-14);
}

TEST(Lookahead, BeatsProposedOnTheModelRollout) {
  // docs/scheduler.md section 8: lookahead is better on every seed. Strictly: a lookahead that
  // decides as proposed does would tie.
  for (std::uint64_t seed : {1, 2, 3}) {
    const State start = testing::PaperEpochOneState(seed);
    auto lookahead = MakePolicy("lookahead", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1);
    auto proposed = MakePolicy("proposed", kPolicyDefaultEpsilon, RewardKind::kNormalized, 1);
    const double planned = RolloutAverage(*lookahead, start, 10);
    const double myopic = RolloutAverage(*proposed, start, 10);
    RecordProperty("seed_" + std::to_string(seed),
                   "lookahead " + std::to_string(planned) + ", proposed " + std::to_string(myopic));
    EXPECT_GT(planned, myopic) << "seed " << seed;
  }
}

}  // namespace
}  // namespace uavsim::scheduler
