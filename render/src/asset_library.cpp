#include "uavsim/render/asset_library.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <limits>
#include <stdexcept>

namespace uavsim::render {
namespace {

// Triangles only, node transforms baked in (one mesh per material), flat normals where the file
// has none, v flipped to match images stored top row first.
constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_GenNormals |
                                  aiProcess_SortByPType | aiProcess_FlipUVs |
                                  aiProcess_ValidateDataStructure;

Eigen::Vector3f Colour(const aiMaterial& m, const char* key, unsigned type, unsigned index,
                       const Eigen::Vector3f& fallback) {
  aiColor3D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
  return {c.r, c.g, c.b};
}

std::filesystem::path TexturePath(const aiMaterial& m, aiTextureType type,
                                  const std::filesystem::path& model_dir) {
  aiString path;
  if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &path) != AI_SUCCESS) return {};
  return model_dir / path.C_Str();
}

/// `mesh`'s vertices and triangles appended to `model` as one submesh (none if it has no
/// triangles), growing the bounds `lo`, `hi` by its vertices.
void AppendTriangles(const aiMesh& mesh, Model* model, Eigen::Vector3f* lo, Eigen::Vector3f* hi) {
  const auto base = static_cast<std::uint32_t>(model->vertices.size());
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    Vertex vertex;
    const aiVector3D& p = mesh.mVertices[v];
    vertex.position_m = {p.x, p.y, p.z};
    if (mesh.HasNormals()) vertex.normal = {mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z};
    if (mesh.HasTextureCoords(0)) vertex.uv = {mesh.mTextureCoords[0][v].x, mesh.mTextureCoords[0][v].y};
    *lo = lo->cwiseMin(Eigen::Vector3f(p.x, p.y, p.z));
    *hi = hi->cwiseMax(Eigen::Vector3f(p.x, p.y, p.z));
    model->vertices.push_back(vertex);
  }
  Submesh submesh;
  submesh.material = static_cast<int>(mesh.mMaterialIndex);
  submesh.first_index = static_cast<std::uint32_t>(model->indices.size());
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;
    for (int k = 0; k < 3; ++k) model->indices.push_back(base + face.mIndices[k]);
  }
  submesh.index_count = static_cast<std::uint32_t>(model->indices.size()) - submesh.first_index;
  if (submesh.index_count > 0) model->submeshes.push_back(submesh);
}

}  // namespace

SegClass Model::MainClass() const {
  const Submesh* main = nullptr;
  for (const Submesh& s : submeshes) {
    if (main == nullptr || s.index_count > main->index_count) main = &s;
  }
  return main ? materials[main->material].seg_class : SegClass::kBackground;
}

int Model::FindMaterial(std::string_view material_name) const {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == material_name) return static_cast<int>(i);
  }
  return -1;
}

AssetLibrary::AssetLibrary(std::filesystem::path assets_dir) : dir_(std::move(assets_dir)) {}
AssetLibrary::~AssetLibrary() = default;

bool AssetLibrary::HasModel(std::string_view name) const {
  return std::filesystem::is_regular_file(dir_ / "models" / (std::string(name) + ".obj"));
}

std::vector<std::string> AssetLibrary::ModelNames() const {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir_ / "models", error)) {
    if (entry.path().extension() == ".obj") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

const Texture& AssetLibrary::LoadTexture(const std::filesystem::path& file) {
  const std::filesystem::path path = (file.is_relative() ? dir_ / file : file).lexically_normal();
  auto it = textures_.find(path);
  if (it != textures_.end()) return *it->second;
  auto texture = std::make_unique<Texture>();
  texture->file = path;
  texture->image = ReadPng(path);
  for (std::size_t i = 3; i < texture->image.rgba.size(); i += 4) {
    if (texture->image.rgba[i] != 255) {
      texture->has_alpha = true;
      break;
    }
  }
  return *textures_.emplace(path, std::move(texture)).first->second;
}

const Model& AssetLibrary::LoadModel(std::string_view name) {
  auto it = models_.find(name);
  if (it != models_.end()) return *it->second;

  const std::filesystem::path file = dir_ / "models" / (std::string(name) + ".obj");
  Assimp::Importer importer;
  // Points and lines (no surface to draw) are dropped by SortByPType.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(file.string(), kImportFlags);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0) {
    const std::string reason = scene == nullptr ? importer.GetErrorString() : "no triangles";
    throw std::runtime_error("cannot load model " + file.string() + ": " + reason);
  }

  auto model = std::make_unique<Model>();
  model->name = std::string(name);
  model->file = file;
  const std::filesystem::path model_dir = file.parent_path();
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial& m = *scene->mMaterials[i];
    Material material;
    material.name = m.GetName().C_Str();
    material.seg_class = SegClassOfMaterial(material.name);
    material.diffuse = Colour(m, AI_MATKEY_COLOR_DIFFUSE, Eigen::Vector3f::Ones());
    material.emissive = Colour(m, AI_MATKEY_COLOR_EMISSIVE, Eigen::Vector3f::Zero());
    m.Get(AI_MATKEY_OPACITY, material.opacity);
    // A texture that cannot be read is an error of this model: say both files.
    try {
      const std::filesystem::path diffuse = TexturePath(m, aiTextureType_DIFFUSE, model_dir);
      const std::filesystem::path emissive = TexturePath(m, aiTextureType_EMISSIVE, model_dir);
      if (!diffuse.empty()) material.diffuse_map = &LoadTexture(diffuse);
      if (!emissive.empty()) material.emissive_map = &LoadTexture(emissive);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("cannot load model " + file.string() + ": material " +
                               material.name + ": " + e.what());
    }
    model->materials.push_back(std::move(material));
  }

  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh& mesh = *scene->mMeshes[i];
    if (mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) AppendTriangles(mesh, model.get(), &lo, &hi);
  }
  if (model->submeshes.empty()) {
    throw std::runtime_error("cannot load model " + file.string() + ": no triangles");
  }
  model->bounds_min = lo;
  model->bounds_max = hi;
  model->sphere_centre = 0.5f * (lo + hi);
  for (const Vertex& v : model->vertices) {
    const Eigen::Vector3f p(v.position_m[0], v.position_m[1], v.position_m[2]);
    model->sphere_radius_m = std::max(model->sphere_radius_m, (p - model->sphere_centre).norm());
  }
  return *models_.emplace(std::string(name), std::move(model)).first->second;
}

}  // namespace uavsim::render
