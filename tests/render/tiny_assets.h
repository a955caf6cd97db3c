// Tiny assets written by the tests themselves, so the renderer's tests do not depend on the
// authored ones: a 125 m ground tile, a marker, boxes for a house, a tree, a car, a tower and a
// quadrotor, fire and smoke materials, and flat-colour PNG textures.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"
#include "uavsim/render/image.h"

namespace uavsim::render::testing {

/// Colours of the tiny textures, for tests that look for them in frames.
inline constexpr std::array<std::uint8_t, 3> kGrassRgb = {60, 140, 50};
inline constexpr std::array<std::uint8_t, 3> kFlameRgb = {255, 170, 40};
inline constexpr std::array<std::uint8_t, 3> kMarkerRgb = {255, 0, 255};

/// An axis-aligned box standing on z = z0 (or centred on it), triangles counter-clockwise seen
/// from outside, one material, as OBJ text with its own vertex numbering from `first_vertex`.
inline std::string ObjBox(double sx, double sy, double sz, double z0, const std::string& material,
                          int* first_vertex) {
  std::ostringstream obj;
  const double x[2] = {-sx / 2, sx / 2}, y[2] = {-sy / 2, sy / 2}, z[2] = {z0, z0 + sz};
  for (int k = 0; k < 8; ++k)
    obj << "v " << x[k & 1] << " " << y[(k >> 1) & 1] << " " << z[k >> 2] << "\n";
  // Faces by corner index (bit 0 x, bit 1 y, bit 2 z), counter-clockwise from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const char* normals[6] = {"0 0 -1", "0 0 1", "0 -1 0", "0 1 0", "-1 0 0", "1 0 0"};
  obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  for (int f = 0; f < 6; ++f) obj << "vn " << normals[f] << "\n";
  obj << "usemtl " << material << "\n";
  const int v0 = *first_vertex;
  for (int f = 0; f < 6; ++f) {
    const int* q = faces[f];
    const auto corner = [&](int i, int uv) {
      return std::to_string(v0 + q[i]) + "/" + std::to_string((v0 / 8) * 4 + uv + 1) + "/" +
             std::to_string((v0 / 8) * 6 + f + 1);
    };
    obj << "f " << corner(0, 0) << " " << corner(1, 1) << " " << corner(2, 2) << "\n";
    obj << "f " << corner(0, 0) << " " << corner(2, 2) << " " << corner(3, 3) << "\n";
  }
  *first_vertex += 8;
  return obj.str();
}

/// A horizontal square of side `side` at height z, facing up.
inline std::string ObjQuad(double side, double z, double uv_repeat, const std::string& material) {
  std::ostringstream obj;
  const double h = side / 2;
  obj << "v " << -h << " " << -h << " " << z << "\nv " << h << " " << -h << " " << z << "\nv " << h
      << " " << h << " " << z << "\nv " << -h << " " << h << " " << z << "\n";
  obj << "vt 0 0\nvt " << uv_repeat << " 0\nvt " << uv_repeat << " " << uv_repeat << "\nvt 0 "
      << uv_repeat << "\nvn 0 0 1\nusemtl " << material << "\n";
  obj << "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
  return obj.str();
}

/// An MTL material: a diffuse map, or an emissive one drawn unlit.
inline std::string MtlMaterial(const std::string& name, const std::string& texture, bool emissive) {
  std::string m = "newmtl " + name + "\nKd 1 1 1\nd 1.0\nmap_Kd ../textures/" + texture + "\n";
  if (emissive) m += "Ke 1 1 1\nmap_Ke ../textures/" + texture + "\n";
  return m;
}

inline RgbaImage Solid(int size, std::array<std::uint8_t, 3> rgb, std::uint8_t alpha) {
  RgbaImage image{size, size, {}};
  for (int i = 0; i < size * size; ++i)
    image.rgba.insert(image.rgba.end(), {rgb[0], rgb[1], rgb[2], alpha});
  return image;
}

/// A disc of `rgb` fading to transparent at the edge of the image, like flame and smoke textures.
inline RgbaImage Disc(int size, std::array<std::uint8_t, 3> rgb, double peak_alpha) {
  RgbaImage image{size, size, {}};
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double r = std::hypot((x + 0.5) / size - 0.5, (y + 0.5) / size - 0.5) / 0.5;
      const double a = r < 0.6 ? peak_alpha : r < 1.0 ? peak_alpha * (1.0 - r) / 0.4 : 0.0;
      image.rgba.insert(image.rgba.end(),
                        {rgb[0], rgb[1], rgb[2], static_cast<std::uint8_t>(std::lround(255 * a))});
    }
  }
  return image;
}

inline void WriteText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

/// Writes the tiny assets into `dir` (models/ and textures/).
inline void WriteTinyAssets(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "models");
  std::filesystem::create_directories(dir / "textures");
  const auto t = [&](const std::string& name) { return dir / "textures" / name; };
  WritePng(t("grass.png"), Solid(8, kGrassRgb, 255));
  WritePng(t("dirt.png"), Solid(8, {120, 100, 70}, 255));
  WritePng(t("burnt.png"), Solid(8, {40, 32, 28}, 255));
  WritePng(t("marker.png"), Solid(8, kMarkerRgb, 255));
  WritePng(t("roof.png"), Solid(8, {150, 150, 160}, 255));
  WritePng(t("leaves.png"), Solid(8, {30, 90, 30}, 255));
  WritePng(t("paint.png"), Solid(8, {40, 60, 200}, 255));
  WritePng(t("steel.png"), Solid(8, {180, 180, 180}, 255));
  WritePng(t("panel.png"), Solid(8, {20, 30, 90}, 255));
  WritePng(t("body.png"), Solid(8, {30, 30, 30}, 255));
  WritePng(t("flame_0.png"), Disc(32, kFlameRgb, 1.0));
  WritePng(t("flame_1.png"), Disc(32, {255, 140, 30}, 1.0));
  WritePng(t("ember.png"), Disc(32, {200, 60, 10}, 1.0));
  WritePng(t("glow.png"), Disc(32, {250, 140, 40}, 0.6));
  WritePng(t("smoke.png"), Disc(32, {150, 150, 150}, 0.75));

  const auto m = [&](const std::string& name) { return dir / "models" / name; };
  WriteText(m("ground_tile.mtl"), MtlMaterial("ground_grass", "grass.png", false) +
                                      MtlMaterial("ground_dirt", "dirt.png", false) +
                                      MtlMaterial("ground_burnt", "burnt.png", false));
  WriteText(m("ground_tile.obj"),
            "mtllib ground_tile.mtl\n" + ObjQuad(125.0, 0.0, 8.0, "ground_grass"));
  WriteText(m("marker.mtl"), MtlMaterial("marker", "marker.png", true));
  WriteText(m("marker.obj"), "mtllib marker.mtl\n" + ObjQuad(1.0, 0.0, 1.0, "marker"));
  WriteText(m("fire.mtl"), MtlMaterial("fire_ember", "ember.png", true) +
                               MtlMaterial("fire_glow", "glow.png", true) +
                               MtlMaterial("fire_flame", "flame_0.png", true));
  WriteText(m("fire.obj"), "mtllib fire.mtl\n" + ObjQuad(3.0, 0.04, 1.0, "fire_ember"));
  WriteText(m("smoke.mtl"), MtlMaterial("smoke_grey", "smoke.png", false));
  WriteText(m("smoke.obj"), "mtllib smoke.mtl\n" + ObjQuad(4.0, 5.0, 1.0, "smoke_grey"));
  int v = 1;
  WriteText(m("building_box.mtl"), MtlMaterial("building_roof_grey", "roof.png", false));
  WriteText(m("building_box.obj"),
            "mtllib building_box.mtl\n" + ObjBox(10, 8, 6, 0, "building_roof_grey", &v));
  v = 1;
  WriteText(m("tree_box.mtl"), MtlMaterial("tree_leaves", "leaves.png", false));
  WriteText(m("tree_box.obj"), "mtllib tree_box.mtl\n" + ObjBox(4, 4, 6, 0, "tree_leaves", &v));
  v = 1;
  WriteText(m("vehicle_box.mtl"), MtlMaterial("vehicle_paint_blue", "paint.png", false));
  WriteText(m("vehicle_box.obj"),
            "mtllib vehicle_box.mtl\n" + ObjBox(4.5, 1.8, 1.5, 0, "vehicle_paint_blue", &v));
  v = 1;
  WriteText(m("tower.mtl"), MtlMaterial("tower_lattice", "steel.png", false) +
                                MtlMaterial("panel_charging", "panel.png", false));
  WriteText(m("tower.obj"), "mtllib tower.mtl\n" + ObjBox(2, 2, 30, 0, "tower_lattice", &v) +
                                ObjBox(1.5, 1.5, 0.1, 30, "panel_charging", &v));
  v = 1;
  WriteText(m("quadrotor.mtl"), MtlMaterial("uav_body", "body.png", false));
  WriteText(m("quadrotor.obj"),
            "mtllib quadrotor.mtl\n" + ObjBox(0.5, 0.5, 0.12, -0.06, "uav_body", &v));
}

/// A scratch folder holding the tiny assets, removed afterwards.
class TinyAssets {
 public:
  explicit TinyAssets(const std::string& name) : scratch_(name) {
    WriteTinyAssets(scratch_.path());
  }
  const std::filesystem::path& dir() const { return scratch_.path(); }

 private:
  uavsim::testing::ScratchDir scratch_;
};

/// The authored assets of the source tree, when they are there.
inline bool AuthoredAssetsPresent() {
  return std::filesystem::is_regular_file(std::filesystem::path(UAVSIM_ASSETS_DIR) / "models" /
                                          "ground_tile.obj");
}

}  // namespace uavsim::render::testing
