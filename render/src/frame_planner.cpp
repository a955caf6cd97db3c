#include "frame_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "uavsim/world/random.h"

namespace uavsim::render {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kFlameFps = 12.0;  // flame frames shown per second: a flicker, not a blur
// Sizes relative to a fire's radius, as the assets' fire models have them: embers 1.15 times the
// burning patch, glow 1.8 times.
constexpr double kEmberScale = 1.15;
constexpr double kGlowScale = 1.8;
constexpr double kFlameLeap = 0.12;  // flames grow and shrink by this fraction as they flicker
// Heights above the ground of what lies flat on it, clear of depth fighting at 100 m with a 24-bit
// depth buffer and a 0.5 m near plane (1.2 mm a step), as the assets lay their roads (2 and 3 cm).
constexpr double kEmberLiftM = 0.04;
constexpr double kGlowLiftM = 0.05;
// A puff this faint changes no pixel by more than a few steps of 8-bit colour, yet fills as much
// as any: it is left out.
constexpr double kFaintestPuff = 0.04;
// Smoke's level of detail: where a plume's neighbouring puffs are closer on screen than the
// camera's `smoke_merge_px`, each run of smoke_merge_px / spacing of them (kMostMerged at most) is
// drawn as one puff at the run's mean place, size and opacity, which the sprite shader lets
// through as that many layers would, one behind the other. From 100 m a plume's puffs are 2-5
// pixels apart, so the dataset's 2 pixels merge none; from the video's overview, a kilometre off,
// they are 1-2.5 pixels apart and every pixel of a plume lies under 10-20 puffs, whose blended
// fill is the dearest part of the frame (llvmpipe, ~17 ns a pixel).
constexpr int kMostMerged = 8;
// Level of detail: an instance whose bounding sphere projects to a radius under 8 pixels is drawn
// from its coarse model (derived_meshes.h), under 4 pixels from its tiny one.
constexpr double kCoarseBelowPx = 8.0;
constexpr double kTinyBelowPx = 4.0;

/// Where puff `i` of plume `p` is at time `t_s`, how big, turned and opaque.
struct PuffPlace {
  double rise = 0.0;  ///< height fraction along the plume, in [0, 1)
  Eigen::Vector3d centre;
  double radius = 0.0;
  double spin = 0.0;
  double opacity = 0.0;
};
PuffPlace PlaceOf(const SmokePlume& plume, std::size_t p, int i, double t_s) {
  const std::uint64_t key = (static_cast<std::uint64_t>(p) << 20) ^ static_cast<std::uint64_t>(i);
  const double u =
      static_cast<double>(i) / plume.puffs + plume.phase + t_s * plume.rise_mps / plume.height_m;
  const double s = u - std::floor(u);  // height fraction along the plume, in [0, 1)
  PuffPlace at;
  at.rise = s;
  at.radius = plume.base_radius_m + (plume.top_radius_m - plume.base_radius_m) * std::sqrt(s);
  const Eigen::Vector3d jitter(world::Hash01(4 * key) - 0.5, world::Hash01(4 * key + 1) - 0.5, 0.0);
  at.centre = plume.source_m +
              Eigen::Vector3d(plume.drift_m.x() * s, plume.drift_m.y() * s, s * plume.height_m) +
              jitter * (0.8 * at.radius) + Eigen::Vector3d(0, 0, 0.5 * at.radius);
  // Fades in over the plume's first rise and out towards the top.
  at.opacity = plume.opacity * std::min(1.0, s / plume.fade_in) * (1.0 - s) * (1.0 - s);
  at.spin = kTwoPi * world::Hash01(4 * key + 2) + 0.1 * t_s * (world::Hash01(4 * key + 3) - 0.5);
  return at;
}

void PushSprite(const Eigen::Vector3d& centre, double half_h, double half_w, double rotation, double layer,
                double opacity, const Eigen::Vector3f& tint, std::vector<float>* sprites) {
  const float v[kSpriteFloats] = {static_cast<float>(centre.x()),
                                  static_cast<float>(centre.y()),
                                  static_cast<float>(centre.z()),
                                  static_cast<float>(half_h),
                                  static_cast<float>(half_w),
                                  static_cast<float>(rotation),
                                  static_cast<float>(layer),
                                  static_cast<float>(opacity),
                                  tint.x(),
                                  tint.y(),
                                  tint.z(),
                                  0.0f};
  sprites->insert(sprites->end(), v, v + kSpriteFloats);
}

}  // namespace

void FramePlanner::Clear() {
  meshes_.clear();
  instances_.clear();
  cells_.clear();
  uav_mesh_ = -1;
  fires_.clear();
  fire_bounds_.clear();
  plumes_.clear();
  plume_bounds_.clear();
}

int FramePlanner::AddMesh(const MeshInfo& mesh) {
  meshes_.push_back(mesh);
  return static_cast<int>(meshes_.size()) - 1;
}

Instance FramePlanner::MakeInstance(int mesh, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q,
                                    const Eigen::Vector3d& scale) const {
  const MeshInfo& m = meshes_[static_cast<std::size_t>(mesh)];
  Instance i;
  i.mesh = mesh;
  i.data = {static_cast<float>(p_W.x()),   static_cast<float>(p_W.y()),
            static_cast<float>(p_W.z()),   0.0f,
            static_cast<float>(q.x()),     static_cast<float>(q.y()),
            static_cast<float>(q.z()),     static_cast<float>(q.w()),
            static_cast<float>(scale.x()), static_cast<float>(scale.y()),
            static_cast<float>(scale.z()), 0.0f};
  i.centre_W = (p_W + q * scale.cwiseProduct(m.sphere_centre.cast<double>())).cast<float>();
  i.radius_m = static_cast<float>(m.sphere_radius_m * scale.cwiseAbs().maxCoeff());
  return i;
}

void FramePlanner::SetInstances(const world::GridMap& map, const std::vector<Instance>& instances) {
  const double cell_m = map.region_size_m();
  const int side = map.regions_per_side;
  cells_.assign(map.region_count(), Cell{});
  std::vector<int> cell_of(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const int ix = std::clamp(static_cast<int>(std::floor(instances[i].data[0] / cell_m)), 0, side - 1);
    const int iy = std::clamp(static_cast<int>(std::floor(instances[i].data[1] / cell_m)), 0, side - 1);
    cell_of[i] = iy * side + ix;
    ++cells_[cell_of[i]].count;
  }
  for (std::size_t c = 1; c < cells_.size(); ++c) cells_[c].first = cells_[c - 1].first + cells_[c - 1].count;
  instances_.resize(instances.size());
  std::vector<int> fill(cells_.size(), 0);
  for (Cell& c : cells_) {
    c.lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    c.hi = -c.lo;
  }
  for (std::size_t i = 0; i < instances.size(); ++i) {
    Cell& c = cells_[cell_of[i]];
    instances_[c.first + fill[cell_of[i]]++] = instances[i];
    const Eigen::Vector3f r = Eigen::Vector3f::Constant(instances[i].radius_m);
    c.lo = c.lo.cwiseMin(instances[i].centre_W - r);
    c.hi = c.hi.cwiseMax(instances[i].centre_W + r);
  }
}

EffectCounts FramePlanner::SetEffects(const std::vector<FireSpec>& fires, const std::vector<SmokePlume>& smoke,
                                      std::size_t smoke_textures) {
  fires_ = fires;
  fire_bounds_.clear();
  EffectCounts counts;
  for (const FireSpec& f : fires_) {
    double top = 0.0;
    for (const Flame& flame : f.flames) top = std::max(top, flame.height_m);
    const double reach = std::max(kGlowScale * f.radius_m, f.radius_m + (1.0 + kFlameLeap) * top);
    fire_bounds_.push_back({f.centre_m.cast<float>(), static_cast<float>(reach + 1.0)});
    counts.sprites += f.flames.size() + 2;
  }
  plumes_ = smoke;
  plume_bounds_.clear();
  for (const SmokePlume& p : plumes_) {
    if (p.texture < 0 || p.texture >= static_cast<int>(smoke_textures)) {
      throw std::invalid_argument("smoke plume texture " + std::to_string(p.texture) + " of " +
                                  std::to_string(smoke_textures) + " smoke textures");
    }
    const Eigen::Vector3d mid = p.source_m + 0.5 * Eigen::Vector3d(p.drift_m.x(), p.drift_m.y(), p.height_m);
    const double reach = 0.5 * std::hypot(p.height_m, p.drift_m.norm()) + 1.5 * p.top_radius_m;
    plume_bounds_.push_back({mid.cast<float>(), static_cast<float>(reach)});
    counts.puffs += static_cast<std::size_t>(std::max(p.puffs, 0));
  }
  counts.sprites += counts.puffs;
  return counts;
}

void FramePlanner::Reserve(const EffectCounts& counts, DrawList* list) const {
  list->visible.assign(meshes_.size(), {});
  std::vector<std::size_t> per_mesh(meshes_.size(), 0);
  for (const Instance& i : instances_) {
    ++per_mesh[i.mesh];
    if (meshes_[i.mesh].coarse >= 0) ++per_mesh[meshes_[i.mesh].coarse];
    if (meshes_[i.mesh].tiny >= 0) ++per_mesh[meshes_[i.mesh].tiny];
  }
  for (std::size_t m = 0; m < meshes_.size(); ++m) list->visible[m].reserve(per_mesh[m]);
  list->mesh_offsets.assign(meshes_.size(), 0);
  list->uavs.reserve(kUavHeadroom);
  list->instances.reserve(max_instances() * kInstanceFloats);
  list->puffs.reserve(counts.puffs);
  list->sprites.reserve(counts.sprites * kSpriteFloats);
}

void FramePlanner::Plan(const SceneSnapshot& snapshot, const CameraView& view, DrawList* list) const {
  list->view_proj = ProjectionMatrix(view.spec) * ViewMatrix(view.pose);
  const Frustum frustum(list->view_proj);
  list->instances_drawn = 0;
  list->instances_culled = 0;
  list->visible.resize(meshes_.size());
  list->mesh_offsets.resize(meshes_.size());
  CullInstances(view, frustum, list);
  CullUavs(snapshot, view, frustum, list);
  StageInstances(list);

  const Eigen::Vector3d forward = view.pose.q_WC * Eigen::Vector3d::UnitZ();
  list->cam_right = view.pose.q_WC * Eigen::Vector3d::UnitX();
  list->cam_up = view.pose.q_WC * -Eigen::Vector3d::UnitY();
  // Flames stand up: seen from the side they are upright (about the vertical), seen from above
  // they face the camera, in between they lean.
  const double from_above = std::abs(forward.z());
  list->flame_up = (from_above * list->cam_up + (1.0 - from_above) * Eigen::Vector3d::UnitZ()).normalized();
  list->sprites.clear();
  StageFires(snapshot.t_s, frustum, list);
  StageSmoke(snapshot.t_s, view, frustum, list);
}

void FramePlanner::CullInstances(const CameraView& view, const Frustum& frustum, DrawList* list) const {
  // Cull: whole regions first, then each instance's bounding sphere; pick each visible
  // instance's level of detail from its size on screen.
  for (std::vector<int>& v : list->visible) v.clear();
  const Eigen::Vector3f eye_W = view.pose.p_WC.cast<float>();
  const Eigen::Vector3f forward_W = (view.pose.q_WC * Eigen::Vector3d::UnitZ()).cast<float>();
  const float focal_px = static_cast<float>(view.spec.focal_px());
  for (const Cell& c : cells_) {
    if (c.count == 0) continue;
    if (!frustum.BoxVisible(c.lo, c.hi)) {
      list->instances_culled += c.count;
      continue;
    }
    for (int i = c.first; i < c.first + c.count; ++i) {
      const Instance& inst = instances_[i];
      if (!frustum.SphereVisible(inst.centre_W, inst.radius_m)) {
        ++list->instances_culled;
        continue;
      }
      const MeshInfo& mesh = meshes_[inst.mesh];
      const float depth_m = (inst.centre_W - eye_W).dot(forward_W);
      const float radius_px_m = inst.radius_m * focal_px;  // its radius in pixels, times depth_m
      int drawn = view.spec.coarse_ground && mesh.coarse_ground >= 0 ? mesh.coarse_ground : inst.mesh;
      if (depth_m > 0.0f && mesh.coarse >= 0 && radius_px_m < kCoarseBelowPx * depth_m) {
        drawn = mesh.tiny >= 0 && radius_px_m < kTinyBelowPx * depth_m ? mesh.tiny : mesh.coarse;
      }
      list->visible[drawn].push_back(i);
    }
  }
}

void FramePlanner::CullUavs(const SceneSnapshot& snapshot, const CameraView& view, const Frustum& frustum,
                            DrawList* list) const {
  list->uavs.clear();
  if (!snapshot.uavs.empty() && uav_mesh_ < 0) {
    throw std::invalid_argument("snapshot has UAVs but the assets have no UAV model");
  }
  for (std::size_t j = 0; j < snapshot.uavs.size(); ++j) {
    if (static_cast<int>(j) == view.hidden_uav) continue;
    const UavPose& u = snapshot.uavs[j];
    const Instance inst = MakeInstance(uav_mesh_, u.p_W, u.q_WB.normalized(), Eigen::Vector3d::Ones());
    if (frustum.SphereVisible(inst.centre_W, inst.radius_m)) {
      list->uavs.push_back(inst);
    } else {
      ++list->instances_culled;
    }
  }
  list->instances_drawn = static_cast<int>(list->uavs.size());
  for (const std::vector<int>& v : list->visible) list->instances_drawn += static_cast<int>(v.size());
}

void FramePlanner::StageInstances(DrawList* list) const {
  list->instances.clear();
  std::size_t staged = 0;
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    list->mesh_offsets[m] = staged;
    for (int i : list->visible[m]) {
      list->instances.insert(list->instances.end(), instances_[i].data.begin(), instances_[i].data.end());
    }
    staged += list->visible[m].size();
    if (static_cast<int>(m) == uav_mesh_) {
      for (const Instance& inst : list->uavs) list->instances.insert(list->instances.end(), inst.data.begin(), inst.data.end());
      staged += list->uavs.size();
    }
  }
}

void FramePlanner::StageFires(double t, const Frustum& frustum, DrawList* list) const {
  // Embers and glows: decals on the ground, turned a fixed way per fire.
  list->embers = list->glows = list->flames = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t f = 0; f < fires_.size(); ++f) {
      const FireSpec& fire = fires_[f];
      if (fire.glow <= 0.0 || !frustum.SphereVisible(fire_bounds_[f].centre_W, fire_bounds_[f].radius_m)) continue;
      const double turn = kTwoPi * world::Hash01(f + 7);
      if (pass == 0) {
        const double half = kEmberScale * fire.radius_m;
        PushSprite(fire.centre_m + Eigen::Vector3d(0, 0, kEmberLiftM), half, half, turn, layers_.ember,
                   std::min(1.0, fire.glow), Eigen::Vector3f::Ones(), &list->sprites);
        ++list->embers;
      } else {
        const double flicker = 0.85 + 0.15 * std::sin(kTwoPi * (1.3 * t + world::Hash01(f + 11)));
        const double half = kGlowScale * fire.radius_m;
        PushSprite(fire.centre_m + Eigen::Vector3d(0, 0, kGlowLiftM), half, half, turn, layers_.glow,
                   fire.glow * flicker, Eigen::Vector3f::Ones(), &list->sprites);
        ++list->glows;
      }
    }
  }
  // Flames: a frame of the animation each, flickering in height, standing on their base.
  for (std::size_t f = 0; f < fires_.size(); ++f) {
    if (fires_[f].flames.empty() || !frustum.SphereVisible(fire_bounds_[f].centre_W, fire_bounds_[f].radius_m)) {
      continue;
    }
    for (const Flame& flame : fires_[f].flames) {
      const double h = flame.height_m * (1.0 + kFlameLeap * std::sin(kTwoPi * (1.7 * t + flame.phase)));
      const double frame = std::floor(t * kFlameFps + flame.phase * layers_.flames);
      const double layer = frame - layers_.flames * std::floor(frame / layers_.flames);
      PushSprite(flame.base_m + 0.5 * h * list->flame_up, 0.5 * h, 0.5 * flame.width_m, 0.0, layer, 1.0,
                 Eigen::Vector3f::Ones(), &list->sprites);
      ++list->flames;
    }
  }
}

void FramePlanner::StageSmoke(double t, const CameraView& view, const Frustum& frustum, DrawList* list) const {
  const Eigen::Vector3d forward = view.pose.q_WC * Eigen::Vector3d::UnitZ();
  // Smoke: puffs climb from the source to the top, widening, drifting and fading; drawn back to
  // front.
  list->puffs.clear();
  const double focal_px = view.spec.focal_px();
  for (std::size_t p = 0; p < plumes_.size(); ++p) {
    const SmokePlume& plume = plumes_[p];
    if (plume.puffs <= 0 || !frustum.SphereVisible(plume_bounds_[p].centre_W, plume_bounds_[p].radius_m)) {
      continue;
    }
    // Level of detail (smoke_merge_px): runs of `merged` puffs drawn as one.
    const double depth_m = (plume_bounds_[p].centre_W.cast<double>() - view.pose.p_WC).dot(forward);
    const double spacing_px = std::hypot(plume.height_m, plume.drift_m.norm()) / plume.puffs * focal_px / depth_m;
    const double merge_px = view.spec.smoke_merge_px;
    const int merged =
        depth_m > 0.0 && spacing_px < merge_px ? std::clamp(static_cast<int>(merge_px / spacing_px), 1, kMostMerged) : 1;
    for (int i = 0; i < plume.puffs;) {
      PuffPlace at = PlaceOf(plume, p, i, t);
      int next = i + 1;
      // A run ends where the plume wraps round, from its top puff to its bottom one.
      for (double rise = at.rise; next < std::min(i + merged, plume.puffs); ++next) {
        const PuffPlace more = PlaceOf(plume, p, next, t);
        if (more.rise < rise) break;
        rise = more.rise;
        at.opacity += more.opacity;
        at.centre += more.centre;
        at.radius += more.radius;
      }
      // The run as one puff of its mean place, size and opacity, standing for `run` layers.
      const int run = next - i;
      at.opacity /= run;
      at.centre /= run;
      at.radius /= run;
      i = next;
      if (1.0 - std::pow(1.0 - at.opacity, run) < kFaintestPuff) continue;
      Puff puff;
      puff.depth_m = static_cast<float>((at.centre - view.pose.p_WC).dot(forward));
      puff.data = {static_cast<float>(at.centre.x()),
                   static_cast<float>(at.centre.y()),
                   static_cast<float>(at.centre.z()),
                   static_cast<float>(at.radius),
                   static_cast<float>(at.radius),
                   static_cast<float>(at.spin),
                   static_cast<float>(layers_.first_smoke + plume.texture),
                   static_cast<float>(at.opacity),
                   plume.tint.x(),
                   plume.tint.y(),
                   plume.tint.z(),
                   static_cast<float>(run)};
      list->puffs.push_back(puff);
    }
  }
  std::sort(list->puffs.begin(), list->puffs.end(), [](const Puff& a, const Puff& b) { return a.depth_m > b.depth_m; });
  for (const Puff& puff : list->puffs) list->sprites.insert(list->sprites.end(), puff.data.begin(), puff.data.end());
}

}  // namespace uavsim::render
