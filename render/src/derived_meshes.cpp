#include "derived_meshes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include <Eigen/LU>

#include "uavsim/world/random.h"

namespace uavsim::render {

Model ClusterVertices(const Model& model, int cells) {
  Model out;
  out.name = model.name + " lod";
  out.file = model.file;
  out.materials = model.materials;
  out.bounds_min = model.bounds_min;
  out.bounds_max = model.bounds_max;
  out.sphere_centre = model.sphere_centre;
  out.sphere_radius_m = model.sphere_radius_m;
  const Eigen::Vector3f extent = (model.bounds_max - model.bounds_min).cwiseMax(1e-6f);
  const auto cell_of = [&](const Vertex& v) {
    const Eigen::Vector3f p(v.position_m[0], v.position_m[1], v.position_m[2]);
    const Eigen::Vector3f t =
        (p - model.bounds_min).cwiseQuotient(extent) * static_cast<float>(cells);
    const auto c = [&](float x) { return std::clamp(static_cast<int>(x), 0, cells - 1); };
    return std::make_tuple(c(t.x()), c(t.y()), c(t.z()));
  };
  for (const Submesh& s : model.submeshes) {
    // Per submesh, so every merged vertex keeps a UV of its own material.
    std::map<std::tuple<int, int, int>, std::uint32_t> merged;
    const std::size_t base = out.vertices.size();
    std::vector<int> members;  // vertices merged into each new vertex of this submesh
    std::vector<std::uint32_t> remap(model.vertices.size(), 0);
    std::vector<bool> seen(model.vertices.size(), false);
    for (std::uint32_t k = s.first_index; k < s.first_index + s.index_count; ++k) {
      const std::uint32_t i = model.indices[k];
      if (seen[i]) continue;
      seen[i] = true;
      const Vertex& v = model.vertices[i];
      auto [it, fresh] =
          merged.emplace(cell_of(v), static_cast<std::uint32_t>(out.vertices.size()));
      if (fresh) {
        out.vertices.push_back(v);
        members.push_back(1);
      } else {
        // Running mean of position and sum of normals (normalised below).
        Vertex& m = out.vertices[it->second];
        const float n = static_cast<float>(++members[it->second - base]);
        for (int a = 0; a < 3; ++a) {
          m.position_m[a] += (v.position_m[a] - m.position_m[a]) / n;
          m.normal[a] += v.normal[a];
        }
      }
      remap[i] = it->second;
    }
    Submesh coarse;
    coarse.material = s.material;
    coarse.first_index = static_cast<std::uint32_t>(out.indices.size());
    for (std::uint32_t k = s.first_index; k < s.first_index + s.index_count; k += 3) {
      const std::uint32_t a = remap[model.indices[k]], b = remap[model.indices[k + 1]],
                          c = remap[model.indices[k + 2]];
      if (a == b || b == c || a == c) continue;
      out.indices.insert(out.indices.end(), {a, b, c});
    }
    coarse.index_count = static_cast<std::uint32_t>(out.indices.size()) - coarse.first_index;
    if (coarse.index_count > 0) out.submeshes.push_back(coarse);
  }
  for (Vertex& v : out.vertices) {
    const float n = std::sqrt(v.normal[0] * v.normal[0] + v.normal[1] * v.normal[1] +
                              v.normal[2] * v.normal[2]);
    if (n > 1e-6f) {
      for (float& x : v.normal) x /= n;
    } else {
      v.normal = {0.0f, 0.0f, 1.0f};  // opposite faces cancelled: light it as if facing up
    }
  }
  return out;
}

Model GroundGrid(const Model& tile, int cells) {
  Model grid;
  grid.name = tile.name + " grid";
  grid.materials = tile.materials;
  // uv = A [x y 1]^T from the first triangle's three vertices.
  Eigen::Matrix3d xy1, uv1;
  for (int k = 0; k < 3; ++k) {
    const Vertex& v = tile.vertices[tile.indices[k]];
    xy1.col(k) << v.position_m[0], v.position_m[1], 1.0;
    uv1.col(k) << v.uv[0], v.uv[1], 1.0;
  }
  const Eigen::Matrix3d uv_of_xy = uv1 * xy1.inverse();
  const Eigen::Vector3f lo = tile.bounds_min, hi = tile.bounds_max;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const double x = lo.x() + (hi.x() - lo.x()) * i / cells,
                   y = lo.y() + (hi.y() - lo.y()) * j / cells;
      const Eigen::Vector3d uv = uv_of_xy * Eigen::Vector3d(x, y, 1.0);
      Vertex v;
      v.position_m = {static_cast<float>(x), static_cast<float>(y), lo.z()};
      v.normal = {0.0f, 0.0f, 1.0f};
      v.uv = {static_cast<float>(uv.x()), static_cast<float>(uv.y())};
      grid.vertices.push_back(v);
    }
  }
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (cells + 1) + i), b = a + 1;
      const auto c = a + static_cast<std::uint32_t>(cells + 1), d = c + 1;
      grid.indices.insert(grid.indices.end(), {a, b, d, a, d, c});  // counter-clockwise from above
    }
  }
  grid.submeshes.push_back(
      {tile.submeshes.front().material, 0, static_cast<std::uint32_t>(grid.indices.size())});
  grid.bounds_min = tile.bounds_min;
  grid.bounds_max = tile.bounds_max;
  grid.sphere_centre = tile.sphere_centre;
  grid.sphere_radius_m = tile.sphere_radius_m;
  return grid;
}

Model ScorchDisc(int sides) {
  Model disc;
  disc.name = "scorch disc";
  const auto vertex = [](double x, double y) {
    Vertex v;
    v.position_m = {static_cast<float>(x), static_cast<float>(y), 0.0f};
    v.normal = {0.0f, 0.0f, 1.0f};
    // One texture repeat across the disc.
    v.uv = {static_cast<float>(0.5 + 0.5 * x), static_cast<float>(0.5 + 0.5 * y)};
    return v;
  };
  disc.vertices.push_back(vertex(0.0, 0.0));
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    const double r = 0.8 + 0.2 * world::Hash01(k + 1);
    disc.vertices.push_back(vertex(r * std::cos(a), r * std::sin(a)));
  }
  for (int k = 0; k < sides; ++k) {
    disc.indices.insert(disc.indices.end(), {0u, static_cast<std::uint32_t>(1 + k),
                                             static_cast<std::uint32_t>(1 + (k + 1) % sides)});
  }
  disc.submeshes.push_back({0, 0, static_cast<std::uint32_t>(disc.indices.size())});
  disc.bounds_min = Eigen::Vector3f(-1, -1, 0);
  disc.bounds_max = Eigen::Vector3f(1, 1, 0);
  disc.sphere_radius_m = 1.0f;
  return disc;
}

}  // namespace uavsim::render
