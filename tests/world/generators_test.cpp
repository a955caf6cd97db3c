// Generated scenarios (docs/model.md section 2, "Generated scenarios"): waypoint tables and tower
// layouts, checked against their closed forms and invariants.
#include "uavsim/world/generators.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "uavsim/world/random.h"

namespace uavsim::world {
namespace {

using Table = std::vector<std::vector<Eigen::Vector2d>>;

const GridMap kPaperMap{1250.0, 10};
const GridMap kCityMap{12500.0, 100};

/// The message of the std::invalid_argument `f` throws ("" if it throws none).
template <typename F>
std::string InvalidArgument(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void ExpectShape(const Table& w, int uavs, int epochs) {
  ASSERT_EQ(w.size(), static_cast<size_t>(epochs));
  for (const auto& row : w) ASSERT_EQ(row.size(), static_cast<size_t>(uavs));
}

void ExpectInsideMap(const Table& w, const GridMap& map) {
  for (size_t k = 0; k < w.size(); ++k) {
    for (size_t j = 0; j < w[k].size(); ++j) {
      EXPECT_TRUE(map.Contains(w[k][j])) << "epoch " << k << " UAV " << j << ": " << w[k][j].transpose();
    }
  }
}

/// Regions the straight legs of UAV j's path pass through, sampled every 1/16 of a region.
std::set<int> RegionsCrossed(const Table& w, int j, const GridMap& map) {
  std::set<int> crossed{map.RegionAt(w[0][j])};
  const double step = map.region_size_m() / 16.0;
  for (size_t k = 1; k < w.size(); ++k) {
    const Eigen::Vector2d a = w[k - 1][j];
    const Eigen::Vector2d b = w[k][j];
    const int n = static_cast<int>(std::ceil((b - a).norm() / step));
    for (int i = 1; i <= n; ++i) crossed.insert(map.RegionAt(a + (b - a) * (static_cast<double>(i) / n)));
  }
  return crossed;
}

/// Regions whose centre lies in UAV j's strip [size j / M, size (j + 1) / M] that its legs miss.
std::vector<int> UncoveredInStrip(const Table& w, int j, const GridMap& map) {
  const int uavs = static_cast<int>(w.front().size());
  const double x0 = map.size_m * j / uavs;
  const double x1 = map.size_m * (j + 1) / uavs;
  const std::set<int> crossed = RegionsCrossed(w, j, map);
  std::vector<int> missed;
  for (int r = 0; r < map.region_count(); ++r) {
    const double x = map.RegionCentre(r).x();
    if (x >= x0 && x <= x1 && !crossed.count(r)) missed.push_back(r);
  }
  return missed;
}

double MinPairwiseDistance(const std::vector<Eigen::Vector2d>& xy) {
  double d = INFINITY;
  for (size_t a = 0; a < xy.size(); ++a) {
    for (size_t b = a + 1; b < xy.size(); ++b) d = std::min(d, (xy[a] - xy[b]).norm());
  }
  return d;
}

/// Each tower's distance to its nearest other tower.
std::vector<double> NearestNeighbourDistances(const std::vector<Eigen::Vector2d>& xy) {
  std::vector<double> nearest(xy.size(), INFINITY);
  for (size_t a = 0; a < xy.size(); ++a) {
    for (size_t b = 0; b < xy.size(); ++b) {
      if (a != b) nearest[a] = std::min(nearest[a], (xy[a] - xy[b]).norm());
    }
  }
  return nearest;
}

TEST(Generators, NamesRoundTripAndUnknownNamesListTheAllowedOnes) {
  const std::vector<std::string> trajectories = TrajectoryNames();
  ASSERT_EQ(trajectories, (std::vector<std::string>{"table", "random", "lawnmower", "sectors"}));
  for (size_t i = 0; i < trajectories.size(); ++i) {
    EXPECT_EQ(TrajectoryFromName(trajectories[i]), static_cast<Trajectory>(i));
  }
  const std::vector<std::string> layouts = TowerLayoutNames();
  ASSERT_EQ(layouts, (std::vector<std::string>{"positions", "grid", "hex"}));
  for (size_t i = 0; i < layouts.size(); ++i) EXPECT_EQ(TowerLayoutFromName(layouts[i]), static_cast<TowerLayout>(i));

  const std::string bad_trajectory = InvalidArgument([] { TrajectoryFromName("spiral"); });
  EXPECT_NE(bad_trajectory.find("'spiral'"), std::string::npos) << bad_trajectory;
  EXPECT_NE(bad_trajectory.find("allowed: table, random, lawnmower, sectors"), std::string::npos) << bad_trajectory;
  const std::string bad_layout = InvalidArgument([] { TowerLayoutFromName("Grid"); });
  EXPECT_NE(bad_layout.find("allowed: positions, grid, hex"), std::string::npos) << bad_layout;
}

TEST(Generators, BadInputsSayWhatIsAllowed) {
  const Eigen::Vector2d lo(0, 0), hi(100, 100);
  const std::vector<std::string> messages = {
      InvalidArgument([] { GenerateWaypoints(Trajectory::kRandom, 0, 10, kPaperMap, 1); }),
      InvalidArgument([] { GenerateWaypoints(Trajectory::kRandom, 10, 0, kPaperMap, 1); }),
      InvalidArgument([] { GenerateWaypoints(Trajectory::kLawnmower, 10, 10, GridMap{1250.0, 0}, 1); }),
      InvalidArgument([] { GenerateWaypoints(Trajectory::kSectors, 10, 10, GridMap{0.0, 10}, 1); }),
      InvalidArgument([] { GenerateWaypoints(Trajectory::kTable, 10, 10, kPaperMap, 1); }),
      InvalidArgument([&] { LayOutTowers(TowerLayout::kGrid, 0, lo, hi); }),
      InvalidArgument([&] { LayOutTowers(TowerLayout::kHex, 5, lo, Eigen::Vector2d(100, 0)); }),
      InvalidArgument([&] { LayOutTowers(TowerLayout::kGrid, 5, hi, lo); }),
      InvalidArgument([&] { LayOutTowers(TowerLayout::kHex, 5, lo, Eigen::Vector2d(NAN, 100)); }),
      InvalidArgument([&] { LayOutTowers(TowerLayout::kPositions, 5, lo, hi); }),
      InvalidArgument([] { CoveredArea(Table{}); }),
      InvalidArgument([] { CoveredArea(Table{{}, {}}); }),
  };
  for (size_t i = 0; i < messages.size(); ++i) {
    EXPECT_NE(messages[i].find("allowed"), std::string::npos) << "case " << i << ": '" << messages[i] << "'";
  }
}

TEST(Generators, SameSeedGivesTheSameWaypointsBitForBitAndAnotherSeedDiffers) {
  for (Trajectory kind : {Trajectory::kRandom, Trajectory::kSectors}) {
    const Table a = GenerateWaypoints(kind, 37, 12, kPaperMap, 5);
    const Table b = GenerateWaypoints(kind, 37, 12, kPaperMap, 5);
    const Table c = GenerateWaypoints(kind, 37, 12, kPaperMap, 6);
    EXPECT_EQ(a, b) << TrajectoryNames()[static_cast<int>(kind)];
    int differ = 0;
    for (size_t k = 0; k < a.size(); ++k) {
      for (size_t j = 0; j < a[k].size(); ++j) differ += a[k][j] != c[k][j];
    }
    EXPECT_EQ(differ, 37 * 12) << TrajectoryNames()[static_cast<int>(kind)];  // continuous draws never tie
  }
  // The lawnmower sweep draws nothing: the seed does not matter.
  EXPECT_EQ(GenerateWaypoints(Trajectory::kLawnmower, 7, 9, kPaperMap, 5),
            GenerateWaypoints(Trajectory::kLawnmower, 7, 9, kPaperMap, 6));
}

TEST(Generators, RandomDrawsUavByUavFromTheGeneratorStream) {
  // The draw order fixes every generated scenario's table: UAV 0's epochs first, x before y.
  const Table w = GenerateWaypoints(Trajectory::kRandom, 3, 4, kPaperMap, 42);
  Rng rng(42, kGeneratorStream);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 4; ++k) {
      const double x = rng.Uniform() * kPaperMap.size_m;
      const double y = rng.Uniform() * kPaperMap.size_m;
      EXPECT_EQ(w[k][j], Eigen::Vector2d(x, y)) << "epoch " << k << " UAV " << j;
    }
  }
}

TEST(Generators, EveryGeneratedWaypointLiesInsideTheMap) {
  for (Trajectory kind : {Trajectory::kRandom, Trajectory::kLawnmower, Trajectory::kSectors}) {
    for (const GridMap& map : {kPaperMap, kCityMap, GridMap{333.3, 1}, GridMap{1000.0, 7}}) {
      for (int uavs : {1, 2, 10, 17, 101}) {
        for (int epochs : {1, 2, 25}) {
          SCOPED_TRACE(TrajectoryNames()[static_cast<int>(kind)] + " " + std::to_string(uavs) + " UAVs, " +
                       std::to_string(epochs) + " epochs, map " + std::to_string(map.size_m));
          const Table w = GenerateWaypoints(kind, uavs, epochs, map, 3);
          ExpectShape(w, uavs, epochs);
          ExpectInsideMap(w, map);
        }
      }
    }
  }
}

TEST(Generators, RandomWaypointsAreUniformOverTheMap) {
  constexpr int kUavs = 1000, kEpochs = 10, kN = kUavs * kEpochs;
  const double size = kCityMap.size_m;
  const Table w = GenerateWaypoints(Trajectory::kRandom, kUavs, kEpochs, kCityMap, 11);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& row : w) {
    for (const Eigen::Vector2d& p : row) sum += p;
  }
  const Eigen::Vector2d mean = sum / kN;
  Eigen::Vector2d squares = Eigen::Vector2d::Zero();
  for (const auto& row : w) {
    for (const Eigen::Vector2d& p : row) squares += (p - mean).cwiseAbs2();
  }
  const Eigen::Vector2d variance = squares / (kN - 1);
  // Uniform on [0, L]: mean L/2, variance L^2/12, fourth central moment L^4/80, so the sample
  // mean's standard error is L / sqrt(12 n) and the sample variance's L^2 / sqrt(180 n). 5 sigma is
  // exceeded by chance about once in 1.7 million runs.
  const double mean_sigma = size / std::sqrt(12.0 * kN);
  const double variance_sigma = size * size / std::sqrt(180.0 * kN);
  for (int a = 0; a < 2; ++a) {
    EXPECT_NEAR(mean[a], size / 2, 5 * mean_sigma) << "axis " << a;
    EXPECT_NEAR(variance[a], size * size / 12, 5 * variance_sigma) << "axis " << a;
  }
}

TEST(Generators, LawnmowerSweepsItsStripLaneEndToLaneEnd) {
  // 4 UAVs on 10 x 10 regions: strips 2.5 regions wide, ceil(2.5) = 3 lanes 312.5 / 3 m apart.
  const Table w = GenerateWaypoints(Trajectory::kLawnmower, 4, 6, kPaperMap, 1);
  const double spacing = 312.5 / 3;
  const double bottom = 62.5, top = 1187.5;
  const std::vector<Eigen::Vector2d> uav1 = {
      {312.5 + 0.5 * spacing, bottom}, {312.5 + 0.5 * spacing, top}, {312.5 + 1.5 * spacing, top},
      {312.5 + 1.5 * spacing, bottom}, {312.5 + 2.5 * spacing, bottom}, {312.5 + 2.5 * spacing, top}};
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(w[k][1].x(), uav1[k].x(), 1e-9) << "epoch " << k;
    EXPECT_EQ(w[k][1].y(), uav1[k].y()) << "epoch " << k;
  }
  // Fewer epochs, fewer lanes: 3 epochs give ceil(3 / 2) = 2 lanes, 156.25 m apart in strip 0.
  const Table short_sweep = GenerateWaypoints(Trajectory::kLawnmower, 4, 3, kPaperMap, 1);
  EXPECT_NEAR(short_sweep[0][0].x(), 78.125, 1e-9);
  EXPECT_NEAR(short_sweep[2][0].x(), 234.375, 1e-9);
  EXPECT_EQ(short_sweep[2][0].y(), top);
}

TEST(Generators, LawnmowerSweepRepeatsBackAndForth) {
  // 1 UAV on 10 regions: 10 lanes, 20 lane ends; the way back retraces them without repeating the
  // turn, so the path has period 38.
  const Table w = GenerateWaypoints(Trajectory::kLawnmower, 1, 100, kPaperMap, 1);
  constexpr int kEnds = 20, kPeriod = 38;
  for (int k = kEnds; k < kPeriod; ++k) EXPECT_EQ(w[k][0], w[kPeriod - k][0]) << "epoch " << k;
  for (int k = kPeriod; k < 100; ++k) EXPECT_EQ(w[k][0], w[k - kPeriod][0]) << "epoch " << k;
  for (int k = 1; k < 100; ++k) EXPECT_NE(w[k][0], w[k - 1][0]) << "epoch " << k;  // never idles
}

TEST(Generators, LawnmowerLegsCoverEveryRegionOfTheStrip) {
  struct Case {
    GridMap map;
    int uavs;
  };
  // Strips of whole regions, of fractional widths (2.5, 3.33, 14.3 regions) and narrower than one.
  for (const Case& c : {Case{kPaperMap, 1}, Case{kPaperMap, 10}, Case{kPaperMap, 5}, Case{kPaperMap, 4},
                        Case{kPaperMap, 3}, Case{kPaperMap, 20}, Case{kPaperMap, 7}, Case{kCityMap, 7},
                        Case{GridMap{1000.0, 7}, 3}}) {
    const int needed = 2 * ((c.map.regions_per_side + c.uavs - 1) / c.uavs);  // 2 ceil(strip / region)
    for (int epochs : {needed, needed + 1, 3 * needed}) {
      SCOPED_TRACE(std::to_string(c.uavs) + " UAVs, " + std::to_string(c.map.regions_per_side) +
                   " regions per side, " + std::to_string(epochs) + " epochs");
      const Table w = GenerateWaypoints(Trajectory::kLawnmower, c.uavs, epochs, c.map, 1);
      for (int j = 0; j < c.uavs; ++j) EXPECT_EQ(UncoveredInStrip(w, j, c.map), std::vector<int>{}) << "UAV " << j;
    }
  }
  // The property needs the epochs: 4 epochs give 1 UAV 2 lanes, at x = 312.5 and 937.5 m, joined
  // along the top row. They cross columns 2 and 7 and the top row's columns 3..6: 76 regions missed.
  const Table w = GenerateWaypoints(Trajectory::kLawnmower, 1, 4, kPaperMap, 1);
  EXPECT_EQ(UncoveredInStrip(w, 0, kPaperMap).size(), 76u);
}

TEST(Generators, SectorsWalkInsideEachUavsOwnSector) {
  for (const auto& [uavs, g] : std::vector<std::pair<int, int>>{{1, 1}, {2, 2}, {10, 4}, {16, 4}, {17, 5}, {1000, 32}}) {
    SCOPED_TRACE(std::to_string(uavs) + " UAVs");
    const Table w = GenerateWaypoints(Trajectory::kSectors, uavs, 30, kCityMap, 9);
    const double side = kCityMap.size_m / g;
    const double tolerance = 1e-9 * kCityMap.size_m;
    for (int j = 0; j < uavs; ++j) {
      const Eigen::Vector2d lo = side * Eigen::Vector2d(j % g, j / g);
      for (int k = 0; k < 30; ++k) {
        const Eigen::Vector2d p = w[k][j];
        EXPECT_TRUE(p.x() >= lo.x() - tolerance && p.x() <= lo.x() + side + tolerance && p.y() >= lo.y() - tolerance &&
                    p.y() <= lo.y() + side + tolerance)
            << "UAV " << j << " epoch " << k << ": " << p.transpose() << " outside its sector from " << lo.transpose();
        // A reflection, not a clamp, keeps the walk inside: it never lands on the sector's edge.
        EXPECT_TRUE((p.array() != lo.array()).all() && (p.array() != (lo.array() + side)).all()) << "UAV " << j;
        if (k > 0) {  // a step is at most half a side per axis, and a reflection only shortens it
          EXPECT_LE((p - w[k - 1][j]).cwiseAbs().maxCoeff(), side / 2 + tolerance) << "UAV " << j << " epoch " << k;
        }
      }
    }
  }
}

TEST(Generators, GridOfAHundredTowersOnTheCityMapIsTheTenByTenLattice) {
  const std::vector<Eigen::Vector2d> xy =
      LayOutTowers(TowerLayout::kGrid, 100, Eigen::Vector2d(0, 0), Eigen::Vector2d(12500, 12500));
  ASSERT_EQ(xy.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(xy[i], Eigen::Vector2d(625 + 1250 * (i % 10), 625 + 1250 * (i / 10))) << "tower " << i;
  }
}

TEST(Generators, GridCentresItsLastPartialRow) {
  // 7 towers on a 3 m square: ceil(sqrt(7)) = 3 columns, 3 rows, the seventh tower alone on top.
  const std::vector<Eigen::Vector2d> xy = LayOutTowers(TowerLayout::kGrid, 7, Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 3));
  ASSERT_EQ(xy.size(), 7u);
  EXPECT_EQ(xy[5], Eigen::Vector2d(2.5, 1.5));
  EXPECT_EQ(xy[6], Eigen::Vector2d(1.5, 2.5));
  // A wide area: sqrt(4 * 100) = 20 columns would crowd 4 towers into the middle; at most 4.
  const std::vector<Eigen::Vector2d> row = LayOutTowers(TowerLayout::kGrid, 4, Eigen::Vector2d(0, 0), Eigen::Vector2d(400, 4));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(row[i], Eigen::Vector2d(50 + 100 * i, 2)) << "tower " << i;
}

TEST(Generators, GridTakesTheSquarerOfTheTwoColumnCountsOnANearlySquareArea) {
  // sqrt(100 * 12499 / 12490) = 10.004: 11 columns would leave one tower in a tenth row.
  const std::vector<Eigen::Vector2d> xy =
      LayOutTowers(TowerLayout::kGrid, 100, Eigen::Vector2d(1, 5), Eigen::Vector2d(12500, 12495));
  std::set<double> xs, ys;
  for (const Eigen::Vector2d& p : xy) {
    xs.insert(p.x());
    ys.insert(p.y());
  }
  EXPECT_EQ(xs.size(), 10u);
  EXPECT_EQ(ys.size(), 10u);
}

TEST(Generators, HexKeepsTheCountInsideTheAreaAndSpacesTowersAtLeastLikeTheGrid) {
  for (const auto& hi : {Eigen::Vector2d(12500, 12500), Eigen::Vector2d(3000, 1000), Eigen::Vector2d(500, 2000)}) {
    // 3 towers on a nearly square area are the one count we know below 0.8 (0.77: a zigzag of
    // three against the grid's triangle); docs/model.md section 2, "Generated scenarios".
    for (int count : {1, 2, 4, 5, 7, 12, 20, 37, 64, 100, 250}) {
      SCOPED_TRACE(std::to_string(count) + " towers on " + std::to_string(hi.x()) + " x " + std::to_string(hi.y()));
      const Eigen::Vector2d lo(-200, 300);
      const std::vector<Eigen::Vector2d> hex = LayOutTowers(TowerLayout::kHex, count, lo, lo + hi);
      ASSERT_EQ(hex.size(), static_cast<size_t>(count));
      for (const Eigen::Vector2d& p : hex) {
        EXPECT_TRUE(p.x() > lo.x() && p.y() > lo.y() && p.x() < lo.x() + hi.x() && p.y() < lo.y() + hi.y())
            << p.transpose();
      }
      if (count > 1) {
        const std::vector<Eigen::Vector2d> grid = LayOutTowers(TowerLayout::kGrid, count, lo, lo + hi);
        // 1e-12 of slack: 4 towers on a square stand exactly 0.8 of the grid's spacing apart.
        EXPECT_GE(MinPairwiseDistance(hex), (0.8 - 1e-12) * MinPairwiseDistance(grid));
      }
    }
  }
}

TEST(Generators, HexStaggersAlternateRowsByHalfASpacing) {
  // 20 towers on a square: 4 per row, 5 rows, spacing d = side / 4.5, rows sqrt(3)/2 d apart.
  const std::vector<Eigen::Vector2d> xy = LayOutTowers(TowerLayout::kHex, 20, Eigen::Vector2d(0, 0), Eigen::Vector2d(9, 9));
  const double d = 2.0;
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(xy[i].x(), (i % 4 + 0.5 + 0.5 * (i / 4 % 2)) * d, 1e-12) << "tower " << i;
    if (i >= 4) {
      EXPECT_NEAR(xy[i].y() - xy[i - 4].y(), std::sqrt(3.0) / 2 * d, 1e-12) << "tower " << i;
    }
  }
}

TEST(Generators, HexFillsItsRowsRatherThanLeaveTheLastOneNearlyEmpty) {
  // 100 towers on the city map: 10 full rows (9 rows of 11 plus one tower would space them 1 % wider).
  std::map<double, int> per_row;
  for (const Eigen::Vector2d& p : LayOutTowers(TowerLayout::kHex, 100, Eigen::Vector2d(0, 0), Eigen::Vector2d(12500, 12500))) {
    ++per_row[p.y()];
  }
  EXPECT_EQ(per_row.size(), 10u);
  for (const auto& [y, n] : per_row) EXPECT_EQ(n, 10) << "row at y = " << y;
}

TEST(Generators, HexCentresItsLastPartialRowByWholeSpacings) {
  // 10 towers on a 100 m square: 3 per row, 4 rows, d = 100 / 3.5; the tenth tower alone on top.
  const std::vector<Eigen::Vector2d> xy = LayOutTowers(TowerLayout::kHex, 10, Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 100));
  const double d = 100 / 3.5;
  EXPECT_LE(std::abs(xy[9].x() - 50), d / 2 + 1e-9);
  EXPECT_NEAR(MinPairwiseDistance(xy), d, 1e-9);  // still staggered: no tower right above another
}

TEST(Generators, HexRunsItsRowsAlongYWhereThatSpreadsTheTowersMore) {
  // 2 towers on 500 m x 2,000 m: rows along x would zigzag them 333 m apart (1.5 spacings wide).
  const std::vector<Eigen::Vector2d> xy =
      LayOutTowers(TowerLayout::kHex, 2, Eigen::Vector2d(100, 0), Eigen::Vector2d(600, 2000));
  ASSERT_EQ(xy.size(), 2u);
  EXPECT_EQ(xy[0], Eigen::Vector2d(350, 500));
  EXPECT_EQ(xy[1], Eigen::Vector2d(350, 1500));
}

TEST(Generators, BothLayoutsGiveEveryTowerANearlyEqualNearestNeighbourDistance) {
  for (TowerLayout layout : {TowerLayout::kGrid, TowerLayout::kHex}) {
    for (int count : {100, 20}) {
      const std::vector<double> nearest =
          NearestNeighbourDistances(LayOutTowers(layout, count, Eigen::Vector2d(0, 0), Eigen::Vector2d(12500, 12500)));
      const auto [min, max] = std::minmax_element(nearest.begin(), nearest.end());
      EXPECT_LT(*max / *min, 1.3) << TowerLayoutNames()[static_cast<int>(layout)] << ", " << count << " towers";
    }
  }
}

TEST(Generators, CoveredAreaIsTheBoundingBoxOfTheTable) {
  const Table w = {{{10, 40}, {300, 20}}, {{-5, 90}, {120, 35}}};
  const auto [lo, hi] = CoveredArea(w);
  EXPECT_EQ(lo, Eigen::Vector2d(-5, 20));
  EXPECT_EQ(hi, Eigen::Vector2d(300, 90));
}

TEST(Generators, CityScaleFleetAndTowersGenerate) {
  // The city scenario's sizes (1,000 UAVs, 10 epochs, 100 x 100 regions on 12.5 km, 100 towers):
  // each generator is linear in UAVs x epochs, and the layouts are linear in the count.
  for (Trajectory kind : {Trajectory::kRandom, Trajectory::kLawnmower, Trajectory::kSectors}) {
    const Table w = GenerateWaypoints(kind, 1000, 10, kCityMap, 1);
    ExpectShape(w, 1000, 10);
    ExpectInsideMap(w, kCityMap);
    const auto [lo, hi] = CoveredArea(w);
    for (TowerLayout layout : {TowerLayout::kGrid, TowerLayout::kHex}) {
      const std::vector<Eigen::Vector2d> towers = LayOutTowers(layout, 100, lo, hi);
      ASSERT_EQ(towers.size(), 100u);
      for (const Eigen::Vector2d& p : towers) EXPECT_TRUE(kCityMap.Contains(p)) << p.transpose();
    }
  }
}

}  // namespace
}  // namespace uavsim::world
