// Meshes the renderer makes from the assets or from nothing: levels of detail, the ground as a
// grid, the scorched patch under a fire.
#pragma once

#include "uavsim/render/asset_library.h"

namespace uavsim::render {

/// A coarser model by vertex clustering: the model's box is cut into `cells` x `cells` x
/// `cells` cells, each submesh's vertices in one cell merge into one (mean position and normal,
/// the first one's UV), and triangles that collapse are dropped. Materials and bounds are the
/// model's.
Model ClusterVertices(const Model& model, int cells);

/// The ground tile as a grid of `cells` x `cells` squares over its footprint, with its materials
/// and its UVs (an affine map of x and y, fitted to its first triangle), so that per-vertex
/// shading can vary across a region.
Model GroundGrid(const Model& tile, int cells);

/// A unit disc with a ragged rim of `sides` vertices, facing up at z = 0, one texture repeat
/// across; material 0 is the caller's to set.
Model ScorchDisc(int sides);

}  // namespace uavsim::render
