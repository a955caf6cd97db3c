// Drawing: the scene's static geometry in a few GPU buffers, culled per prop against the view
// frustum every frame and drawn instanced, then flames, glows and smoke as sprites.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "gl.h"
#include "frustum.h"
#include "gl_program.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene.h"

namespace uavsim::render {

/// Needs a current GL context for its whole life.
class GlScene {
 public:
  explicit GlScene(AssetLibrary& assets);
  ~GlScene();
  GlScene(const GlScene&) = delete;
  GlScene& operator=(const GlScene&) = delete;

  void SetScene(const SceneSpec& scene);
  /// The clear colour for this snapshot's light and haze.
  std::array<float, 3> Background(const SceneSnapshot& snapshot) const;
  /// Draws into the bound framebuffer's viewport, which is cleared and sized to `view.spec`. The
  /// colour buffer's alpha is left holding the smoke's coverage of each pixel. `stream` picks the
  /// buffers the frame's instances and sprites are uploaded to: views drawn into one framebuffer
  /// before it is read need one each (0, 1, ...), or llvmpipe draws the views queued so far
  /// before it lets their data be overwritten.
  void Draw(const SceneSnapshot& snapshot, const CameraView& view, int stream, FrameStats* stats);

  /// Relabels as smoke every pixel the smoke covers enough (`coverage` is the colour buffer's
  /// alpha, top row first): from 40% coverage the ground beneath is mostly washed out.
  static void LabelSmoke(const std::vector<std::uint8_t>& coverage, SegmentationImage* image);

 private:
  struct GpuMaterial {
    GLuint diffuse_texture = 0;
    GLuint emissive_texture = 0;
    Eigen::Vector3f diffuse = Eigen::Vector3f::Ones();
    Eigen::Vector3f emissive = Eigen::Vector3f::Zero();
    bool cutout = false;         ///< alpha-tested (leaves, fences)
    bool emissive_only = false;  ///< drawn unlit at its emissive colour (markers)
    float class_value = 0.0f;    ///< SegClass / 255
  };
  struct GpuSubmesh {
    int material = 0;
    GLsizei index_count = 0;
    std::size_t index_offset_bytes = 0;
    GLint base_vertex = 0;
  };
  /// Draw order: props before the ground, so the ground they cover fails the early depth test.
  /// Nothing is offset in depth (that would bias depth images of oblique views): what lies on
  /// the ground is lifted a little instead.
  enum class Layer { kProp = 0, kGround = 1 };
  struct GpuMesh {
    std::vector<GpuSubmesh> submeshes;
    Layer layer = Layer::kProp;
    int coarse = -1;  ///< the mesh drawn instead when an instance covers a few pixels, or -1
    int tiny = -1;    ///< the mesh drawn instead when it covers fewer still, or -1
    int coarse_ground = -1;  ///< ground: the mesh drawn instead for CameraSpec::coarse_ground
    Eigen::Vector3f sphere_centre = Eigen::Vector3f::Zero();  ///< model frame [m]
    float sphere_radius_m = 0.0f;
  };
  static constexpr int kInstanceFloats = 12;  ///< position + pad, quaternion, scale + pad
  struct Instance {
    std::array<float, kInstanceFloats> data{};
    Eigen::Vector3f centre_W = Eigen::Vector3f::Zero();  ///< bounding sphere [m]
    float radius_m = 0.0f;
    int mesh = 0;
  };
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
  static constexpr int kSpriteFloats = 12;  ///< centre + half height, shape, tint
  struct Puff {
    float depth_m = 0.0f;  ///< along the optical axis, for back-to-front order
    std::array<float, kSpriteFloats> data{};
  };
  struct MeshUniforms {
    GLint view_proj, eye, sun_dir, sun_rgb, ambient_rgb, haze_rgb, haze_density;
    GLint diffuse, emissive, emissive_only, macro_level, class_value;
  };
  /// One stream's upload buffers and how many instances and sprites they hold.
  struct StreamBuffers {
    GLuint instances = 0;
    GLuint sprites = 0;
    std::size_t instance_capacity = 0;
    std::size_t sprite_capacity = 0;
  };
  struct SpriteUniforms {
    GLint view_proj, axis_right, axis_up, eye, haze_density, light, haze_rgb;
    GLint mode, class_value, class_opacity;
  };

  struct Geometry;
  /// Sprites and smoke puffs a scene's effects draw at most: what the frame buffers reserve.
  struct EffectCounts {
    std::size_t sprites = 0;
    std::size_t puffs = 0;
  };
  // SetScene's steps, in their order.
  void AddGround(const SceneSpec& scene, Geometry* geometry, std::vector<Instance>* instances);
  void AddProps(const SceneSpec& scene, Geometry* geometry, std::vector<Instance>* instances);
  void SortIntoCells(const world::GridMap& map, const std::vector<Instance>& instances);
  void UploadGeometry(const Geometry& geometry);
  EffectCounts SetEffects(const SceneSpec& scene);
  void ReserveFrameSpace(const EffectCounts& counts);
  int AddMesh(const Model& model, int material_override, Layer layer, Geometry* geometry);
  int AddMaterial(const Material& material);
  GLuint TextureOf(const Texture* texture);
  void BuildEffects(const EffectTextures& effects);
  void AddInstance(int mesh, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q,
                   const Eigen::Vector3d& scale, std::vector<Instance>* out) const;
  // Draw's steps: the CPU stage (culling, levels of detail, the staged instances), then GL.
  void CullInstances(const CameraView& view, const Frustum& frustum, FrameStats* stats);
  void CullUavs(const SceneSnapshot& snapshot, const CameraView& view, const Frustum& frustum,
                FrameStats* stats);
  void StageInstances();
  void SetMeshUniforms(const SceneSnapshot& snapshot, const CameraView& view,
                       const Eigen::Matrix4d& view_proj);
  /// `macro_level`: the ground's macro mipmap level (u_macro_level), or -1 for none.
  void DrawMeshes(const MeshUniforms& u, bool cutout, float macro_level, FrameStats* stats);
  void DrawSprites(const SceneSnapshot& snapshot, const CameraView& view,
                   const Eigen::Matrix4d& view_proj, StreamBuffers& stream, FrameStats* stats);
  // DrawSprites' steps: the fires' and the smoke's sprites staged on the CPU (sprite_staging_,
  // puffs_), then drawn.
  struct FireSprites {
    int embers = 0;
    int glows = 0;
    int flames = 0;
  };
  void PushSprite(const Eigen::Vector3d& centre, double half_h, double half_w, double rotation,
                  double layer, double opacity, const Eigen::Vector3f& tint);
  FireSprites StageFires(double t, const Frustum& frustum, const Eigen::Vector3d& flame_up);
  void StageSmoke(double t, const CameraView& view, const Frustum& frustum);
  void DrawStaged(const FireSprites& n, const SceneSnapshot& snapshot, const CameraView& view,
                  const Eigen::Matrix4d& view_proj, const Eigen::Vector3d& cam_right,
                  const Eigen::Vector3d& cam_up, const Eigen::Vector3d& flame_up,
                  StreamBuffers& stream, FrameStats* stats);
  /// Stream `index`, made on first use.
  StreamBuffers& Stream(int index);
  /// Binds `buffer` as the array buffer and uploads `data`, records of `floats` floats, into it;
  /// its storage (`capacity` records) grows, to `count_hint` at the least, if it is too small.
  static void Upload(GLuint buffer, const std::vector<float>& data, int floats,
                     std::size_t count_hint, std::size_t* capacity);

  AssetLibrary& assets_;
  GlProgram mesh_program_;
  GlProgram cutout_program_;
  GlProgram sprite_program_;
  MeshUniforms mesh_uniforms_{};
  MeshUniforms cutout_uniforms_{};
  SpriteUniforms sprite_uniforms_{};
  GLuint white_texture_ = 0;
  std::map<const Texture*, GLuint> textures_;    ///< GL textures, kept across scenes
  std::map<const Model*, Model> coarse_models_;  ///< levels of detail, kept across scenes
  std::map<const Model*, Model> tiny_models_;
  Model scorch_disc_;                            ///< generated, drawn with `ground_burnt`
  Model ground_grid_;                            ///< the ground tile, subdivided
  Model coarse_ground_grid_;                     ///< the ground tile, subdivided half as finely

  GLuint mesh_vao_ = 0, mesh_vbo_ = 0, mesh_ibo_ = 0;
  GLuint sprite_vao_ = 0, quad_vbo_ = 0;
  std::vector<StreamBuffers> streams_;
  std::size_t scene_instances_ = 0;  ///< the most instances a frame of the scene draws, UAVs aside
  std::size_t scene_sprites_ = 0;    ///< the most sprites
  // Effects: one texture array of flame frames, ember, glow and smoke puffs, in that order.
  GLuint effects_array_ = 0;
  std::vector<std::string> effect_files_;
  int flame_layers_ = 0;
  int ember_layer_ = 0;
  int glow_layer_ = 0;
  int first_smoke_layer_ = 0;
  GLuint macro_texture_ = 0;

  std::vector<GpuMaterial> materials_;
  std::map<const Material*, int> material_index_;
  std::vector<GpuMesh> meshes_;
  std::vector<Instance> instances_;  ///< static, sorted by cell
  std::vector<Cell> cells_;
  int uav_mesh_ = -1;
  std::vector<FireSpec> fires_;
  std::vector<Bounds> fire_bounds_;
  std::vector<SmokePlume> plumes_;
  std::vector<Bounds> plume_bounds_;

  // Per-frame work space, sized in SetScene so frames allocate nothing.
  std::vector<std::vector<int>> visible_;  ///< per mesh: indices into instances_
  std::vector<Instance> uav_instances_;
  std::vector<float> instance_staging_;
  std::vector<float> sprite_staging_;
  std::vector<Puff> puffs_;
  std::vector<std::size_t> mesh_offsets_;  ///< first staged instance of each mesh
};

}  // namespace uavsim::render
