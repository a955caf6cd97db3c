#include "uavsim/render/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "uavsim/world/random.h"

namespace uavsim::render {
namespace {

using world::RegionState;
using world::Rng;

constexpr double kPi = std::numbers::pi;
constexpr double kHouseMaxSideM = 14.0;    // a larger footprint is a block of flats or offices
constexpr double kBushMaxSideM = 3.0;      // a smaller plant is a bush
constexpr double kTowerClearanceM = 20.0;  // nothing is built this close to a tower's foot
constexpr double kRoadMarginM = 2.0;       // verges between a road and what stands beside it
constexpr int kRoadEvery = 3;              // a road along every third row and column of regions
// A smoke plume's buoyant rise [m/s]: a run's wind leans it by wind speed / rise.
constexpr double kPlumeRiseMps = 3.0;

// Random streams of one seed (world::Rng's `stream`), apart so that, say, a region's fires move
// with the event seed while its houses stay with the layout seed.
constexpr std::uint64_t kDistrictStream = 1;
constexpr std::uint64_t kWindStream = 2;
constexpr std::uint64_t kRegionLayoutStream = 1000;    // + region index
constexpr std::uint64_t kRegionEventStream = 1000000;  // + region index

enum class LandUse { kUrban, kSuburban, kFarmland, kForest, kScrub };

double Between(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.Uniform();
}

template <typename T>
const T& Pick(Rng& rng, const std::vector<T>& v) {
  return v[rng.Below(v.size())];
}

/// A circle already taken on the ground.
struct Taken {
  Eigen::Vector2d centre;
  double radius_m;
};

/// One road line across the map: along x at `offset_m` in y (or along y at `offset_m` in x).
struct RoadLine {
  bool along_x;
  double offset_m;
};

}  // namespace

SceneBuilder::SceneBuilder(AssetLibrary& assets, const std::string& ground_asset)
    : ground_asset_(ground_asset) {
  const Model& ground = assets.LoadModel(ground_asset);
  for (const Material& m : ground.materials) {
    if (m.name.starts_with("ground_") && m.name != "ground_burnt")
      catalog_.ground_materials.push_back(m.name);
  }
  if (catalog_.ground_materials.empty()) {
    throw std::invalid_argument("ground tile " + ground.file.string() +
                                " has no ground_* material");
  }
  std::sort(catalog_.ground_materials.begin(), catalog_.ground_materials.end());
  const auto relative = [&](const std::filesystem::path& file) {
    return file.lexically_relative(assets.dir().lexically_normal()).generic_string();
  };
  std::vector<std::pair<std::string, std::string>> smoke;  // material, texture
  for (const std::string& name : assets.ModelNames()) {
    const Model& model = assets.LoadModel(name);
    for (const Material& m : model.materials) {
      if (m.diffuse_map == nullptr) continue;
      const std::string file = relative(m.diffuse_map->file);
      if (m.name == "fire_ember") catalog_.effects.ember = file;
      if (m.name == "fire_glow") catalog_.effects.glow = file;
      if (m.seg_class == SegClass::kSmoke &&
          std::find_if(smoke.begin(), smoke.end(),
                       [&](const auto& e) { return e.first == m.name; }) == smoke.end()) {
        smoke.emplace_back(m.name, file);
      }
    }
    Footprint f;
    f.half_x_m = std::max(-model.bounds_min.x(), model.bounds_max.x());
    f.half_y_m = std::max(-model.bounds_min.y(), model.bounds_max.y());
    const double long_side = 2.0 * std::max(f.half_x_m, f.half_y_m);
    const double short_side = 2.0 * std::min(f.half_x_m, f.half_y_m);
    switch (model.MainClass()) {
      case SegClass::kBuilding:
        (long_side < kHouseMaxSideM ? catalog_.houses : catalog_.blocks).push_back(name);
        break;
      case SegClass::kTree:
        (long_side < kBushMaxSideM ? catalog_.bushes : catalog_.trees).push_back(name);
        break;
      case SegClass::kRoad:
        // A straight segment is long and narrow; a crossing is square.
        (long_side >= 2.0 * short_side ? catalog_.roads : catalog_.crossings).push_back(name);
        break;
      case SegClass::kVehicle:
        catalog_.vehicles.push_back(name);
        break;
      default:
        continue;  // ground, towers, UAVs, markers, fire and smoke are placed otherwise
    }
    footprints_.emplace_back(name, f);
  }
  std::sort(smoke.begin(), smoke.end());
  for (const auto& [material, file] : smoke) {
    catalog_.smoke_materials.push_back(material);
    catalog_.effects.smoke.push_back(file);
  }
  for (int k = 0;; ++k) {
    const std::string file = "textures/flame_" + std::to_string(k) + ".png";
    if (!std::filesystem::is_regular_file(assets.dir() / file)) break;
    catalog_.effects.flame_frames.push_back(file);
  }
  if (std::filesystem::is_regular_file(assets.dir() / "textures/ground_macro.png")) {
    catalog_.ground_macro = "textures/ground_macro.png";
  }
}

SceneBuilder::Footprint SceneBuilder::FootprintOf(const std::string& model) const {
  const auto it = std::lower_bound(
      footprints_.begin(), footprints_.end(), model,
      [](const auto& entry, const std::string& name) { return entry.first < name; });
  return it != footprints_.end() && it->first == model ? it->second : Footprint{};
}

namespace {

/// The land use's ground material: the first the catalog has of those it wants.
std::string GroundFor(const PropCatalog& catalog, LandUse use, Rng& rng) {
  std::vector<std::string> wanted;
  switch (use) {
    case LandUse::kUrban:
      wanted = {"ground_concrete"};
      break;
    case LandUse::kSuburban:
      wanted = {"ground_grass"};
      break;
    case LandUse::kFarmland:
      wanted = {rng.Uniform() < 0.6 ? "ground_field" : "ground_dry_grass", "ground_grass"};
      break;
    case LandUse::kForest:
      wanted = {"ground_forest_floor", "ground_grass"};
      break;
    case LandUse::kScrub:
      wanted = {rng.Uniform() < 0.5 ? "ground_dirt" : "ground_dry_grass", "ground_grass"};
      break;
  }
  for (const std::string& w : wanted) {
    if (std::binary_search(catalog.ground_materials.begin(), catalog.ground_materials.end(), w))
      return w;
  }
  return catalog.ground_materials.front();
}

/// Districts scattered over the map, each with a land use; a region takes its nearest one's.
std::vector<std::pair<Eigen::Vector2d, LandUse>> PlaceDistricts(const SceneLayout& layout) {
  const world::GridMap& map = layout.map;
  Rng district_rng(layout.layout_seed, kDistrictStream);
  const int districts = std::max(3, map.region_count() / 6);
  std::vector<std::pair<Eigen::Vector2d, LandUse>> centres;
  for (int d = 0; d < districts; ++d) {
    const Eigen::Vector2d at(district_rng.Uniform() * map.size_m,
                             district_rng.Uniform() * map.size_m);
    const double u = district_rng.Uniform();
    const LandUse use = u < 0.15   ? LandUse::kUrban
                        : u < 0.45 ? LandUse::kSuburban
                        : u < 0.70 ? LandUse::kFarmland
                        : u < 0.90 ? LandUse::kForest
                                   : LandUse::kScrub;
    centres.emplace_back(at, use);
  }
  return centres;
}

LandUse NearestUse(const std::vector<std::pair<Eigen::Vector2d, LandUse>>& centres,
                   const Eigen::Vector2d& centre) {
  LandUse use = centres.front().second;
  double best = std::numeric_limits<double>::max();
  for (const auto& [at, u] : centres) {
    if ((at - centre).squaredNorm() < best) {
      best = (at - centre).squaredNorm();
      use = u;
    }
  }
  return use;
}

}  // namespace

struct SceneBuilder::Roads {
  std::vector<RoadLine> lines;
  double length_m = 0.0;      ///< of one road segment, along the road
  double half_width_m = 0.0;  ///< of the road
  bool long_x = true;         ///< the segment model's long side is its x
};

/// One region's props by its land use: roads, crossings, buildings, plants and vehicles, each
/// placed inside the region, off the roads and clear of what is there and of the towers' feet.
class SceneBuilder::Furnisher {
 public:
  Furnisher(const SceneBuilder& builder, const SceneLayout& layout, const Roads& roads, int region,
            Rng& rng, std::vector<PropPlacement>* props)
      : builder_(builder),
        catalog_(builder.catalog_),
        roads_(roads),
        cell_(layout.map.region_size_m()),
        rng_(rng),
        props_(*props) {
    const Eigen::Vector2d centre = layout.map.RegionCentre(region);
    lo_ = centre - Eigen::Vector2d::Constant(0.5 * cell_);
    hi_ = centre + Eigen::Vector2d::Constant(0.5 * cell_);
    // Only a tower within kTowerClearanceM of the region can keep a prop off its foot, and one
    // within that and a lane of a road at its edge a vehicle: the others are left out of the
    // checks, which give the same answers without them. Each of a city's 100 towers checked
    // against every prop of its 10,000 regions was a fifth of building its scene.
    for (const TowerPlacement& t : layout.towers) {
      const Eigen::Vector2d nearest = t.base_xy_m.cwiseMax(lo_).cwiseMin(hi_);
      if ((t.base_xy_m - nearest).norm() < kTowerClearanceM + roads_.half_width_m) {
        near_towers_.push_back(t.base_xy_m);
        taken_.push_back({t.base_xy_m, kTowerClearanceM});
      }
    }
    for (const RoadLine& line : roads_.lines) {
      const double c = line.along_x ? centre.y() : centre.x();
      if (std::abs(line.offset_m - c) < 0.5 * cell_) region_roads_.push_back(line);
    }
  }

  void Furnish(LandUse use) {
    // Road segments end to end, stretched a little so whole segments fill the region.
    for (const RoadLine& line : region_roads_) {
      const int segments = std::max(1, static_cast<int>(std::lround(cell_ / roads_.length_m)));
      const double stretch = cell_ / (segments * roads_.length_m);
      for (int s = 0; s < segments; ++s) {
        const double along = (line.along_x ? lo_.x() : lo_.y()) + (s + 0.5) * cell_ / segments;
        const Eigen::Vector3d p = line.along_x ? Eigen::Vector3d(along, line.offset_m, 0.0)
                                               : Eigen::Vector3d(line.offset_m, along, 0.0);
        const double yaw = (line.along_x == roads_.long_x) ? 0.0 : 0.5 * kPi;
        const Eigen::Vector3d scale =
            roads_.long_x ? Eigen::Vector3d(stretch, 1.0, 1.0) : Eigen::Vector3d(1.0, stretch, 1.0);
        props_.push_back({Pick(rng_, catalog_.roads), p, yaw, scale});
      }
    }
    // A crossing square where an east-west and a north-south road meet in this region.
    if (!catalog_.crossings.empty()) {
      for (const RoadLine& a : region_roads_) {
        for (const RoadLine& b : region_roads_) {
          if (!a.along_x || b.along_x) continue;
          props_.push_back({Pick(rng_, catalog_.crossings), Eigen::Vector3d(b.offset_m, a.offset_m, 0.0),
                            0.0, Eigen::Vector3d::Ones()});
        }
      }
    }
    switch (use) {
      case LandUse::kUrban:
        Urban();
        break;
      case LandUse::kSuburban:
        StreetHouses(0.85);
        Scatter(catalog_.houses, region_roads_.empty() ? 14 : 6, 0.9, 1.1, 1.0);
        Scatter(catalog_.trees, static_cast<int>(25 + rng_.Below(20)), 0.7, 1.3, 0.7);
        Scatter(catalog_.bushes, static_cast<int>(15 + rng_.Below(20)), 0.7, 1.4, 0.8);
        Scatter(catalog_.vehicles, static_cast<int>(2 + rng_.Below(4)), 1.0, 1.0, 1.0);
        RoadTraffic(static_cast<int>(2 + rng_.Below(4)));
        break;
      case LandUse::kFarmland:
        Farmland();
        break;
      case LandUse::kForest:
        Scatter(catalog_.trees, static_cast<int>(90 + rng_.Below(50)), 0.7, 1.4, 0.45);
        Scatter(catalog_.bushes, static_cast<int>(10 + rng_.Below(15)), 0.8, 1.5, 0.6);
        RoadTraffic(static_cast<int>(rng_.Below(2)));
        break;
      case LandUse::kScrub:
        Scatter(catalog_.trees, static_cast<int>(8 + rng_.Below(18)), 0.6, 1.1, 0.6);
        Scatter(catalog_.bushes, static_cast<int>(20 + rng_.Below(30)), 0.6, 1.5, 0.8);
        Scatter(catalog_.houses, static_cast<int>(rng_.Below(2)), 0.9, 1.0, 1.0);
        Scatter(catalog_.vehicles, static_cast<int>(rng_.Below(2)), 1.0, 1.0, 1.0);
        RoadTraffic(static_cast<int>(rng_.Below(3)));
        break;
    }
  }

 private:
  bool ClearOfRoads(const Eigen::Vector2d& p, double radius) const {
    for (const RoadLine& line : region_roads_) {
      const double across = line.along_x ? p.y() : p.x();
      if (std::abs(across - line.offset_m) < roads_.half_width_m + kRoadMarginM + radius) return false;
    }
    return true;
  }

  // Places `model` if its footprint circle (shrunk by `overlap`, 1 for none) is inside the
  // region, off the roads and clear of what is there.
  bool Place(const std::string& model, const Eigen::Vector2d& p, double yaw, double scale,
             double overlap = 1.0) {
    const Footprint f = builder_.FootprintOf(model);
    const double radius = std::hypot(f.half_x_m, f.half_y_m) * scale * overlap;
    if (p.x() - radius < lo_.x() || p.y() - radius < lo_.y() || p.x() + radius > hi_.x() ||
        p.y() + radius > hi_.y() || !ClearOfRoads(p, radius)) {
      return false;
    }
    for (const Taken& t : taken_) {
      if ((t.centre - p).norm() < t.radius_m + radius) return false;
    }
    taken_.push_back({p, radius});
    props_.push_back({model, Eigen::Vector3d(p.x(), p.y(), 0.0), yaw, Eigen::Vector3d::Constant(scale)});
    return true;
  }

  Eigen::Vector2d RandomPoint() {
    return Eigen::Vector2d(Between(rng_, lo_.x(), hi_.x()), Between(rng_, lo_.y(), hi_.y()));
  }

  // Vehicles on the roads, in either lane, facing along it.
  void RoadTraffic(int count) {
    if (catalog_.vehicles.empty()) return;
    for (const RoadLine& line : region_roads_) {
      for (int k = 0; k < count; ++k) {
        const double along =
            Between(rng_, line.along_x ? lo_.x() : lo_.y(), line.along_x ? hi_.x() : hi_.y());
        const bool forward = rng_.Uniform() < 0.5;
        const double lane = (forward ? -0.5 : 0.5) * roads_.half_width_m;
        const Eigen::Vector3d p = line.along_x
                                      ? Eigen::Vector3d(along, line.offset_m + lane, 0.0)
                                      : Eigen::Vector3d(line.offset_m + lane, along, 0.0);
        const double yaw = (line.along_x ? 0.0 : 0.5 * kPi) + (forward ? 0.0 : kPi);
        const std::string& model = Pick(rng_, catalog_.vehicles);
        const bool by_tower =
            std::any_of(near_towers_.begin(), near_towers_.end(), [&](const Eigen::Vector2d& t) {
              return (t - p.head<2>()).norm() < kTowerClearanceM;
            });
        if (!by_tower) props_.push_back({model, p, yaw, Eigen::Vector3d::Ones()});
      }
    }
  }

  void Scatter(const std::vector<std::string>& models, int count, double scale_lo, double scale_hi,
               double overlap) {
    if (models.empty()) return;
    for (int k = 0; k < count; ++k) {
      Place(Pick(rng_, models), RandomPoint(), Between(rng_, 0.0, 2.0 * kPi),
            Between(rng_, scale_lo, scale_hi), overlap);
    }
  }

  // Houses in rows facing the roads, both sides.
  void StreetHouses(double fill) {
    if (catalog_.houses.empty()) return;
    for (const RoadLine& line : region_roads_) {
      for (double side_sign : {-1.0, 1.0}) {
        double along = (line.along_x ? lo_.x() : lo_.y()) + Between(rng_, 4.0, 12.0);
        const double end = line.along_x ? hi_.x() : hi_.y();
        while (along < end) {
          const std::string& model = Pick(rng_, catalog_.houses);
          const Footprint f = builder_.FootprintOf(model);
          const double setback = roads_.half_width_m + kRoadMarginM + 5.0 + f.half_y_m;
          const double across = line.offset_m + side_sign * setback;
          const Eigen::Vector2d p =
              line.along_x ? Eigen::Vector2d(along, across) : Eigen::Vector2d(across, along);
          // The model's +y side faces the road.
          const double yaw = (line.along_x ? 0.0 : -0.5 * kPi) + (side_sign > 0 ? kPi : 0.0);
          if (rng_.Uniform() < fill)
            Place(model, p, yaw + Between(rng_, -0.05, 0.05), Between(rng_, 0.9, 1.1));
          along += 2.0 * f.half_x_m + Between(rng_, 6.0, 14.0);
        }
      }
    }
  }

  void Urban() {
    const std::vector<std::string>& buildings =
        catalog_.blocks.empty() ? catalog_.houses : catalog_.blocks;
    const int grid = 4;
    for (int i = 0; i < grid * grid; ++i) {
      const Eigen::Vector2d p =
          lo_ + cell_ * Eigen::Vector2d((i % grid + 0.5) / grid, (i / grid + 0.5) / grid);
      if (!buildings.empty() && rng_.Uniform() < 0.8) {
        Place(Pick(rng_, buildings), p, 0.5 * kPi * static_cast<double>(rng_.Below(4)),
              Between(rng_, 0.85, 1.1));
      }
    }
    Scatter(catalog_.trees, 6, 0.7, 1.0, 0.6);
    Scatter(catalog_.bushes, 8, 0.8, 1.2, 0.8);
    Scatter(catalog_.vehicles, 6, 1.0, 1.0, 1.0);
    RoadTraffic(static_cast<int>(3 + rng_.Below(6)));
  }

  // A farmstead of a house or two, and a line of trees along one field edge.
  void Farmland() {
    const Eigen::Vector2d yard = RandomPoint();
    const int buildings = static_cast<int>(rng_.Below(3));
    for (int k = 0; k < buildings && !catalog_.houses.empty(); ++k) {
      Place(Pick(rng_, catalog_.houses),
            yard + Eigen::Vector2d(Between(rng_, -15, 15), Between(rng_, -15, 15)),
            Between(rng_, 0.0, 2.0 * kPi), 1.0);
    }
    if (!catalog_.vehicles.empty() && rng_.Uniform() < 0.5) {
      Place(Pick(rng_, catalog_.vehicles),
            yard + Eigen::Vector2d(Between(rng_, -20, 20), Between(rng_, -20, 20)),
            Between(rng_, 0.0, 2.0 * kPi), 1.0);
    }
    if (!catalog_.trees.empty()) {
      const bool along_x = rng_.Uniform() < 0.5;
      const double at = Between(rng_, 8.0, cell_ - 8.0);
      for (double s = 5.0; s < cell_ - 5.0; s += Between(rng_, 5.0, 8.0)) {
        const Eigen::Vector2d p =
            lo_ + (along_x ? Eigen::Vector2d(s, at) : Eigen::Vector2d(at, s));
        Place(Pick(rng_, catalog_.trees), p, Between(rng_, 0.0, 2.0 * kPi),
              Between(rng_, 0.8, 1.2), 0.4);
      }
    }
    RoadTraffic(static_cast<int>(rng_.Below(3)));
  }

  const SceneBuilder& builder_;
  const PropCatalog& catalog_;
  const Roads& roads_;
  const double cell_;
  Rng& rng_;
  std::vector<PropPlacement>& props_;
  Eigen::Vector2d lo_, hi_;
  std::vector<Taken> taken_;
  std::vector<Eigen::Vector2d> near_towers_;
  std::vector<RoadLine> region_roads_;
};

SceneBuilder::Roads SceneBuilder::LayOutRoads(const world::GridMap& map) const {
  // Straight lines along every third row and column of regions, through the centres.
  Roads roads;
  if (catalog_.roads.empty()) return roads;
  const Footprint f = FootprintOf(catalog_.roads.front());
  roads.long_x = f.half_x_m >= f.half_y_m;
  roads.length_m = 2.0 * std::max(f.half_x_m, f.half_y_m);
  roads.half_width_m = std::min(f.half_x_m, f.half_y_m);
  for (int k = 1; k < map.regions_per_side; k += kRoadEvery) {
    roads.lines.push_back({true, (k + 0.5) * map.region_size_m()});
    roads.lines.push_back({false, (k + 0.5) * map.region_size_m()});
  }
  return roads;
}

SceneSpec SceneBuilder::Build(const SceneLayout& layout) const {
  const world::GridMap& map = layout.map;
  if (map.size_m <= 0.0 || map.regions_per_side <= 0) {
    throw std::invalid_argument("scene layout: map of " + std::to_string(map.size_m) + " m and " +
                                std::to_string(map.regions_per_side) + " regions a side");
  }
  if (static_cast<int>(layout.states.size()) != map.region_count()) {
    throw std::invalid_argument("scene layout: " + std::to_string(layout.states.size()) +
                                " region states for a map of " +
                                std::to_string(map.region_count()) + " regions");
  }
  SceneSpec spec;
  spec.map = map;
  spec.ground_asset = ground_asset_;
  spec.towers = layout.towers;
  spec.effects = catalog_.effects;
  spec.ground_macro = catalog_.ground_macro;
  // Land use: districts scattered over the map, each region taking its nearest district's use,
  // so towns, fields and forests come in patches larger than a region.
  const auto districts = PlaceDistricts(layout);
  const Roads roads = LayOutRoads(map);
  spec.regions.resize(map.region_count());
  for (int r = 0; r < map.region_count(); ++r) {
    Rng rng(layout.layout_seed, kRegionLayoutStream + static_cast<std::uint64_t>(r));
    const LandUse use = NearestUse(districts, map.RegionCentre(r));
    spec.regions[r].ground_material = GroundFor(catalog_, use, rng);
    spec.regions[r].state = layout.states[r];
    Furnisher(*this, layout, roads, r, rng, &spec.props).Furnish(use);
  }
  AddFiresAndSmoke(layout, &spec);
  return spec;
}

/// The wind of one epoch's scene: which way plumes drift, and how far per metre of rise.
struct SceneBuilder::Wind {
  Eigen::Vector2d downwind;
  double lean;  ///< horizontal drift per metre of rise
};

/// One burning or smoking region's fires and plumes, drawn from its own stream of the event seed.
class SceneBuilder::RegionEffects {
 public:
  RegionEffects(const SceneBuilder& builder, const SceneLayout& layout, const Wind& wind, int region,
                SceneSpec* spec)
      : catalog_(builder.catalog_),
        wind_(wind),
        cell_(layout.map.region_size_m()),
        lo_(layout.map.RegionCentre(region) - Eigen::Vector2d::Constant(0.5 * cell_)),
        rng_(layout.event_seed, kRegionEventStream + static_cast<std::uint64_t>(region)),
        spec_(*spec) {}

  void Fires() {
    const double u = rng_.Uniform();
    const int clusters = u < 0.45 ? 1 : u < 0.75 ? 2 : u < 0.92 ? 3 : 4;
    for (int c = 0; c < clusters; ++c) {
      FireSpec fire;
      // From spot fires to fronts: radius 5 m to 25 m, more often small. Under 5 m a fire is a
      // couple of pixels of a 64 px frame from 100 m and can no longer be told from a red roof.
      fire.radius_m = 5.0 + 20.0 * std::pow(rng_.Uniform(), 1.3);
      const Eigen::Vector2d at = Spot(fire.radius_m);
      fire.centre_m = Eigen::Vector3d(at.x(), at.y(), 0.0);
      fire.glow = Between(rng_, 1.0, 1.5);
      // A flame per 3 m^2 of burning ground, within limits that keep a fire's cost bounded.
      const int flames =
          std::clamp(static_cast<int>(kPi * fire.radius_m * fire.radius_m / 3.0), 8, 160);
      double mean_height = 0.0;
      for (int k = 0; k < flames; ++k) {
        Flame flame;
        const double a = Between(rng_, 0.0, 2.0 * kPi),
                     d = 0.9 * fire.radius_m * std::sqrt(rng_.Uniform());
        flame.base_m = fire.centre_m + Eigen::Vector3d(d * std::cos(a), d * std::sin(a), 0.0);
        // Bigger fires burn taller: about 3.5 m for a 5 m fire, 6.5 m for a 25 m one.
        flame.height_m = (1.5 + 0.5 * std::pow(fire.radius_m, 0.7)) * Between(rng_, 0.7, 1.4);
        flame.width_m = flame.height_m * Between(rng_, 0.5, 0.8);
        flame.phase = rng_.Uniform();
        mean_height += flame.height_m / flames;
        fire.flames.push_back(flame);
      }
      // Smoke over most fires, thin where it leaves the flames and carried off wind_.downwind, so a
      // camera above still sees the fire.
      if (rng_.Uniform() < 0.85) {
        Plume(fire.centre_m + Eigen::Vector3d(0, 0, 1.5 * mean_height),
              std::max(2.0, 0.5 * fire.radius_m), Between(rng_, 20.0, 45.0),
              SmokeTexture({"smoke_dark", "smoke_brown", "smoke_grey"}), Between(rng_, 0.6, 0.9),
              wind_.lean + 0.3, 0.35);
      }
      spec_.fires.push_back(std::move(fire));
    }
  }

  void Smoke() {
    // Columns of smoke from smouldering spots, and low trails of it drifting over the ground.
    const int columns = 2 + static_cast<int>(rng_.Below(3));
    const int trails = static_cast<int>(rng_.Below(3));
    for (int k = 0; k < columns + trails; ++k) {
      const bool trail = k >= columns;
      const double base_radius = Between(rng_, 6.0, 14.0);
      const Eigen::Vector2d at = Spot(base_radius);
      // Smouldering ground under some columns: scorched, no flames, no glow.
      if (!trail && rng_.Uniform() < 0.5) {
        FireSpec embers;
        embers.centre_m = Eigen::Vector3d(at.x(), at.y(), 0.0);
        embers.radius_m = base_radius;
        embers.glow = 0.0;
        spec_.fires.push_back(embers);
      }
      const int texture =
          SmokeTexture({"smoke_white", "smoke_grey", "smoke_brown", "smoke_dark"});
      if (trail) {
        // A trail rises 6 to 15 m while it drifts 4 to 8 times as far.
        Plume(Eigen::Vector3d(at.x(), at.y(), 0.5), base_radius, Between(rng_, 6.0, 15.0), texture,
              Between(rng_, 0.75, 1.0), Between(rng_, 4.0, 8.0), 0.1);
      } else {
        Plume(Eigen::Vector3d(at.x(), at.y(), 0.5), base_radius, Between(rng_, 20.0, 50.0),
              texture, Between(rng_, 0.85, 1.0), wind_.lean, 0.08);
      }
    }
  }

 private:
  // A spot in the region `margin` in from its sides; now and then hard against one side, so
  // some fires and plumes sit at the edge of a frame centred on the region.
  Eigen::Vector2d Spot(double margin) {
    Eigen::Vector2d p(Between(rng_, margin, cell_ - margin), Between(rng_, margin, cell_ - margin));
    if (rng_.Uniform() < 0.3) {
      const int axis = static_cast<int>(rng_.Below(2));
      p[axis] = rng_.Uniform() < 0.5 ? Between(rng_, 0.0, 6.0) : cell_ - Between(rng_, 0.0, 6.0);
    }
    return Eigen::Vector2d(lo_ + p);
  }

  // A puff texture among those whose material is one of `wanted` (any, if none is).
  int SmokeTexture(std::initializer_list<std::string_view> wanted) {
    std::vector<int> choices;
    for (std::size_t k = 0; k < catalog_.smoke_materials.size(); ++k) {
      for (std::string_view w : wanted) {
        if (catalog_.smoke_materials[k] == w) choices.push_back(static_cast<int>(k));
      }
    }
    if (choices.empty()) {
      return catalog_.smoke_materials.empty()
                 ? 0
                 : static_cast<int>(rng_.Below(catalog_.smoke_materials.size()));
    }
    return Pick(rng_, choices);
  }

  void Plume(const Eigen::Vector3d& source, double base_radius, double height, int texture, double opacity,
             double drift_per_m, double fade_in) {
    SmokePlume p;
    p.fade_in = fade_in;
    p.source_m = source;
    p.base_radius_m = base_radius;
    p.top_radius_m = 2.0 * base_radius + Between(rng_, 6.0, 14.0);
    p.height_m = height;
    p.drift_m = wind_.downwind * (drift_per_m * height);
    p.texture = texture;
    // Tinted within 8% of the texture's colour, so no two plumes are quite the same grey.
    p.tint = Eigen::Vector3f(static_cast<float>(Between(rng_, 0.92, 1.08)),
                             static_cast<float>(Between(rng_, 0.92, 1.08)),
                             static_cast<float>(Between(rng_, 0.92, 1.08)));
    p.opacity = opacity;
    // Enough puffs that they overlap into one dense plume (a lone puff of the white texture
    // covers at most 55 %); every puff costs its area in fill.
    p.puffs = static_cast<int>(14 + std::min(16.0, base_radius));
    p.rise_mps = Between(rng_, 1.0, 3.0);
    p.phase = rng_.Uniform();
    spec_.smoke.push_back(p);
  }

  const PropCatalog& catalog_;
  const Wind& wind_;
  const double cell_;
  const Eigen::Vector2d lo_;
  Rng rng_;
  SceneSpec& spec_;
};

void SceneBuilder::AddFiresAndSmoke(const SceneLayout& layout, SceneSpec* scene) const {
  Wind wind;
  if (layout.wind_xy_mps.isZero(0.0)) {
    Rng wind_rng(layout.event_seed, kWindStream);
    const double wind_dir = Between(wind_rng, 0.0, 2.0 * kPi);
    // Horizontal drift of a plume per metre of rise: a light breeze bends it by 15 deg, a fresh
    // one by 45 deg.
    const double lean = std::tan(Between(wind_rng, 15.0, 45.0) * kPi / 180.0);
    wind = {Eigen::Vector2d(std::cos(wind_dir), std::sin(wind_dir)), lean};
  } else {
    // The run's wind: a plume drifts downwind at the wind's speed as it rises at
    // kPlumeRiseMps, within 5 and 70 deg of the vertical.
    const double speed = layout.wind_xy_mps.norm();
    wind = {layout.wind_xy_mps / speed, std::clamp(speed / kPlumeRiseMps, std::tan(5.0 * kPi / 180.0),
                                                   std::tan(70.0 * kPi / 180.0))};
  }
  for (int r = 0; r < layout.map.region_count(); ++r) {
    const RegionState state = layout.states[r];
    if (state == RegionState::kDefault) continue;
    RegionEffects effects(*this, layout, wind, r, scene);
    if (state == RegionState::kFire) {
      effects.Fires();
    } else {
      effects.Smoke();
    }
  }
}

}  // namespace uavsim::render
