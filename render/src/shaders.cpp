#include "shaders.h"

namespace uavsim::render::shaders {

const char* const kMeshVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 i_position;  // xyz, w unused
layout(location = 4) in vec4 i_rotation;  // unit quaternion (x, y, z, w)
layout(location = 5) in vec4 i_scale;     // xyz, w unused

uniform mat4 u_view_proj;
uniform sampler2D u_macro_map;
// Ground: modulated by the macro texture, from this mipmap level (the next for the finer scale);
// < 0: not modulated.
uniform float u_macro_level;
uniform vec3 u_eye;
uniform vec3 u_sun_dir;
uniform vec3 u_sun_rgb;
uniform vec3 u_ambient_rgb;
uniform float u_haze_density;

out vec3 v_light;  // irradiance: sky plus sun on the face
out float v_clear;  // fraction of the colour that is not haze
out vec2 v_uv;

vec3 Rotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}

void main() {
  vec3 world = i_position.xyz + Rotate(i_rotation, a_position * i_scale.xyz);
  // (R S)^-T = R S^-1: exact for non-uniform scale.
  vec3 n = normalize(Rotate(i_rotation, a_normal / i_scale.xyz));
  // Lit and hazed per vertex: the faces are flat and small against the haze's scale, and
  // llvmpipe runs vertex shaders far less often than fragment shaders here.
  v_light = u_ambient_rgb + u_sun_rgb * max(dot(n, u_sun_dir), 0.0);
  // The macro texture, seamless, at two scales that do not divide the 125 m regions, so it is
  // continuous over the map and no two regions look alike; each half of 2 x macro. It varies
  // over tens of metres, so it is sampled at the ground grid's vertices from the mipmap levels
  // whose texels are about the grid's spacing: 4 and 5 for 16 m, one level coarser for 31 m.
  if (u_macro_level >= 0.0) {
    v_light *= textureLod(u_macro_map, world.xy / 337.0, u_macro_level).rgb +
               textureLod(u_macro_map, world.xy / 97.0 + vec2(0.37, 0.61), u_macro_level + 1.0).rgb;
  }
  v_clear = exp(-u_haze_density * distance(world, u_eye));
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(world, 1.0);
}
)";

const char* const kMeshFragment = R"(
in vec3 v_light;
in float v_clear;
in vec2 v_uv;

uniform sampler2D u_diffuse_map;
uniform sampler2D u_emissive_map;
uniform vec3 u_diffuse;
uniform vec3 u_emissive;
uniform bool u_emissive_only;  // emissive materials are drawn unlit, at their own colour
uniform float u_class;         // class id / 255
uniform vec3 u_haze_rgb;

layout(location = 0) out vec4 o_colour;
layout(location = 1) out vec4 o_class;

void main() {
  vec3 c;
  if (u_emissive_only) {
    c = u_emissive * texture(u_emissive_map, v_uv).rgb;
  } else {
    vec4 albedo = texture(u_diffuse_map, v_uv);
#ifdef ALPHA_CUTOUT
    if (albedo.a < 0.5) discard;
#endif
    c = u_diffuse * albedo.rgb * v_light;
  }
  // Alpha 0: the colour buffer's alpha collects smoke coverage only.
  o_colour = vec4(mix(u_haze_rgb, c, v_clear), 0.0);
  o_class = vec4(u_class, 0.0, 0.0, 1.0);
}
)";

const char* const kSpriteVertex = R"(
layout(location = 0) in vec2 a_corner;    // [-1, 1]^2
layout(location = 1) in vec4 i_centre;    // xyz, half height
layout(location = 2) in vec4 i_shape;     // half width, rotation [rad], layer, opacity
layout(location = 3) in vec4 i_tint;      // rgb, layers (merged smoke puffs; 0 or 1: one)

uniform mat4 u_view_proj;
// The sprite's plane: the camera's for billboards, the ground's for decals.
uniform vec3 u_axis_right;
uniform vec3 u_axis_up;
uniform vec3 u_eye;
uniform float u_haze_density;

out float v_clear;
out vec2 v_uv;
flat out float v_layer;
flat out float v_opacity;
flat out vec3 v_tint;
flat out float v_layers;

void main() {
  float c = cos(i_shape.y), s = sin(i_shape.y);
  vec2 k = vec2(c * a_corner.x - s * a_corner.y, s * a_corner.x + c * a_corner.y);
  vec3 world = i_centre.xyz + u_axis_right * (k.x * i_shape.x) + u_axis_up * (k.y * i_centre.w);
  v_clear = exp(-u_haze_density * distance(world, u_eye));
  // Texture rows run top first: the top of the image is the top of the sprite.
  v_uv = vec2(0.5 + 0.5 * a_corner.x, 0.5 - 0.5 * a_corner.y);
  v_layer = i_shape.z;
  v_opacity = i_shape.w;
  v_tint = i_tint.rgb;
  v_layers = i_tint.w;
  gl_Position = u_view_proj * vec4(world, 1.0);
}
)";

const char* const kSpriteFragment = R"(
in float v_clear;
in vec2 v_uv;
flat in float v_layer;
flat in float v_opacity;
flat in vec3 v_tint;
flat in float v_layers;

uniform sampler2DArray u_sprites;
uniform int u_mode;  // 0 emissive (flames, embers), 1 added light (glow), 2 lit (smoke)
uniform float u_class;
uniform float u_class_opacity;  // alpha from which a fragment takes the class
uniform vec3 u_light;  // what lights smoke: sky light plus part of the sun
uniform vec3 u_haze_rgb;

layout(location = 0) out vec4 o_colour;
layout(location = 1) out vec4 o_class;

void main() {
  vec4 t = texture(u_sprites, vec3(v_uv, v_layer));
  float a = t.a * v_opacity;
  // A run of merged puffs lets through what its layers would, one behind the other.
  if (v_layers > 1.0) a = 1.0 - pow(1.0 - a, v_layers);
  if (a < 0.002) discard;  // under half a step of 8-bit colour
  if (u_mode == 1) {
    o_colour = vec4(t.rgb * v_tint * (a * v_clear), 0.0);
    o_class = vec4(0.0);  // light adds no class: the class under it stays
    return;
  }
  vec3 c = t.rgb * v_tint;
  if (u_mode == 2) c *= u_light;
  o_colour = vec4(mix(u_haze_rgb, c, v_clear), a);
  o_class = vec4(u_class, 0.0, 0.0, a >= u_class_opacity ? 1.0 : 0.0);
}
)";

const char* const kTrivialVertex = R"(
layout(location = 0) in vec3 a_position;
void main() { gl_Position = vec4(a_position, 1.0); }
)";

const char* const kTrivialFragment = R"(
layout(location = 0) out vec4 o_colour;
layout(location = 1) out vec4 o_class;
void main() {
  o_colour = vec4(0.8, 0.5, 0.2, 1.0);
  o_class = vec4(1.0 / 255.0, 0.0, 0.0, 1.0);
}
)";

}  // namespace uavsim::render::shaders
