#include "uavsim/world/generators.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "uavsim/world/random.h"

namespace uavsim::world {
namespace {

using Table = std::vector<std::vector<Eigen::Vector2d>>;

/// Shortest text that reads back as `x`.
std::string Text(double x) {
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof(buf), x).ptr};
}

std::string Point(const Eigen::Vector2d& p) { return "(" + Text(p.x()) + ", " + Text(p.y()) + ")"; }

std::string Joined(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

template <typename Enum>
Enum FromName(const std::string& name, const std::vector<std::string>& names, const std::string& key) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument("unknown " + key + " '" + name + "'; allowed: " + Joined(names));
  return static_cast<Enum>(it - names.begin());
}

/// Boundary i of [0, size] cut into n equal parts. The last one is `size` itself: size * n / n can
/// round past it, and a point on it must stay on the map.
double Edge(int i, int n, double size) { return i == n ? size : size * i / n; }

/// The smallest g with g * g >= n (integer, so no square root rounds the wrong way).
int CeilSqrt(int n) {
  std::int64_t g = static_cast<std::int64_t>(std::sqrt(static_cast<double>(n)));
  while (g * g < n) ++g;
  while (g > 1 && (g - 1) * (g - 1) >= n) --g;
  return static_cast<int>(g);
}

Table Sized(int uavs, int epochs) {
  return Table(static_cast<size_t>(epochs), std::vector<Eigen::Vector2d>(static_cast<size_t>(uavs)));
}

Table Random(int uavs, int epochs, const GridMap& map, Rng& rng) {
  Table w = Sized(uavs, epochs);
  for (int j = 0; j < uavs; ++j) {
    for (int k = 0; k < epochs; ++k) {
      const double x = rng.Uniform() * map.size_m;
      w[k][j] = {x, rng.Uniform() * map.size_m};
    }
  }
  return w;
}

Table Lawnmower(int uavs, int epochs, const GridMap& map) {
  Table w = Sized(uavs, epochs);
  // ceil(strip_width / region_size) = ceil(regions_per_side / uavs), in integers so that a strip
  // exactly k regions wide gets k lanes.
  const int lanes = std::max(1, std::min((epochs + 1) / 2, (map.regions_per_side + uavs - 1) / uavs));
  const int ends = 2 * lanes;
  const int period = 2 * ends - 2;  // forward over the lane ends, then back without repeating the turn
  const double bottom = 0.5 * map.region_size_m();
  const double top = map.size_m - bottom;
  for (int j = 0; j < uavs; ++j) {
    const double x0 = Edge(j, uavs, map.size_m);
    const double spacing = (Edge(j + 1, uavs, map.size_m) - x0) / lanes;
    for (int k = 0; k < epochs; ++k) {
      const int m = k % period;
      const int p = m < ends ? m : period - m;
      const int lane = p / 2;
      const bool at_top = (p % 2) != (lane % 2);  // even lanes run up, odd lanes down
      w[k][j] = {x0 + (lane + 0.5) * spacing, at_top ? top : bottom};
    }
  }
  return w;
}

/// v reflected back into [lo, hi]; one reflection suffices since a step is at most half a side.
/// The clamp only absorbs rounding, so a point never leaves its sector by an ulp.
double Reflected(double v, double lo, double hi) {
  if (v < lo) v = 2.0 * lo - v;
  if (v > hi) v = 2.0 * hi - v;
  return std::clamp(v, lo, hi);
}

Table Sectors(int uavs, int epochs, const GridMap& map, Rng& rng) {
  Table w = Sized(uavs, epochs);
  const int g = CeilSqrt(uavs);
  const double side = map.size_m / g;
  for (int j = 0; j < uavs; ++j) {
    const Eigen::Vector2d lo(Edge(j % g, g, map.size_m), Edge(j / g, g, map.size_m));
    const Eigen::Vector2d hi(Edge(j % g + 1, g, map.size_m), Edge(j / g + 1, g, map.size_m));
    Eigen::Vector2d p;
    for (int a = 0; a < 2; ++a) p[a] = std::clamp(lo[a] + rng.Uniform() * (hi[a] - lo[a]), lo[a], hi[a]);
    w[0][j] = p;
    for (int k = 1; k < epochs; ++k) {
      for (int a = 0; a < 2; ++a) p[a] = Reflected(p[a] + (rng.Uniform() - 0.5) * side, lo[a], hi[a]);
      w[k][j] = p;
    }
  }
  return w;
}

std::vector<Eigen::Vector2d> Grid(int count, const Eigen::Vector2d& lo, const Eigen::Vector2d& size) {
  // cols = ceil(sqrt(count * W / H)) as a starting point; its floor is taken instead when that
  // gives squarer cells (ties keep the ceiling): 100 towers on 12,499 m x 12,490 m would otherwise
  // get 11 columns and a last row of one tower. At most `count` columns, so a wide area does not
  // crowd its one row into the middle.
  const double ideal = std::min(std::sqrt(count * size.x() / size.y()), static_cast<double>(count));
  const auto badness = [&](int cols) {  // cell aspect ratio, >= 1
    const double p = size.x() * ((count + cols - 1) / cols);
    const double q = size.y() * cols;
    return std::max(p, q) / std::min(p, q);
  };
  int cols = std::clamp(static_cast<int>(std::ceil(ideal)), 1, count);
  const int lower = std::clamp(static_cast<int>(std::floor(ideal)), 1, count);
  if (badness(lower) < badness(cols)) cols = lower;
  const int rows = (count + cols - 1) / cols;
  const double cw = size.x() / cols;
  const double ch = size.y() / rows;
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(count);
  for (int i = 0; i < count; ++i) {
    const int r = i / cols;
    const int in_row = std::min(cols, count - r * cols);
    xy.emplace_back(lo.x() + (i % cols + 0.5 + 0.5 * (cols - in_row)) * cw, lo.y() + (r + 0.5) * ch);
  }
  return xy;
}

const double kHexRowFactor = std::sqrt(3.0) / 2.0;  // row spacing / column spacing

/// A staggered lattice of `cols` towers per row and spacing d, and how evenly it spreads them.
struct HexFit {
  int cols = 1;
  double d = 0.0;
  double score = -1.0;
};

/// Each tower owns a cell d wide and kHexRowFactor * d high; odd rows sit half a cell to the right,
/// so a lattice of rows > 1 is (cols + 1/2) cells wide. The spacing d is the largest that fits
/// `size`. Among all column counts we keep the one with the largest d * count / (rows * cols): d
/// alone would favour a lattice whose last row is nearly empty (100 towers on a square: 9 x 12 with
/// one tower on top, 1 % wider than 10 x 10), leaving a band of the area without towers.
HexFit BestHexFit(int count, const Eigen::Vector2d& size) {
  HexFit best;
  for (int cols = 1; cols <= count; ++cols) {
    const int rows = (count + cols - 1) / cols;
    double d = size.x() / (cols + (rows > 1 ? 0.5 : 0.0));
    if (rows > 1) d = std::min(d, size.y() / (rows * kHexRowFactor));
    const double score = d * count / (static_cast<double>(rows) * cols);
    if (score > best.score) best = {cols, d, score};
  }
  return best;
}

/// The lattice of `fit` centred in `size`, relative to the area's min corner.
std::vector<Eigen::Vector2d> HexLattice(int count, const HexFit& fit, const Eigen::Vector2d& size) {
  const int cols = fit.cols;
  const int rows = (count + cols - 1) / cols;
  const double offset = rows > 1 ? 0.5 : 0.0;
  const double dy = kHexRowFactor * fit.d;
  const Eigen::Vector2d origin = 0.5 * (size - Eigen::Vector2d((cols + offset) * fit.d, rows * dy));
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(count);
  for (int i = 0; i < count; ++i) {
    const int r = i / cols;
    // A last, partial row is centred by whole cells, so it keeps the half-cell stagger.
    const int shift = (cols - std::min(cols, count - r * cols)) / 2;
    xy.emplace_back(origin.x() + (i % cols + shift + 0.5 + (r % 2) * offset) * fit.d, origin.y() + (r + 0.5) * dy);
  }
  return xy;
}

std::vector<Eigen::Vector2d> Hex(int count, const Eigen::Vector2d& lo, const Eigen::Vector2d& size) {
  // Rows run along x unless rows along y spread the towers more evenly (a tall area: 2 towers on
  // 500 m x 2,000 m would otherwise zigzag 333 m apart instead of standing 1,000 m apart).
  const Eigen::Vector2d transposed = size.reverse();
  const HexFit along_x = BestHexFit(count, size);
  const HexFit along_y = BestHexFit(count, transposed);
  if (along_y.score > along_x.score) {
    std::vector<Eigen::Vector2d> xy = HexLattice(count, along_y, transposed);
    for (Eigen::Vector2d& p : xy) p = lo + p.reverse();
    return xy;
  }
  std::vector<Eigen::Vector2d> xy = HexLattice(count, along_x, size);
  for (Eigen::Vector2d& p : xy) p += lo;
  return xy;
}

}  // namespace

std::vector<std::string> TrajectoryNames() { return {"table", "random", "lawnmower", "sectors"}; }

Trajectory TrajectoryFromName(const std::string& name) {
  return FromName<Trajectory>(name, TrajectoryNames(), "fleet.trajectory");
}

Table GenerateWaypoints(Trajectory kind, int uavs, int epochs, const GridMap& map, std::uint64_t seed) {
  if (uavs < 1) throw std::invalid_argument("uavs = " + std::to_string(uavs) + "; allowed: >= 1");
  if (epochs < 1) throw std::invalid_argument("epochs = " + std::to_string(epochs) + "; allowed: >= 1");
  if (!(map.size_m > 0.0 && std::isfinite(map.size_m)) || map.regions_per_side < 1) {
    throw std::invalid_argument("map of size " + Text(map.size_m) + " m with " +
                                std::to_string(map.regions_per_side) +
                                " regions per side; allowed: a finite size > 0 and >= 1 region per side");
  }
  Rng rng(seed, kGeneratorStream);
  switch (kind) {
    case Trajectory::kRandom: return Random(uavs, epochs, map, rng);
    case Trajectory::kLawnmower: return Lawnmower(uavs, epochs, map);
    case Trajectory::kSectors: return Sectors(uavs, epochs, map, rng);
    case Trajectory::kTable: break;
  }
  throw std::invalid_argument("trajectory 'table' is read from fleet.waypoints_m, not generated; allowed: random, "
                              "lawnmower, sectors");
}

std::vector<std::string> TowerLayoutNames() { return {"positions", "grid", "hex"}; }

TowerLayout TowerLayoutFromName(const std::string& name) {
  return FromName<TowerLayout>(name, TowerLayoutNames(), "towers.layout");
}

std::vector<Eigen::Vector2d> LayOutTowers(TowerLayout layout, int count, const Eigen::Vector2d& area_min,
                                          const Eigen::Vector2d& area_max) {
  if (count < 1) throw std::invalid_argument("tower count = " + std::to_string(count) + "; allowed: >= 1");
  const Eigen::Vector2d size = area_max - area_min;
  if (!(area_min.allFinite() && area_max.allFinite() && size.x() > 0.0 && size.y() > 0.0)) {
    throw std::invalid_argument("tower area from " + Point(area_min) + " to " + Point(area_max) +
                                " m; allowed: finite corners with max > min in both x and y");
  }
  switch (layout) {
    case TowerLayout::kGrid: return Grid(count, area_min, size);
    case TowerLayout::kHex: return Hex(count, area_min, size);
    case TowerLayout::kPositions: break;
  }
  throw std::invalid_argument("tower layout 'positions' is read from towers.positions_m, not laid out; allowed: "
                              "grid, hex");
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> CoveredArea(const Table& waypoints) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const auto& row : waypoints) {
    for (const Eigen::Vector2d& p : row) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (!(lo.x() <= hi.x())) throw std::invalid_argument("waypoint table without points; allowed: >= 1 point");
  return {lo, hi};
}

}  // namespace uavsim::world
