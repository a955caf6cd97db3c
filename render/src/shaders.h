// GLSL 330 core sources of the renderer's programs.
#pragma once

namespace uavsim::render::shaders {

/// Instanced meshes: per-vertex position, normal, uv (locations 0-2); per-instance position,
/// rotation quaternion and scale (locations 3-5).
/// Lambert + ambient from the sun (emissive materials unlit), exponential haze; writes colour
/// with alpha 0 and the material's class.
extern const char* const kMeshVertex;
/// The mesh fragment shader; `#define ALPHA_CUTOUT` before it discards texels under half alpha.
extern const char* const kMeshFragment;

/// Sprites in a plane given per draw (the camera's, or the ground's for decals): a unit quad
/// (location 0) and per-instance centre + half height, half width + rotation + texture layer +
/// opacity, tint (locations 1-3).
extern const char* const kSpriteVertex;
/// Flames and embers (emissive), glows (added light) and smoke (lit), from one texture array.
extern const char* const kSpriteFragment;

/// The raw baseline loop's trivial program: position in, a constant colour out and a class id into
/// attachment 1, so that a draw fills both attachments as a dataset frame's does.
extern const char* const kTrivialVertex;
extern const char* const kTrivialFragment;

}  // namespace uavsim::render::shaders
