// The one-epoch prediction of docs/scheduler.md section 3 on cases worked out by hand, its
// feasibility edges, and the epoch transition.
#include "uavsim/scheduler/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "scheduler_fixtures.h"

namespace uavsim::scheduler {
namespace {

using testing::PaperConstants;
using testing::PaperTower;
using testing::PaperUav;

// The decimal power figures (168.56 W, 128.92 W) are not exact binary fractions, so results are
// compared to 1e-9 J, far above their rounding (about 1e-16 relative of 1e5 J) and far below any
// formula error (the smallest term here is 2107 J).
constexpr double kEnergyTolJ = 1e-9;

// UAV at p = (0, 0, 100); panel at q = (240, 0, 30): |q - p| = |(240, 0, -70)| = 250 m (a 7-24-25
// triangle), t_go = 12.5 s; next waypoint w = (240, 240, 100): |w - q| = |(0, 240, 70)| = 250 m,
// t_back = 12.5 s; t_c = 600 - 25 = 575 s. Charging at 150 W x 0.9 x 0.9 = 121.5 W.
State OneTripState(double energy_j) {
  State s = PaperConstants();
  s.towers.push_back(PaperTower(0, {240, 0, 30}, 1, 100.0));
  s.uavs.push_back(PaperUav(0, {0, 0, 100}, {240, 240, 100}, energy_j, 40.0));
  return s;
}

TEST(PlanChargingTrip, TimesFromThe3DDistances) {
  const ChargingTrip trip = PlanChargingTrip(OneTripState(200'000), 0, 0);
  EXPECT_DOUBLE_EQ(trip.go_s, 12.5);
  EXPECT_DOUBLE_EQ(trip.back_s, 12.5);
  EXPECT_DOUBLE_EQ(trip.charge_s, 575.0);
}

TEST(ScheduledEnergy, ChargesBetweenTheTwoLegs) {
  // E' = min(200000 - 168.56 x 12.5 + 121.5 x 575, 367697) - 168.56 x 12.5
  //    = min(200000 - 2107 + 69862.5, 367697) - 2107 = 267755.5 - 2107 = 265648.5 J
  EXPECT_NEAR(ScheduledEnergy(OneTripState(200'000), 0, 0), 265'648.5, kEnergyTolJ);
}

TEST(ScheduledEnergy, CappedAtCapacityBeforeTheLegBack) {
  // 350000 - 2107 + 69862.5 = 417755.5 > 367697, so E' = 367697 - 2107 = 365590 J
  EXPECT_NEAR(ScheduledEnergy(OneTripState(350'000), 0, 0), 365'590.0, kEnergyTolJ);
}

TEST(ScheduledEnergy, TheFlownTripHoversThroughItsOverheadAndChargesUnderTheLimit) {
  // 32 s of overhead at hover, and a charge limit of 80 W everywhere (below the panel's 121.5 W):
  // t_c = 600 - 25 - 32 = 543 s;
  // E' = 200000 - 2107 - 128.92 x 32 + 80 x 543 - 2107 = 200000 - 2107 - 4125.44 + 43440 - 2107
  //    = 235100.56 J. The midpoint steps are exact on a constant limit.
  State s = OneTripState(200'000);
  s.trip_overhead_s = 32.0;
  s.charge_limit_w.assign(21, 80.0);
  EXPECT_DOUBLE_EQ(PlanChargingTrip(s, 0, 0).charge_s, 543.0);
  EXPECT_NEAR(ScheduledEnergy(s, 0, 0), 235'100.56, 1e-6);
  // A limit falling linearly from 200 W empty to 0 W full, against the ODE dE/dt = 200 (1 - E / C)
  // while it is under 121.5 W: from E0 = 0.5 C (limit 100 W), E(t) = C - 0.5 C e^(-200 t / C).
  s.charge_limit_w.clear();
  for (int k = 0; k <= 20; ++k) s.charge_limit_w.push_back(200.0 * (1.0 - k / 20.0));
  const double c = 367'697.0;
  const double closed = c - 0.5 * c * std::exp(-200.0 * 543.0 / c);
  EXPECT_NEAR(s.Charged(0.5 * c, c, 121.5, 543.0), closed, 1.0);  // the midpoint rule's 10 s steps
  // The paper's panel (no limit) is the printed min(e + P t, E).
  s.charge_limit_w.clear();
  EXPECT_EQ(s.Charged(1000.0, c, 121.5, 100.0), 1000.0 + 121.5 * 100.0);
}

TEST(PowerFigures, AWindSetsEachLegsGroundSpeedAndAirspeed) {
  // Power by airspeed 0..40 m/s as 100 + v W; a 5 m/s wind towards +x, the airspeed held to 30 m/s.
  PowerFigures p;
  p.hover_w = 128.92;
  p.cruise_w = 168.56;
  p.wind_xy_mps = {5.0, 0.0};
  p.max_airspeed_mps = 30.0;
  for (int v = 0; v <= 40; ++v) p.by_airspeed_w.push_back(100.0 + v);
  const Eigen::Vector3d o(0, 0, 100), east(1000, 0, 100), west(-1000, 0, 100), north(0, 1000, 100);
  // Downwind: cruise speed over the ground, 15 m/s through the air.
  EXPECT_DOUBLE_EQ(p.GroundSpeed(o, east, 20.0), 20.0);
  EXPECT_DOUBLE_EQ(p.Leg(o, east, 20.0), 115.0);
  // Upwind: 25 m/s through the air, within the limit.
  EXPECT_DOUBLE_EQ(p.GroundSpeed(o, west, 20.0), 20.0);
  EXPECT_DOUBLE_EQ(p.Leg(o, west, 20.0), 125.0);
  // Across it: |(-5, 20)| = sqrt(425) = 20.616 m/s.
  EXPECT_NEAR(p.Leg(o, north, 20.0), 100.0 + std::sqrt(425.0), 1e-12);
  // Hovering meets the wind's 5 m/s.
  EXPECT_DOUBLE_EQ(p.Hover(), 105.0);
  // 12 m/s upwind at a 30 m/s limit leaves 18 m/s over the ground; 35 m/s leaves none.
  p.wind_xy_mps = {12.0, 0.0};
  EXPECT_NEAR(p.GroundSpeed(o, west, 20.0), 18.0, 1e-12);
  p.wind_xy_mps = {35.0, 0.0};
  EXPECT_EQ(p.GroundSpeed(o, west, 20.0), 0.0);
  // In still air the paper's two figures stand, whatever the curve.
  p.wind_xy_mps = {0.0, 0.0};
  EXPECT_EQ(p.Hover(), 128.92);
  EXPECT_EQ(p.Leg(o, west, 20.0), 168.56);
}

TEST(UnscheduledEnergy, FliesToTheWaypointThenHovers) {
  // p = (0, 0, 100) to w = (600, 800, 100): 1000 m, t_f = 50 s, then 550 s of hover:
  // E' = 200000 - 168.56 x 50 - 128.92 x 550 = 200000 - 8428 - 70906 = 120666 J
  State s = PaperConstants();
  s.towers.push_back(PaperTower(0, {0, 0, 30}, 1, 0.0));
  s.uavs.push_back(PaperUav(0, {0, 0, 100}, {600, 800, 100}, 200'000, 0.0));
  EXPECT_NEAR(UnscheduledEnergy(s, 0), 120'666.0, kEnergyTolJ);
  // 50000 J is not enough for 79334 J: clipped at 0.
  s.uavs[0].energy_j = 50'000;
  EXPECT_EQ(UnscheduledEnergy(s, 0), 0.0);
}

TEST(UnscheduledEnergy, NoNegativeHoverWhenTheWaypointIsBeyondOneEpoch) {
  // 15 km at 20 m/s is 750 s > 600 s: no hover, E' = 200000 - 168.56 x 750 = 73580 J.
  State s = PaperConstants();
  s.towers.push_back(PaperTower(0, {0, 0, 30}, 1, 0.0));
  s.uavs.push_back(PaperUav(0, {0, 0, 100}, {9000, 12000, 100}, 200'000, 0.0));
  EXPECT_NEAR(UnscheduledEnergy(s, 0), 73'580.0, kEnergyTolJ);
}

TEST(Feasible, RoundTripExactlyFillingTheEpochFitsAndOneMillisecondLessDoesNot) {
  State s = OneTripState(200'000);
  s.epoch_s = 25.0;  // t_go + t_back = 25 s exactly (integer coordinates, exact distances)
  EXPECT_DOUBLE_EQ(PlanChargingTrip(s, 0, 0).charge_s, 0.0);
  EXPECT_TRUE(Feasible(s, 0, 0));
  s.epoch_s = 24.999;
  EXPECT_FALSE(Feasible(s, 0, 0));
}

TEST(Feasible, ReserveExactlyAtTheBoundIsAllowed) {
  // Exact binary numbers: P_v = 100 W, t_go = 12.5 s, so the leg costs 1250 J; f_res E =
  // 0.25 x 100000 = 25000 J. e = 26250 J arrives with exactly the reserve.
  State s = OneTripState(26'250);
  s.power.cruise_w = 100.0;
  s.reserve_fraction = 0.25;
  s.uavs[0].capacity_j = 100'000;
  EXPECT_TRUE(Feasible(s, 0, 0));
  s.uavs[0].energy_j = 26'249.99;
  EXPECT_FALSE(Feasible(s, 0, 0));
}

TEST(Feasible, DeadUavsNever) {
  State s = OneTripState(200'000);
  s.uavs[0].alive = false;
  EXPECT_FALSE(Feasible(s, 0, 0));
  EXPECT_EQ(UnscheduledEnergy(s, 0), 0.0);
}

TEST(Feasible, IndexOutsideTheStateThrows) {
  EXPECT_THROW(Feasible(OneTripState(200'000), 1, 0), std::out_of_range);
  EXPECT_THROW(Feasible(OneTripState(200'000), 0, -1), std::out_of_range);
}

TEST(Predict, ScheduledUploadsUnscheduledKeepsDeadLoses) {
  State s = OneTripState(200'000);
  s.uavs.push_back(PaperUav(1, {0, 0, 100}, {600, 800, 100}, 200'000, 25.0));
  s.uavs.push_back(PaperUav(2, {0, 0, 100}, {600, 800, 100}, 200'000, 7.0));
  s.uavs[2].alive = false;
  const Prediction p = Predict(s, {{0, 0}});
  EXPECT_NEAR(p.energy_j[0], 265'648.5, kEnergyTolJ);
  EXPECT_NEAR(p.energy_j[1], 120'666.0, kEnergyTolJ);
  EXPECT_EQ(p.energy_j[2], 0.0);
  EXPECT_EQ(p.tower_frames[0], 100.0 + 40.0);  // d'_0 = d_0 + b_0
  EXPECT_EQ(p.buffer_frames[0], 0.0);
  EXPECT_EQ(p.buffer_frames[1], 25.0);
  EXPECT_EQ(p.buffer_frames[2], 0.0);  // a dead UAV's storage is lost
}

TEST(Predict, RejectsInfeasibleMatchings) {
  State s = OneTripState(200'000);
  s.uavs.push_back(PaperUav(1, {0, 0, 100}, {240, 240, 100}, 200'000, 5.0));
  EXPECT_THROW(Predict(s, {{0, 0}, {1, 0}}), std::invalid_argument);  // one panel
  s.epoch_s = 20.0;
  EXPECT_THROW(Predict(s, {{0, 0}}), std::invalid_argument);  // round trip of 25 s
}

TEST(AdvanceEpoch, MovesAlongTheWaypointsAndAddsTheExpectedFrames) {
  State s = OneTripState(200'000);
  s.uavs[0].later_waypoints_xyz = {{500, 500, 100}, {700, 700, 100}};
  s.uavs[0].expected_frames_per_epoch = {30, 31, 32};
  const Prediction p = Predict(s, {{0, 0}});
  const State next = AdvanceEpoch(s, p);
  EXPECT_EQ(next.uavs[0].xyz, Eigen::Vector3d(240, 240, 100));
  EXPECT_EQ(next.uavs[0].next_waypoint_xyz, Eigen::Vector3d(500, 500, 100));
  ASSERT_EQ(next.uavs[0].later_waypoints_xyz.size(), 1u);
  EXPECT_EQ(next.uavs[0].later_waypoints_xyz[0], Eigen::Vector3d(700, 700, 100));
  EXPECT_EQ(next.uavs[0].expected_frames_per_epoch, (std::vector<double>{31, 32}));
  EXPECT_EQ(next.uavs[0].buffer_frames, 30.0);  // uploaded, then 30 new frames
  EXPECT_EQ(next.uavs[0].energy_j, p.energy_j[0]);
  EXPECT_EQ(next.towers[0].data_frames, 140.0);
  EXPECT_NO_THROW(ValidateState(next));
}

TEST(ScheduledEnergy, WhenFullChargesToTheEpochsEndWithNoLegBack) {
  // t_back = 0, t_c = 600 - 12.5 = 587.5 s:
  // E' = min(200000 - 168.56 x 12.5 + 121.5 x 587.5, 367697) = 200000 - 2107 + 71381.25 = 269274.25 J
  State s = OneTripState(200'000);
  s.departure = Departure::kWhenFull;
  const ChargingTrip trip = PlanChargingTrip(s, 0, 0);
  EXPECT_EQ(trip.back_s, 0.0);
  EXPECT_DOUBLE_EQ(trip.charge_s, 587.5);
  EXPECT_NEAR(ScheduledEnergy(s, 0, 0), 269'274.25, kEnergyTolJ);
  // Capped at capacity, with nothing taken off after.
  s.uavs[0].energy_j = 350'000;
  EXPECT_NEAR(ScheduledEnergy(s, 0, 0), 367'697.0, kEnergyTolJ);
  // A 20 s epoch no longer has to fit the way back: 12.5 s out leaves 7.5 s on the panel.
  s.epoch_s = 20.0;
  EXPECT_TRUE(Feasible(s, 0, 0));
}

TEST(AdvanceEpoch, WhenFullAScheduledUavStartsTheNextEpochOnItsPanel) {
  State s = OneTripState(200'000);
  s.departure = Departure::kWhenFull;
  s.uavs.push_back(PaperUav(1, {0, 0, 100}, {600, 800, 100}, 200'000, 25.0));
  const State next = AdvanceEpoch(s, Predict(s, {{0, 0}}));
  EXPECT_EQ(next.uavs[0].xyz, Eigen::Vector3d(240, 0, 30));    // q_0
  EXPECT_EQ(next.uavs[1].xyz, Eigen::Vector3d(600, 800, 100));  // w_1: not scheduled
}

TEST(AdvanceEpoch, AUavEndingEmptyIsDeadAndWithoutLaterWaypointsStays) {
  State s = PaperConstants();
  s.towers.push_back(PaperTower(0, {0, 0, 30}, 1, 0.0));
  s.uavs.push_back(PaperUav(0, {0, 0, 100}, {600, 800, 100}, 50'000, 10.0));
  const State next = AdvanceEpoch(s, Predict(s, {}));
  EXPECT_FALSE(next.uavs[0].alive);
  EXPECT_EQ(next.uavs[0].next_waypoint_xyz, Eigen::Vector3d(600, 800, 100));
}

}  // namespace
}  // namespace uavsim::scheduler
