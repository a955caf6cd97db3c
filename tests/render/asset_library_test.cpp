// The asset library: models load triangulated with their materials and textures, once; missing
// or broken files are errors that name the file and assimp's or libpng's reason.
#include "uavsim/render/asset_library.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "render/tiny_assets.h"

namespace uavsim::render {
namespace {

using testing::TinyAssets;
using testing::WriteText;

std::string LoadError(AssetLibrary& library, const std::string& model) {
  try {
    library.LoadModel(model);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "loading " << model << " succeeded";
  return "";
}

TEST(AssetLibrary, LoadsATriangulatedModelWithItsMaterials) {
  const TinyAssets assets("assets_load");
  AssetLibrary library(assets.dir());
  const Model& ground = library.LoadModel("ground_tile");
  EXPECT_EQ(ground.triangles(), 2);
  // Every material of the MTL, used or not.
  EXPECT_GE(ground.FindMaterial("ground_grass"), 0);
  EXPECT_GE(ground.FindMaterial("ground_burnt"), 0);
  EXPECT_EQ(ground.FindMaterial("ground_lava"), -1);
  EXPECT_NEAR(ground.bounds_max.x() - ground.bounds_min.x(), 125.0f, 1e-4f);
  const Material& grass = ground.materials[ground.FindMaterial("ground_grass")];
  ASSERT_NE(grass.diffuse_map, nullptr);
  EXPECT_EQ(grass.diffuse_map->image.width, 8);
  EXPECT_FALSE(grass.diffuse_map->has_alpha);

  const Model& tower = library.LoadModel("tower");
  EXPECT_EQ(tower.triangles(), 24);
  EXPECT_EQ(tower.MainClass(), SegClass::kTower);
  EXPECT_EQ(library.LoadModel("marker").MainClass(), SegClass::kMarker);
  EXPECT_EQ(&library.LoadModel("tower"), &tower);  // loaded once
}

TEST(AssetLibrary, TexturesAreSharedAndKnowTheirAlpha) {
  const TinyAssets assets("assets_textures");
  AssetLibrary library(assets.dir());
  const Texture& flame = library.LoadTexture("textures/flame_0.png");
  EXPECT_TRUE(flame.has_alpha);
  EXPECT_EQ(&library.LoadTexture("textures/flame_0.png"), &flame);
  const Model& fire = library.LoadModel("fire");
  EXPECT_EQ(fire.materials[fire.FindMaterial("fire_flame")].diffuse_map, &flame);
  EXPECT_EQ(fire.materials[fire.FindMaterial("fire_flame")].seg_class, SegClass::kFire);
}

TEST(AssetLibrary, ListsItsModels) {
  const TinyAssets assets("assets_list");
  const AssetLibrary library(assets.dir());
  // Every models/*.obj that WriteTinyAssets writes, sorted.
  EXPECT_EQ(library.ModelNames(),
            (std::vector<std::string>{"building_box", "fire", "ground_tile", "marker", "quadrotor",
                                      "smoke", "tower", "tree_box", "vehicle_box"}));
  EXPECT_TRUE(library.HasModel("marker"));
  EXPECT_FALSE(library.HasModel("spaceship"));
}

TEST(AssetLibrary, AMissingModelNamesTheFileAndAssimpsReason) {
  const TinyAssets assets("assets_missing");
  AssetLibrary library(assets.dir());
  const std::string message = LoadError(library, "spaceship");
  EXPECT_NE(message.find((assets.dir() / "models" / "spaceship.obj").string()), std::string::npos)
      << message;
  EXPECT_NE(message.find("Unable to open file"), std::string::npos) << message;  // assimp's words
}

TEST(AssetLibrary, ABrokenModelNamesTheFileAndAssimpsReason) {
  const TinyAssets assets("assets_broken");
  WriteText(assets.dir() / "models" / "broken.obj", "this is not\na wavefront file\n");
  AssetLibrary library(assets.dir());
  const std::string message = LoadError(library, "broken");
  const std::string file = (assets.dir() / "models" / "broken.obj").string() + ": ";
  const std::size_t at = message.find(file);
  ASSERT_NE(at, std::string::npos) << message;
  // After the file, the reason: assimp's words (here its validation's, that the file holds no
  // mesh), or that it gave no triangles.
  const std::string reason = message.substr(at + file.size());
  EXPECT_GE(reason.size(), 12u) << message;
  EXPECT_NE(reason.find_first_not_of(' '), std::string::npos) << message;
}

TEST(AssetLibrary, AMissingTextureNamesTheModelAndTheTexture) {
  const TinyAssets assets("assets_no_texture");
  WriteText(assets.dir() / "models" / "patchy.mtl",
            "newmtl road_patch\nKd 1 1 1\nmap_Kd ../textures/tar.png\n");
  WriteText(assets.dir() / "models" / "patchy.obj",
            "mtllib patchy.mtl\n" + testing::ObjQuad(2.0, 0.0, 1.0, "road_patch"));
  AssetLibrary library(assets.dir());
  const std::string message = LoadError(library, "patchy");
  EXPECT_NE(message.find("patchy.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("tar.png"), std::string::npos) << message;
}

TEST(AssetLibrary, AuthoredAssetsAllLoad) {
  if (!testing::AuthoredAssetsPresent())
    GTEST_SKIP() << "no authored assets in " << UAVSIM_ASSETS_DIR;
  AssetLibrary library(UAVSIM_ASSETS_DIR);
  const std::vector<std::string> names = library.ModelNames();
  ASSERT_GT(names.size(), 10u);  // the town's houses, trees and vehicles, the tower, the UAV
  for (const std::string& name : names) {
    const Model& model = library.LoadModel(name);
    EXPECT_GT(model.triangles(), 0) << name;
    for (const Submesh& s : model.submeshes)
      EXPECT_NE(model.materials[s.material].diffuse_map, nullptr) << name;
  }
}

}  // namespace
}  // namespace uavsim::render
