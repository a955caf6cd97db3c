// The renderer's CPU stage (docs/rendering.md, "Two stages"): a scene's instances sorted into a
// cell per region, its fires and smoke, and for each frame the draw lists a camera sees:
// instances culled against the view frustum, each at its level of detail, the UAVs in view, and
// the sprites of fire and smoke, smoke back to front. Plain data only: the GL stage (gl_scene.h)
// uploads and draws what a DrawList holds, and tests/render/frame_planner_test.cpp runs this
// stage without GL.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "frustum.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene.h"
#include "uavsim/world/grid_map.h"

namespace uavsim::render {

/// Draw order: props before the ground, so the ground they cover fails the early depth test.
/// Nothing is offset in depth (that would bias depth images of oblique views): what lies on
/// the ground is lifted a little instead.
enum class Layer { kProp = 0, kGround = 1 };

/// A mesh as the CPU stage sees it: its layer, its levels of detail and its bounding sphere.
struct MeshInfo {
  Layer layer = Layer::kProp;
  int coarse = -1;         ///< the mesh drawn instead when an instance covers a few pixels, or -1
  int tiny = -1;           ///< the mesh drawn instead when it covers fewer still, or -1
  int coarse_ground = -1;  ///< ground: the mesh drawn instead for CameraSpec::coarse_ground
  Eigen::Vector3f sphere_centre = Eigen::Vector3f::Zero();  ///< model frame [m]
  float sphere_radius_m = 0.0f;
};

inline constexpr int kInstanceFloats = 12;  ///< position + pad, quaternion, scale + pad
struct Instance {
  std::array<float, kInstanceFloats> data{};
  Eigen::Vector3f centre_W = Eigen::Vector3f::Zero();  ///< bounding sphere [m]
  float radius_m = 0.0f;
  int mesh = 0;
};

inline constexpr int kSpriteFloats = 12;  ///< centre + half height, shape, tint
/// A smoke puff of a frame: its sprite and its depth along the optical axis, for the order.
struct Puff {
  float depth_m = 0.0f;
  std::array<float, kSpriteFloats> data{};
};

/// Where the effects' textures are in the GL stage's texture array: the flame frames from
/// layer 0, then the ember, the glow and the smoke textures.
struct EffectLayers {
  int flames = 0;  ///< flame frames
  int ember = 0;
  int glow = 0;
  int first_smoke = 0;
};

/// Sprites and smoke puffs a scene's effects draw at most.
struct EffectCounts {
  std::size_t sprites = 0;
  std::size_t puffs = 0;
};

/// One frame's draw lists.
struct DrawList {
  Eigen::Matrix4d view_proj = Eigen::Matrix4d::Identity();
  std::vector<std::vector<int>> visible;  ///< per mesh drawn: indices into the scene's instances
  std::vector<Instance> uavs;             ///< the UAVs in view, drawn with the UAV mesh
  /// Every instance drawn, kInstanceFloats each, grouped by mesh in mesh order (the UAVs with the
  /// UAV mesh): one upload.
  std::vector<float> instances;
  std::vector<std::size_t> mesh_offsets;  ///< each mesh's first record in `instances`
  /// Embers, glows, flames, then the smoke's puffs back to front, kSpriteFloats each.
  std::vector<float> sprites;
  std::vector<Puff> puffs;  ///< the smoke's puffs, back to front
  int embers = 0;
  int glows = 0;
  int flames = 0;
  /// The sprites' axes in the world: the camera's right and up, and the flames' up.
  Eigen::Vector3d cam_right = Eigen::Vector3d::UnitX();
  Eigen::Vector3d cam_up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d flame_up = Eigen::Vector3d::UnitZ();
  int instances_drawn = 0;
  int instances_culled = 0;

  int sprite_count() const { return embers + glows + flames + static_cast<int>(puffs.size()); }
};

class FramePlanner {
 public:
  /// UAV instances a frame's lists hold before they must grow.
  static constexpr int kUavHeadroom = 64;

  /// Forgets the scene: no meshes, instances or effects.
  void Clear();
  /// Registers a mesh; returns its index, the GL stage's index of it too.
  int AddMesh(const MeshInfo& mesh);
  MeshInfo& mesh(int index) { return meshes_[static_cast<std::size_t>(index)]; }
  const std::vector<MeshInfo>& meshes() const { return meshes_; }
  /// An instance of `mesh` placed at p_W, turned by q and scaled per axis.
  Instance MakeInstance(int mesh, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q,
                        const Eigen::Vector3d& scale) const;
  /// The scene's static instances, sorted into a cell for each region of `map`: the region under
  /// an instance's origin, clamped to the map.
  void SetInstances(const world::GridMap& map, const std::vector<Instance>& instances);
  /// The mesh a snapshot's UAVs are drawn with, or -1 when the assets have none.
  void SetUavMesh(int mesh) { uav_mesh_ = mesh; }
  int uav_mesh() const { return uav_mesh_; }
  /// The scene's fires and smoke with their bounding spheres. Throws std::invalid_argument for a
  /// plume whose texture is not one of `smoke_textures`.
  EffectCounts SetEffects(const std::vector<FireSpec>& fires, const std::vector<SmokePlume>& smoke,
                          std::size_t smoke_textures);
  void SetEffectLayers(const EffectLayers& layers) { layers_ = layers; }
  bool has_effects() const { return !fires_.empty() || !plumes_.empty(); }
  /// The most instances a frame of the scene draws, with kUavHeadroom UAVs.
  std::size_t max_instances() const { return instances_.size() + kUavHeadroom; }
  const std::vector<Instance>& instances() const { return instances_; }

  /// Sizes `list` for the scene's frames, so that they allocate nothing.
  void Reserve(const EffectCounts& counts, DrawList* list) const;
  /// The draw lists of `snapshot` seen from `view`. Throws std::invalid_argument for a snapshot
  /// with UAVs when there is no UAV mesh.
  void Plan(const SceneSnapshot& snapshot, const CameraView& view, DrawList* list) const;

 private:
  /// A region's instances, contiguous in instances_, with a box around all their spheres.
  struct Cell {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero();
    Eigen::Vector3f hi = Eigen::Vector3f::Zero();
    int first = 0;
    int count = 0;
  };
  struct Bounds {
    Eigen::Vector3f centre_W = Eigen::Vector3f::Zero();
    float radius_m = 0.0f;
  };
  void CullInstances(const CameraView& view, const Frustum& frustum, DrawList* list) const;
  void CullUavs(const SceneSnapshot& snapshot, const CameraView& view, const Frustum& frustum,
                DrawList* list) const;
  void StageInstances(DrawList* list) const;
  void StageFires(double t, const Frustum& frustum, DrawList* list) const;
  void StageSmoke(double t, const CameraView& view, const Frustum& frustum, DrawList* list) const;

  std::vector<MeshInfo> meshes_;
  std::vector<Instance> instances_;  ///< static, sorted by cell
  std::vector<Cell> cells_;
  int uav_mesh_ = -1;
  std::vector<FireSpec> fires_;
  std::vector<Bounds> fire_bounds_;
  std::vector<SmokePlume> plumes_;
  std::vector<Bounds> plume_bounds_;
  EffectLayers layers_;
};

}  // namespace uavsim::render
