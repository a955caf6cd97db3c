// ValidateState: every range of a state, with the field path in the message.
#include "uavsim/scheduler/state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "scheduler_fixtures.h"

namespace uavsim::scheduler {
namespace {

std::string ErrorOf(const std::function<void(State&)>& spoil) {
  State s = testing::PaperEpochOneState(1);
  spoil(s);
  try {
    ValidateState(s);
  } catch (const StateError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidateState, ThePaperStateIsValid) {
  EXPECT_EQ(ErrorOf([](State&) {}), "");
}

TEST(ValidateState, NamesTheFieldTheValueAndTheRange) {
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs[3].energy_j = -5; }),
            "uavs[3].energy_j = -5: must be in [0, capacity_j = 367697]");
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs[0].energy_j = 400'000.5; }),
            "uavs[0].energy_j = 400000.5: must be in [0, capacity_j = 367697]");
  EXPECT_EQ(ErrorOf([](State& s) { s.epoch_s = 0; }), "epoch_s = 0: must be finite and > 0");
  EXPECT_EQ(ErrorOf([](State& s) { s.reserve_fraction = 1.5; }),
            "reserve_fraction = 1.5: must be in [0, 1]");
  EXPECT_EQ(ErrorOf([](State& s) { s.towers[2].panels = 0; }),
            "towers[2].panels = 0: must be >= 1");
  EXPECT_EQ(ErrorOf([](State& s) { s.towers[1].data_frames = -1; }),
            "towers[1].data_frames = -1: must be finite and >= 0");
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs[2].xyz.y() = std::nan(""); }),
            "uavs[2].xyz[1] = nan: must be finite");
  EXPECT_EQ(ErrorOf([](State& s) { s.power.cruise_w = std::numeric_limits<double>::infinity(); }),
            "power.cruise_w = inf: must be finite and >= 0");
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs[1].expected_frames_per_epoch.pop_back(); }),
            "uavs[1].expected_frames_per_epoch = 9 entries: must be empty or hold 1 + size of "
            "later_waypoints_xyz = 10 entries");
}

TEST(ValidateState, IdsAreAnyDistinctNonNegativeIntegers) {
  // As a fleet numbers its UAVs and towers: gaps and large numbers are fine.
  EXPECT_EQ(ErrorOf([](State& s) { s.towers[4].id = 7; }), "");
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs[0].id = 1000000; }), "");
  EXPECT_EQ(ErrorOf([](State& s) { s.towers[1].id = -3; }), "towers[1].id = -3: must be a non-negative integer");
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs[5].id = 2; }),
            "uavs[5].id = 2: duplicate id; uavs[2] has it");
  // Any order is fine.
  EXPECT_EQ(ErrorOf([](State& s) { std::swap(s.towers[0].id, s.towers[3].id); }), "");
}

TEST(ValidateState, NeedsTowersAndUavs) {
  EXPECT_EQ(ErrorOf([](State& s) { s.towers.clear(); }), "towers: must hold at least one tower");
  EXPECT_EQ(ErrorOf([](State& s) { s.uavs.clear(); }), "uavs: must hold at least one UAV");
}

}  // namespace
}  // namespace uavsim::scheduler
