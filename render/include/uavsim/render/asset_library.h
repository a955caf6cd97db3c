// Meshes, materials and textures loaded from an assets folder through assimp (OBJ + MTL) and
// libpng, each file loaded once and kept. Layout of the folder: models/<name>.obj with their .mtl,
// textures referenced from the .mtl relative to the .obj. Units metres, z up.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavsim/render/image.h"
#include "uavsim/render/segmentation.h"

namespace uavsim::render {

/// An RGBA texture and the file it came from.
struct Texture {
  std::filesystem::path file;
  RgbaImage image;
  bool has_alpha = false;  ///< some texel is not fully opaque
};

/// A material as the MTL file gives it. Colours are linear RGB in [0, 1].
struct Material {
  std::string name;
  SegClass seg_class = SegClass::kBackground;          ///< from the name's prefix
  Eigen::Vector3f diffuse = Eigen::Vector3f::Ones();   ///< Kd, multiplies map_Kd
  Eigen::Vector3f emissive = Eigen::Vector3f::Zero();  ///< Ke, multiplies map_Ke
  float opacity = 1.0f;                                ///< d
  const Texture* diffuse_map = nullptr;                ///< map_Kd, or null
  const Texture* emissive_map = nullptr;               ///< map_Ke, or null
};

/// One vertex in the model's frame; plain floats, laid out as the GPU reads them.
struct Vertex {
  std::array<float, 3> position_m{};
  std::array<float, 3> normal{};
  std::array<float, 2> uv{};  ///< v flipped, so v = 0 is the first row of a texture's image
};

/// A run of triangles with one material.
struct Submesh {
  int material = 0;               ///< index into Model::materials
  std::uint32_t first_index = 0;  ///< into Model::indices
  std::uint32_t index_count = 0;  ///< three per triangle
};

/// A triangulated model with its node transforms applied, one submesh per material used.
struct Model {
  std::string name;
  std::filesystem::path file;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<Submesh> submeshes;
  /// Every material of the model's MTL files, used or not (a ground tile lists all grounds).
  std::vector<Material> materials;
  Eigen::Vector3f bounds_min = Eigen::Vector3f::Zero();  ///< axis-aligned box, model frame [m]
  Eigen::Vector3f bounds_max = Eigen::Vector3f::Zero();
  Eigen::Vector3f sphere_centre = Eigen::Vector3f::Zero();  ///< bounding sphere [m]
  float sphere_radius_m = 0.0f;

  /// The class of the submesh with most triangles: what the model shows.
  SegClass MainClass() const;
  /// Index of the material called `name`, or -1.
  int FindMaterial(std::string_view name) const;
  long triangles() const { return static_cast<long>(indices.size() / 3); }
};

/// Loads models and textures on first use and keeps them for the library's life; references stay
/// valid. Not thread-safe.
class AssetLibrary {
 public:
  explicit AssetLibrary(std::filesystem::path assets_dir);
  ~AssetLibrary();
  AssetLibrary(const AssetLibrary&) = delete;
  AssetLibrary& operator=(const AssetLibrary&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

  /// models/<name>.obj, triangulated, with its materials and their textures. A missing or broken
  /// model, or a texture that cannot be read, throws std::runtime_error naming the file and the
  /// reason (assimp's or libpng's).
  const Model& LoadModel(std::string_view name);
  /// A PNG texture by path (relative paths are under the assets folder).
  const Texture& LoadTexture(const std::filesystem::path& file);
  /// Whether models/<name>.obj exists (nothing is loaded).
  bool HasModel(std::string_view name) const;
  /// Names of every models/*.obj, sorted.
  std::vector<std::string> ModelNames() const;

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::unique_ptr<Model>, std::less<>> models_;
  std::map<std::filesystem::path, std::unique_ptr<Texture>> textures_;
};

}  // namespace uavsim::render
