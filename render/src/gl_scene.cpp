#include "gl_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "derived_meshes.h"
#include "shaders.h"
#include "uavsim/world/tower.h"
#include "uavsim/world/random.h"

namespace uavsim::render {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kScorchSides = 24;
// Per region side: 16 m squares for the macro modulation, from its mipmap level 4 (texels of
// 21 m at its coarser scale); CameraSpec::coarse_ground's 31 m from level 5.
constexpr int kGroundGridCells = 8;
constexpr int kCoarseGroundGridCells = 4;
constexpr float kMacroLevel = 4.0f;
constexpr float kCoarseMacroLevel = 5.0f;
constexpr int kApronRegions = 2;     // rings of ground tiles around the map: 250 m at 125 m regions
// A fragment of a flame or of embers is fire where it is at least half opaque: the faint rims
// of the textures do not count.
constexpr float kFireClassOpacity = 0.5f;
constexpr float kNoClass = 2.0f;  // an opacity no fragment reaches: the class buffer is kept
constexpr std::uint8_t kSmokeClassCoverage = 102;  // 40% of 255
// Scorched ground beyond a fire's embers (1.15 times its radius): 1.3 times its radius, lifted
// clear of depth fighting with the ground as the effects are (frame_planner.cpp).
constexpr double kScorchScale = 1.3;
constexpr double kScorchLiftM = 0.01;
// The levels of detail the CPU stage picks (frame_planner.cpp): a prop whose bounding sphere
// projects to a radius under 8 pixels is drawn from its model clustered to 3 x 3 x 3 cells (cells
// of 5 pixels at most, and the vertices move less), which cuts trees, bushes and vehicles to a
// third of their triangles or less; under 4 pixels from its model clustered to 2 x 2 x 2 cells
// (cells of 4 pixels at most, finer than the coarse level's at its bound): from the video's
// overview, a kilometre off, nearly every tree and bush is this small, and their coarse models
// were three quarters of its 234k triangles. Models already this coarse are drawn as they are.
constexpr int kCoarseCells = 3;
constexpr int kTinyCells = 2;
constexpr long kCoarseFromTriangles = 48;

/// Bilinear resampling, so the layers of a sprite array share one size.
RgbaImage Resample(const RgbaImage& in, int width, int height) {
  if (in.width == width && in.height == height) return in;
  RgbaImage out;
  out.width = width;
  out.height = height;
  out.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  for (int y = 0; y < height; ++y) {
    const double sy = std::clamp((y + 0.5) * in.height / height - 0.5, 0.0, in.height - 1.0);
    const int y0 = static_cast<int>(sy), y1 = std::min(y0 + 1, in.height - 1);
    const double fy = sy - y0;
    for (int x = 0; x < width; ++x) {
      const double sx = std::clamp((x + 0.5) * in.width / width - 0.5, 0.0, in.width - 1.0);
      const int x0 = static_cast<int>(sx), x1 = std::min(x0 + 1, in.width - 1);
      const double fx = sx - x0;
      for (int c = 0; c < 4; ++c) {
        const auto at = [&](int xx, int yy) {
          return static_cast<double>(
              in.rgba[(static_cast<std::size_t>(yy) * in.width + xx) * 4 + c]);
        };
        const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
                         fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
        out.rgba[(static_cast<std::size_t>(y) * width + x) * 4 + c] =
            static_cast<std::uint8_t>(std::lround(v));
      }
    }
  }
  return out;
}

Eigen::Vector3f HazeColour(const Atmosphere& a, const SunLight& sun) {
  // Haze is lit air: it darkens with the light, to 8% of its day colour at night.
  return a.haze_rgb * (0.08f + 0.92f * sun.daylight);
}

void SetVec3(GLint location, const Eigen::Vector3f& v) {
  glUniform3f(location, v.x(), v.y(), v.z());
}

void InstanceAttributes(GLuint first_location, std::size_t first_instance, int vec4s) {
  const std::size_t stride = vec4s * 4 * sizeof(float);
  for (int k = 0; k < vec4s; ++k) {
    glVertexAttribPointer(
        first_location + k, 4, GL_FLOAT, GL_FALSE, static_cast<GLsizei>(stride),
        reinterpret_cast<const void*>(first_instance * stride + k * 4 * sizeof(float)));
  }
}

}  // namespace

/// Vertices and indices of every mesh of a scene, each model's geometry stored once.
struct GlScene::Geometry {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  std::map<const Model*, std::pair<GLint, std::size_t>> placed;  ///< base vertex, first index
};

GlScene::GlScene(AssetLibrary& assets)
    : assets_(assets),
      mesh_program_(shaders::kMeshVertex, shaders::kMeshFragment),
      cutout_program_(shaders::kMeshVertex, shaders::kMeshFragment, "#define ALPHA_CUTOUT 1\n"),
      sprite_program_(shaders::kSpriteVertex, shaders::kSpriteFragment),
      scorch_disc_(ScorchDisc(kScorchSides)) {
  LookUpUniforms();
  const std::uint8_t white[4] = {255, 255, 255, 255};
  glGenTextures(1, &white_texture_);
  glBindTexture(GL_TEXTURE_2D, white_texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  MakeVertexArrays();
}

void GlScene::LookUpUniforms() {
  const auto mesh_uniforms = [](const GlProgram& p) {
    MeshUniforms u;
    u.view_proj = p.Uniform("u_view_proj");
    u.eye = p.Uniform("u_eye");
    u.sun_dir = p.Uniform("u_sun_dir");
    u.sun_rgb = p.Uniform("u_sun_rgb");
    u.ambient_rgb = p.Uniform("u_ambient_rgb");
    u.haze_rgb = p.Uniform("u_haze_rgb");
    u.haze_density = p.Uniform("u_haze_density");
    u.diffuse = p.Uniform("u_diffuse");
    u.emissive = p.Uniform("u_emissive");
    u.emissive_only = p.Uniform("u_emissive_only");
    u.macro_level = p.Uniform("u_macro_level");
    u.class_value = p.Uniform("u_class");
    glUseProgram(p.id());
    glUniform1i(p.Uniform("u_diffuse_map"), 0);
    glUniform1i(p.Uniform("u_emissive_map"), 1);
    glUniform1i(p.Uniform("u_macro_map"), 2);
    return u;
  };
  mesh_uniforms_ = mesh_uniforms(mesh_program_);
  cutout_uniforms_ = mesh_uniforms(cutout_program_);
  const GlProgram& s = sprite_program_;
  sprite_uniforms_ = {s.Uniform("u_view_proj"),    s.Uniform("u_axis_right"),
                      s.Uniform("u_axis_up"),      s.Uniform("u_eye"),
                      s.Uniform("u_haze_density"), s.Uniform("u_light"),
                      s.Uniform("u_haze_rgb"),     s.Uniform("u_mode"),
                      s.Uniform("u_class"),        s.Uniform("u_class_opacity")};
  glUseProgram(s.id());
  glUniform1i(s.Uniform("u_sprites"), 0);
}

void GlScene::MakeVertexArrays() {
  // Meshes: vertex attributes 0-2 from the mesh buffer, per-instance 3-5 from a stream's instance
  // buffer (bound, with their offsets, per draw).
  glGenVertexArrays(1, &mesh_vao_);
  glGenBuffers(1, &mesh_vbo_);
  glGenBuffers(1, &mesh_ibo_);
  glBindVertexArray(mesh_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ibo_);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, position_m)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, normal)));
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, uv)));
  for (GLuint k = 3; k < 6; ++k) {
    glEnableVertexAttribArray(k);
    glVertexAttribDivisor(k, 1);
  }

  // Sprites: a unit quad (triangle strip) and per-instance attributes 1-3 from a stream's sprite
  // buffer (bound per draw).
  const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glGenVertexArrays(1, &sprite_vao_);
  glGenBuffers(1, &quad_vbo_);
  glBindVertexArray(sprite_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  for (GLuint k = 1; k < 4; ++k) {
    glEnableVertexAttribArray(k);
    glVertexAttribDivisor(k, 1);
  }
  glBindVertexArray(0);
}

GlScene::~GlScene() {
  for (const auto& [texture, id] : textures_) glDeleteTextures(1, &id);
  const GLuint textures[] = {white_texture_, effects_array_};
  glDeleteTextures(2, textures);
  for (const StreamBuffers& s : streams_) {
    const GLuint buffers[] = {s.instances, s.sprites};
    glDeleteBuffers(2, buffers);
  }
  const GLuint buffers[] = {mesh_vbo_, mesh_ibo_, quad_vbo_};
  glDeleteBuffers(3, buffers);
  const GLuint arrays[] = {mesh_vao_, sprite_vao_};
  glDeleteVertexArrays(2, arrays);
}

GLuint GlScene::TextureOf(const Texture* texture) {
  if (texture == nullptr) return white_texture_;
  auto it = textures_.find(texture);
  if (it != textures_.end()) return it->second;
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, texture->image.width, texture->image.height, 0, GL_RGBA,
               GL_UNSIGNED_BYTE, texture->image.rgba.data());
  const std::vector<RgbaImage> levels = MipmapLevels(texture->image);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(k + 1), GL_RGBA8, levels[k].width,
                 levels[k].height, 0, GL_RGBA, GL_UNSIGNED_BYTE, levels[k].rgba.data());
  }
  // Mipmapped, as a nadir frame sees ground textures far smaller than authored; the nearest
  // level rather than a blend of two, which halves llvmpipe's texture cost for no visible loss
  // in frames whose pixels are all about the same distance away.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  textures_.emplace(texture, id);
  return id;
}

void GlScene::BuildEffects(const EffectTextures& effects) {
  if (effects.flame_frames.empty() || effects.ember.empty() || effects.glow.empty() ||
      effects.smoke.empty()) {
    throw std::invalid_argument(
        "scene has fire or smoke but its effect textures are incomplete (flame frames, ember, "
        "glow and smoke are all needed)");
  }
  std::vector<std::string> files = effects.flame_frames;
  files.push_back(effects.ember);
  files.push_back(effects.glow);
  files.insert(files.end(), effects.smoke.begin(), effects.smoke.end());
  const int flames = static_cast<int>(effects.flame_frames.size());
  planner_.SetEffectLayers({.flames = flames, .ember = flames, .glow = flames + 1, .first_smoke = flames + 2});
  if (files == effect_files_) return;

  glDeleteTextures(1, &effects_array_);
  const RgbaImage& first = assets_.LoadTexture(files.front()).image;
  const int w = first.width, h = first.height;
  glGenTextures(1, &effects_array_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, effects_array_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const auto layers = static_cast<GLsizei>(files.size());
  for (int level = 0, lw = w, lh = h;;
       ++level, lw = std::max(lw / 2, 1), lh = std::max(lh / 2, 1)) {
    glTexImage3D(GL_TEXTURE_2D_ARRAY, level, GL_RGBA8, lw, lh, layers, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 nullptr);
    if (lw == 1 && lh == 1) break;
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    const RgbaImage layer = Resample(assets_.LoadTexture(files[k]).image, w, h);
    const std::vector<RgbaImage> levels = MipmapLevels(layer);
    for (std::size_t level = 0; level <= levels.size(); ++level) {
      const RgbaImage& image = level == 0 ? layer : levels[level - 1];
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, static_cast<GLint>(level), 0, 0, static_cast<GLint>(k),
                      image.width, image.height, 1, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    }
  }
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  effect_files_ = files;
}

int GlScene::AddMaterial(const Material& m) {
  auto it = material_index_.find(&m);
  if (it != material_index_.end()) return it->second;
  GpuMaterial g;
  g.diffuse_texture = TextureOf(m.diffuse_map);
  g.emissive_texture = TextureOf(m.emissive_map);
  g.diffuse = m.diffuse;
  g.emissive = m.emissive;
  g.emissive_only = m.emissive.maxCoeff() > 0.0f;
  g.cutout = m.diffuse_map != nullptr && m.diffuse_map->has_alpha;
  g.class_value = static_cast<float>(m.seg_class) / 255.0f;
  materials_.push_back(g);
  return material_index_[&m] = static_cast<int>(materials_.size()) - 1;
}

int GlScene::AddMesh(const Model& model, int material_override, Layer layer, Geometry* geometry) {
  auto placed = geometry->placed.find(&model);
  if (placed == geometry->placed.end()) {
    const auto base = static_cast<GLint>(geometry->vertices.size());
    const std::size_t first = geometry->indices.size();
    geometry->vertices.insert(geometry->vertices.end(), model.vertices.begin(),
                              model.vertices.end());
    geometry->indices.insert(geometry->indices.end(), model.indices.begin(), model.indices.end());
    placed = geometry->placed.emplace(&model, std::make_pair(base, first)).first;
  }
  GpuMesh mesh;
  for (const Submesh& s : model.submeshes) {
    GpuSubmesh g;
    g.material =
        AddMaterial(model.materials[material_override >= 0 ? material_override : s.material]);
    g.index_count = static_cast<GLsizei>(s.index_count);
    g.index_offset_bytes = (placed->second.second + s.first_index) * sizeof(std::uint32_t);
    g.base_vertex = placed->second.first;
    mesh.submeshes.push_back(g);
  }
  meshes_.push_back(std::move(mesh));
  return planner_.AddMesh({.layer = layer, .sphere_centre = model.sphere_centre, .sphere_radius_m = model.sphere_radius_m});
}

namespace {

/// A scene's map and regions agree, or std::invalid_argument says how they do not.
void CheckSceneMap(const SceneSpec& scene) {
  const world::GridMap& map = scene.map;
  if (map.size_m <= 0.0 || map.regions_per_side <= 0) {
    throw std::invalid_argument("scene map: size " + std::to_string(map.size_m) + " m with " +
                                std::to_string(map.regions_per_side) +
                                " regions a side (both must be positive)");
  }
  if (static_cast<int>(scene.regions.size()) != map.region_count()) {
    throw std::invalid_argument("scene: " + std::to_string(scene.regions.size()) +
                                " region looks for a map of " + std::to_string(map.region_count()) +
                                " regions");
  }
}

}  // namespace

void GlScene::SetScene(const SceneSpec& scene) {
  CheckSceneMap(scene);
  materials_.clear();
  material_index_.clear();
  meshes_.clear();
  planner_.Clear();
  Geometry geometry;
  std::vector<Instance> instances;
  AddGround(scene, &geometry, &instances);
  AddProps(scene, &geometry, &instances);
  planner_.SetInstances(scene.map, instances);
  UploadGeometry(geometry);
  const EffectCounts counts = SetEffects(scene);
  planner_.Reserve(counts, &list_);
  scene_instances_ = planner_.max_instances();
  scene_sprites_ = counts.sprites;
}

void GlScene::AddGround(const SceneSpec& scene, Geometry* geometry, std::vector<Instance>* instances) {
  const world::GridMap& map = scene.map;
  // Ground: the tile model with each region's material, scaled to the region; as a grid when
  // a macro texture modulates it per vertex.
  const Model& ground = assets_.LoadModel(scene.ground_asset);
  ground_grid_ = GroundGrid(ground, kGroundGridCells);
  coarse_ground_grid_ = GroundGrid(ground, kCoarseGroundGridCells);
  const bool macro = !scene.ground_macro.empty();
  const Model& ground_mesh = macro ? ground_grid_ : ground;
  const Eigen::Vector3f extent = ground.bounds_max - ground.bounds_min;
  const double cell_m = map.region_size_m();
  const Eigen::Vector3d tile_scale(cell_m / extent.x(), cell_m / extent.y(), 1.0);
  const Eigen::Vector3d tile_centre =
      tile_scale.cwiseProduct((0.5f * (ground.bounds_min + ground.bounds_max)).cast<double>());
  macro_texture_ = macro ? TextureOf(&assets_.LoadTexture(scene.ground_macro)) : white_texture_;
  std::map<std::string, int> ground_meshes;
  for (int r = 0; r < map.region_count(); ++r) {
    const std::string& name = scene.regions[r].ground_material;
    auto it = ground_meshes.find(name);
    if (it == ground_meshes.end()) {
      const int material = ground.FindMaterial(name);
      if (material < 0) {
        throw std::invalid_argument("region " + std::to_string(r) + ": ground material '" + name +
                                    "' is not in " + ground.file.string());
      }
      const int mesh = AddMesh(ground_mesh, material, Layer::kGround, geometry);
      if (macro) {
        planner_.mesh(mesh).coarse_ground = AddMesh(coarse_ground_grid_, material, Layer::kGround, geometry);
      }
      it = ground_meshes.emplace(name, mesh).first;
    }
    const Eigen::Vector2d c = map.RegionCentre(r);
    instances->push_back(planner_.MakeInstance(it->second,
                                               Eigen::Vector3d(c.x() - tile_centre.x(), c.y() - tile_centre.y(), 0.0),
                                               Eigen::Quaterniond::Identity(), tile_scale));
  }
  // An apron of bare ground around the map, continuing its edge regions, so cameras over the
  // border see land rather than sky.
  const int side = map.regions_per_side;
  for (int iy = -kApronRegions; iy < side + kApronRegions; ++iy) {
    for (int ix = -kApronRegions; ix < side + kApronRegions; ++ix) {
      if (ix >= 0 && iy >= 0 && ix < side && iy < side) continue;
      const int edge = std::clamp(iy, 0, side - 1) * side + std::clamp(ix, 0, side - 1);
      const Eigen::Vector2d c((ix + 0.5) * cell_m, (iy + 0.5) * cell_m);
      instances->push_back(planner_.MakeInstance(ground_meshes.at(scene.regions[edge].ground_material),
                                                 Eigen::Vector3d(c.x() - tile_centre.x(), c.y() - tile_centre.y(), 0.0),
                                                 Eigen::Quaterniond::Identity(), tile_scale));
    }
  }
}

void GlScene::AddProps(const SceneSpec& scene, Geometry* geometry, std::vector<Instance>* instances) {
  const Model& ground = assets_.LoadModel(scene.ground_asset);
  std::map<std::string, int> prop_meshes;
  const auto prop_mesh = [&](const std::string& asset) {
    auto it = prop_meshes.find(asset);
    if (it == prop_meshes.end()) {
      const Model& model = assets_.LoadModel(asset);
      const int mesh = AddMesh(model, -1, Layer::kProp, geometry);
      if (model.triangles() >= kCoarseFromTriangles) {
        auto coarse = coarse_models_.find(&model);
        if (coarse == coarse_models_.end()) {
          coarse = coarse_models_.emplace(&model, ClusterVertices(model, kCoarseCells)).first;
        }
        const int coarse_mesh = AddMesh(coarse->second, -1, Layer::kProp, geometry);
        planner_.mesh(mesh).coarse = coarse_mesh;
        auto tiny = tiny_models_.find(&model);
        if (tiny == tiny_models_.end()) {
          tiny = tiny_models_.emplace(&model, ClusterVertices(model, kTinyCells)).first;
        }
        if (tiny->second.triangles() < coarse->second.triangles()) {
          planner_.mesh(mesh).tiny = AddMesh(tiny->second, -1, Layer::kProp, geometry);
        }
      }
      it = prop_meshes.emplace(asset, mesh).first;
    }
    return it->second;
  };
  for (const PropPlacement& p : scene.props) {
    const int mesh = prop_mesh(p.asset);
    instances->push_back(planner_.MakeInstance(
        mesh, p.position_m, Eigen::Quaterniond(Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ())), p.scale));
  }
  if (!scene.towers.empty()) {
    const int mesh = prop_mesh(scene.tower_asset);
    // The model's mast top is its panel's thickness below its top; stretch the mast to height.
    const double mast_m =
        assets_.LoadModel(scene.tower_asset).bounds_max.z() - world::TowerSpec::kPanelThicknessM;
    for (const TowerPlacement& t : scene.towers) {
      instances->push_back(planner_.MakeInstance(mesh, Eigen::Vector3d(t.base_xy_m.x(), t.base_xy_m.y(), 0.0),
                                                 Eigen::Quaterniond::Identity(),
                                                 Eigen::Vector3d(1.0, 1.0, t.height_m / mast_m)));
    }
  }
  if (!scene.fires.empty()) {
    const int burnt = ground.FindMaterial("ground_burnt");
    if (burnt < 0) {
      throw std::invalid_argument("scene has fires but " + ground.file.string() +
                                  " has no ground_burnt material for their scorched ground");
    }
    scorch_disc_.materials = {ground.materials[burnt]};
    const int mesh = AddMesh(scorch_disc_, -1, Layer::kProp, geometry);
    for (std::size_t f = 0; f < scene.fires.size(); ++f) {
      const FireSpec& fire = scene.fires[f];
      const double r = kScorchScale * fire.radius_m;
      instances->push_back(planner_.MakeInstance(
          mesh, fire.centre_m + Eigen::Vector3d(0, 0, kScorchLiftM),
          Eigen::Quaterniond(Eigen::AngleAxisd(kTwoPi * world::Hash01(f), Eigen::Vector3d::UnitZ())),
          Eigen::Vector3d(r, r, 1.0)));
    }
  }
  planner_.SetUavMesh(assets_.HasModel(scene.uav_asset) ? prop_mesh(scene.uav_asset) : -1);
}

void GlScene::UploadGeometry(const Geometry& geometry) {
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(geometry.vertices.size() * sizeof(Vertex)),
               geometry.vertices.data(), GL_STATIC_DRAW);
  glBindVertexArray(mesh_vao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(geometry.indices.size() * sizeof(std::uint32_t)),
               geometry.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
}

EffectCounts GlScene::SetEffects(const SceneSpec& scene) {
  const EffectCounts counts = planner_.SetEffects(scene.fires, scene.smoke, scene.effects.smoke.size());
  if (planner_.has_effects()) BuildEffects(scene.effects);
  return counts;
}

GlScene::StreamBuffers& GlScene::Stream(int index) {
  if (index < 0) throw std::invalid_argument("stream " + std::to_string(index) + " (from 0)");
  while (static_cast<int>(streams_.size()) <= index) {
    StreamBuffers s;
    glGenBuffers(1, &s.instances);
    glGenBuffers(1, &s.sprites);
    streams_.push_back(s);
  }
  return streams_[index];
}

void GlScene::Upload(GLuint buffer, const std::vector<float>& data, int floats,
                     std::size_t count_hint, std::size_t* capacity) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  const std::size_t count = data.size() / floats;
  if (count > *capacity) {
    *capacity = std::max(count, count_hint);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(*capacity * floats * sizeof(float)),
                 nullptr, GL_STREAM_DRAW);
  }
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
                  data.data());
}

std::array<float, 3> GlScene::Background(const SceneSnapshot& snapshot) const {
  const SunLight sun = SunAt(snapshot.atmosphere.hour);
  const Eigen::Vector3f c = 0.5f * (sun.sky + HazeColour(snapshot.atmosphere, sun));
  return {c.x(), c.y(), c.z()};
}

void GlScene::LabelSmoke(const std::vector<std::uint8_t>& coverage, SegmentationImage* image) {
  for (std::size_t i = 0; i < image->class_id.size(); ++i) {
    if (coverage[i] >= kSmokeClassCoverage)
      image->class_id[i] = static_cast<std::uint8_t>(SegClass::kSmoke);
  }
}

void GlScene::Draw(const SceneSnapshot& snapshot, const CameraView& view, int stream,
                   FrameStats* stats) {
  *stats = FrameStats{};
  StreamBuffers& buffers = Stream(stream);
  planner_.Plan(snapshot, view, &list_);
  stats->instances_drawn = list_.instances_drawn;
  stats->instances_culled = list_.instances_culled;
  Upload(buffers.instances, list_.instances, kInstanceFloats, scene_instances_, &buffers.instance_capacity);
  SetMeshUniforms(snapshot, view);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  // The assets wind counter-clockwise seen from outside and close their volumes.
  glEnable(GL_CULL_FACE);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, macro_texture_);
  glBindVertexArray(mesh_vao_);
  const float macro_level = macro_texture_ == white_texture_ ? -1.0f
                            : view.spec.coarse_ground        ? kCoarseMacroLevel
                                                             : kMacroLevel;
  DrawMeshes(mesh_uniforms_, false, macro_level, stats);
  DrawMeshes(cutout_uniforms_, true, macro_level, stats);
  glDisable(GL_CULL_FACE);
  if (list_.sprite_count() > 0) DrawSprites(snapshot, view, buffers, stats);
  glBindVertexArray(0);
}

void GlScene::SetMeshUniforms(const SceneSnapshot& snapshot, const CameraView& view) {
  const SunLight sun = SunAt(snapshot.atmosphere.hour);
  const Eigen::Vector3f haze = HazeColour(snapshot.atmosphere, sun);
  const Eigen::Matrix4f vp = list_.view_proj.cast<float>();
  const Eigen::Vector3f eye = view.pose.p_WC.cast<float>();
  for (const auto& [program, u] : {std::pair{&mesh_program_, &mesh_uniforms_},
                                   std::pair{&cutout_program_, &cutout_uniforms_}}) {
    glUseProgram(program->id());
    glUniformMatrix4fv(u->view_proj, 1, GL_FALSE, vp.data());
    SetVec3(u->eye, eye);
    SetVec3(u->sun_dir, sun.direction_W.cast<float>());
    SetVec3(u->sun_rgb, sun.colour);
    SetVec3(u->ambient_rgb, sun.ambient);
    SetVec3(u->haze_rgb, haze);
    glUniform1f(u->haze_density, static_cast<float>(snapshot.atmosphere.haze_density_per_m));
  }
}

void GlScene::DrawMeshes(const MeshUniforms& u, bool cutout, float macro_level, FrameStats* stats) {
  glUseProgram(cutout ? cutout_program_.id() : mesh_program_.id());
  int bound_material = -1;
  for (Layer layer : {Layer::kProp, Layer::kGround}) {
    glUniform1f(u.macro_level, layer == Layer::kGround ? macro_level : -1.0f);
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const GpuMesh& mesh = meshes_[m];
      if (planner_.meshes()[m].layer != layer) continue;
      const int count =
          static_cast<int>(list_.visible[m].size()) +
          (static_cast<int>(m) == planner_.uav_mesh() ? static_cast<int>(list_.uavs.size()) : 0);
      if (count == 0) continue;
      bool attributes_set = false;
      for (const GpuSubmesh& s : mesh.submeshes) {
        const GpuMaterial& material = materials_[s.material];
        if (material.cutout != cutout) continue;
        if (!attributes_set) {
          InstanceAttributes(3, list_.mesh_offsets[m], 3);
          attributes_set = true;
        }
        if (s.material != bound_material) {
          glActiveTexture(GL_TEXTURE0);
          glBindTexture(GL_TEXTURE_2D, material.diffuse_texture);
          glActiveTexture(GL_TEXTURE1);
          glBindTexture(GL_TEXTURE_2D, material.emissive_texture);
          SetVec3(u.diffuse, material.diffuse);
          SetVec3(u.emissive, material.emissive);
          glUniform1i(u.emissive_only, material.emissive_only);
          glUniform1f(u.class_value, material.class_value);
          bound_material = s.material;
        }
        glDrawElementsInstancedBaseVertex(GL_TRIANGLES, s.index_count, GL_UNSIGNED_INT,
                                          reinterpret_cast<const void*>(s.index_offset_bytes),
                                          count, s.base_vertex);
        ++stats->draw_calls;
        stats->triangles += static_cast<long>(s.index_count / 3) * count;
      }
    }
  }
}

void GlScene::DrawSprites(const SceneSnapshot& snapshot, const CameraView& view, StreamBuffers& stream,
                          FrameStats* stats) {
  Upload(stream.sprites, list_.sprites, kSpriteFloats, scene_sprites_, &stream.sprite_capacity);

  const SunLight sun = SunAt(snapshot.atmosphere.hour);
  const SpriteUniforms& u = sprite_uniforms_;
  glUseProgram(sprite_program_.id());
  const Eigen::Matrix4f vp = list_.view_proj.cast<float>();
  glUniformMatrix4fv(u.view_proj, 1, GL_FALSE, vp.data());
  SetVec3(u.eye, view.pose.p_WC.cast<float>());
  // Smoke scatters the light it sits in: sky light plus part of the sun, more from a high sun.
  const float sun_share = 0.45f + 0.35f * static_cast<float>(std::max(sun.direction_W.z(), 0.0));
  SetVec3(u.light, sun.ambient + sun_share * sun.colour);
  SetVec3(u.haze_rgb, HazeColour(snapshot.atmosphere, sun));
  glUniform1f(u.haze_density, static_cast<float>(snapshot.atmosphere.haze_density_per_m));
  glBindVertexArray(sprite_vao_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, effects_array_);
  glEnable(GL_BLEND);
  glDepthMask(GL_FALSE);  // sprites are tested against opaque depth but leave none
  // Only smoke writes the colour buffer's alpha, which so ends up as the smoke's coverage.
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
  int first = 0;
  const auto draw = [&](int count, int mode, const Eigen::Vector3d& right,
                        const Eigen::Vector3d& up, SegClass seg_class, float class_opacity) {
    if (count == 0) return;
    InstanceAttributes(1, static_cast<std::size_t>(first), 3);
    SetVec3(u.axis_right, right.cast<float>());
    SetVec3(u.axis_up, up.cast<float>());
    glUniform1i(u.mode, mode);
    glUniform1f(u.class_value, static_cast<float>(seg_class) / 255.0f);
    glUniform1f(u.class_opacity, class_opacity);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count);
    first += count;
    ++stats->draw_calls;
    stats->triangles += 2L * count;
  };
  // One blend for both draw buffers: each output's own alpha weighs it, so the class buffer
  // (alpha 0 or 1) is kept or replaced exactly.
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  draw(list_.embers, 0, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), SegClass::kFire, kFireClassOpacity);
  glBlendFunc(GL_ONE, GL_ONE);
  // Glow and smoke leave the class buffer alone (smoke is labelled from its coverage): masking it
  // spares llvmpipe the blend there.
  glColorMaski(1, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  draw(list_.glows, 1, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), SegClass::kBackground, kNoClass);
  glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  draw(list_.flames, 0, list_.cam_right, list_.flame_up, SegClass::kFire, kFireClassOpacity);
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glColorMaski(1, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  // Smoke's coverage accumulates in alpha: a' = a + (1 - a) a_dst.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  draw(static_cast<int>(list_.puffs.size()), 2, list_.cam_right, list_.cam_up, SegClass::kBackground, kNoClass);
  glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  stats->sprites_drawn = list_.sprite_count();
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace uavsim::render
