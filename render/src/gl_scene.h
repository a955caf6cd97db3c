// The renderer's GL stage (docs/rendering.md, "Two stages"): the scene's geometry, materials and
// textures in GPU buffers, and each frame the draw lists of the CPU stage (frame_planner.h)
// uploaded and drawn: meshes instanced, then flames, glows and smoke as sprites.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "gl.h"
#include "frame_planner.h"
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
  /// A mesh's draws, by the CPU stage's index of it (FramePlanner::AddMesh).
  struct GpuMesh {
    std::vector<GpuSubmesh> submeshes;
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
  // The constructor's steps: the programs' uniforms, the meshes' and sprites' vertex arrays.
  void LookUpUniforms();
  void MakeVertexArrays();
  // SetScene's steps, in their order.
  void AddGround(const SceneSpec& scene, Geometry* geometry, std::vector<Instance>* instances);
  void AddProps(const SceneSpec& scene, Geometry* geometry, std::vector<Instance>* instances);
  void UploadGeometry(const Geometry& geometry);
  EffectCounts SetEffects(const SceneSpec& scene);
  int AddMesh(const Model& model, int material_override, Layer layer, Geometry* geometry);
  int AddMaterial(const Material& material);
  GLuint TextureOf(const Texture* texture);
  void BuildEffects(const EffectTextures& effects);
  // Draw's steps, on the CPU stage's lists (list_).
  void SetMeshUniforms(const SceneSnapshot& snapshot, const CameraView& view);
  /// `macro_level`: the ground's macro mipmap level (u_macro_level), or -1 for none.
  void DrawMeshes(const MeshUniforms& u, bool cutout, float macro_level, FrameStats* stats);
  void DrawSprites(const SceneSnapshot& snapshot, const CameraView& view, StreamBuffers& stream,
                   FrameStats* stats);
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
  // Effects: one texture array of flame frames, ember, glow and smoke puffs, in that order
  // (EffectLayers).
  GLuint effects_array_ = 0;
  std::vector<std::string> effect_files_;
  GLuint macro_texture_ = 0;

  std::vector<GpuMaterial> materials_;
  std::map<const Material*, int> material_index_;
  std::vector<GpuMesh> meshes_;
  FramePlanner planner_;  ///< the CPU stage: instances, effects, each frame's lists
  DrawList list_;         ///< the frame's lists, sized in SetScene so frames allocate nothing
};

}  // namespace uavsim::render
