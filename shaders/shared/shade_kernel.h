// GLSL only: what shade.comp and tiles.comp share: the bindings and
// specialization constants of the shading pass and the shading of one pixel
// once its visible triangle is known. A kernel declares, before including it,
// its push constants as `pc` (a ShadePush, shade.h), calls load_frame_constants() at
// the top of main() and then finds each pixel's triangle: shade.comp reads
// the z-buffer, tiles.comp computes it.
#ifndef VKSCAN_SHADE_KERNEL_H
#define VKSCAN_SHADE_KERNEL_H

// The per-pixel lookups read texel buffers (KernelSpec::texel_bindings):
// lavapipe gathers those without branches, 16 bytes per lane at a time.
layout(binding = SHADE_BINDING_TRIS) uniform usamplerBuffer tri_texels;
layout(binding = SHADE_BINDING_VERTICES) uniform usamplerBuffer vertex_texels;
layout(binding = SHADE_BINDING_MATERIALS) uniform usamplerBuffer material_texels;
layout(binding = SHADE_BINDING_LIGHTS) uniform usamplerBuffer light_texels;
layout(binding = SHADE_BINDING_CORNERS) uniform usamplerBuffer corner_texels;
layout(std430, binding = SHADE_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, binding = SHADE_BINDING_AOVS) writeonly buffer Aovs { AovTexel aovs[]; };
layout(std430, binding = SHADE_BINDING_IMAGE) writeonly buffer Image { uint image[]; };
layout(binding = SHADE_BINDING_SHADOW_MAPS) uniform usamplerBuffer shadow_map_texels;
layout(binding = SHADE_BINDING_SHADOW_TEXELS) uniform usamplerBuffer shadow_texels;
layout(binding = SHADE_BINDING_TEXTURES) uniform usamplerBuffer texture_texels;
layout(binding = SHADE_BINDING_TEXELS) uniform usamplerBuffer texel_words;
#ifndef SHADE_KERNEL_NO_POINTS  // tiles.comp: the tile path draws no points (frame.cpp)
layout(binding = SHADE_BINDING_POINT_COLORS) uniform usamplerBuffer point_color_texels;
#endif
layout(constant_id = 0) const uint kFeatures = 0u;               // SHADE_FEATURE_*
layout(constant_id = 1) const uint kOutputs = SHADE_SHOW_SOLID;  // SHADE_WRITE_*, SHADE_SHOW_*
LIGHT_GROUP_CONSTANTS(2)                                         // constant_id 2-6: kLightGroups
layout(constant_id = 7) const uint kShadowPcf = 0u;              // every shadow map's pcf (shadow.h)
layout(constant_id = 8) const uint kPasses =
    1u;  // of a group over the run list (shade.h); tiles per subgroup (tiles.comp)
#include "shared/shade_words.h"
#define TEXTURE_HEAD(i) texture_head_at(texture_texels, i)
#define TEXTURE_LEVEL_OFFSET(i, level) texture_level_offset_at(texture_texels, i, level)
#define TEXEL_PAIR(i) texelFetch(texel_words, int((i) >> 1u)).xy
#include "shared/texture_sample.h"
#define FETCH_LIGHT(i) light_at(light_texels, i)
LIGHT_CACHE(FETCH_LIGHT)
#define LIGHT_AT(i) light_cache[i]

// What every pixel would otherwise load again: the frame's material
// (SHADE_FEATURE_ONE_MATERIAL) or its few materials, and the map of each
// directional or spot light (one each; a point light's six are picked per
// pixel), loaded by load_frame_constants() at the top of main().
const uint kCachedMaterials = (kFeatures >> SHADE_FEATURE_MATERIALS_SHIFT) & 15u;
Material material_cache[MATERIAL_CACHE_MAX];
ShadowMap light_map_cache[kSpotEnd + 1u];
void load_frame_constants() {
  load_lights();
  if ((kFeatures & SHADE_FEATURE_ONE_MATERIAL) != 0u) material_cache[0] = material_at(material_texels, pc.material);
  for (uint j = 0u; j < kCachedMaterials; ++j) material_cache[j] = material_at(material_texels, j);
  if ((kFeatures & SHADE_FEATURE_SHADOWS) == 0u) return;
  for (uint i = kAmbientEnd; i < kSpotEnd; ++i)  // a light without a map takes map 0, never read
    if (i < kDirectionalEnd || i >= kPointEnd)
      light_map_cache[i] = shadow_map_at(shadow_map_texels, max(light_cache[i].shadow_map, 1u) - 1u);
}

// Triangle t's material.
Material material_of(TriShade t) {
  if ((kFeatures & SHADE_FEATURE_ONE_MATERIAL) != 0u) return material_cache[0];
  if (kCachedMaterials == 0u) return material_at(material_texels, t.material);
  Material m = material_cache[0];
  for (uint j = 1u; j < kCachedMaterials; ++j)  // constant bounds: selects, not loads
    if (t.material == j) m = material_cache[j];
  return m;
}

// A shadow texel's depth bits: the high word of its z-buffer key (shadow.h).
#define FETCH_SHADOW(i) texelFetch(shadow_texels, int(i)).y

// The fraction of light l (light i of the frame) that reaches p (pass 2 of textbook 18.3).
float light_visibility(Light l, uint i, vec3 p, vec3 n) {
  ShadowMap m = light_map_cache[i];
  if (i >= kDirectionalEnd && i < kPointEnd) {  // a point light: constant once the light loop is unrolled
    vec3 at = vec3(l.px, l.py, l.pz);
    m = shadow_map_at(shadow_map_texels, shadow_map_of(l.shadow_map - 1u, l.shadow_maps, at, p));
  }
  vec3 to_light;
  incident_light(l, p, to_light);
  float v;
  SHADOW_VISIBILITY(v, m, p, dot(n, to_light), FETCH_SHADOW);
  return v;
}

// What shading a pixel of triangle `id` (> 0) reads of it: its record, its
// material, its three vertices and (where the frame has flat or Gouraud
// triangles) its lit corners. The tile path loads them once per tile where a
// tile shows one triangle; unused fields cost nothing (their fetches are dead).
struct ShadeInputs {
  TriShade t;
  Material m;
  Vertex v0, v1, v2;
  Corners corners;
};
ShadeInputs shade_inputs(uint id) {
  ShadeInputs s;
  s.t = tri_shade_at(tri_texels, id - 1u - pc.tri_base);
  s.m = material_of(s.t);
  s.v0 = vertex_at(vertex_texels, s.t.v0 - pc.vertex_base);
  s.v1 = vertex_at(vertex_texels, s.t.v1 - pc.vertex_base);
  s.v2 = vertex_at(vertex_texels, s.t.v2 - pc.vertex_base);
  if ((kFeatures & SHADE_FEATURE_CORNERS) != 0u) s.corners = corners_at(corner_texels, id - 1u - pc.tri_base);
  return s;
}

// The linear color of pixel (x, y) of the band (y counts the band's rows) of
// the triangle whose inputs are `s`, and its normal and albedo AOVs.
vec3 shade_surface(uint x, uint y, ShadeInputs s, out AovTexel aov) {
  vec3 c;
  vec2 ndc = pixel_ndc(int(x), int(pc.row0 + y), pc.width, pc.height);
  vec3 w = perspective_barycentrics(s.t, ndc);
  Material m = s.m;
  SurfacePoint sp = surface_point(s.v0, s.v1, s.v2, w);
  if ((kFeatures & SHADE_FEATURE_MAPS) != 0u && has_maps(m)) {
    vec3 dw_dx, dw_dy;
    barycentric_steps(s.t, ndc, pc.width, pc.height, dw_dx, dw_dy);
    apply_maps(m, sp.n, s.v0, s.v1, s.v2, w, dw_dx, dw_dy);
  }
  // Lit corners took their vertices' colors already; they still take the map's.
  vec3 modulation = corner_modulation(m);
  if ((kFeatures & SHADE_FEATURE_VERTEX_OD) != 0u && s.t.vertex_od != 0u)
    m = with_vertex_od(m, vertex_od(s.v0) * w.x + vertex_od(s.v1) * w.y + vertex_od(s.v2) * w.z);
  vec3 a = direction_to_eye(vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w), sp.p);
  vec3 nf = facing_normal(m, sp.n, a);
  // Folded by the constants where the frame has one kind of shading only.
  const bool phong_only = (kFeatures & SHADE_FEATURE_CORNERS) == 0u;
  if ((kFeatures & SHADE_FEATURE_PHONG) != 0u && (phong_only || s.t.shading == SHADING_PHONG)) {
    if ((kFeatures & SHADE_FEATURE_SHADOWS) != 0u) {
      SUM_LIGHTS_VIS(c, LIGHT_AT, kLightGroups, m, sp.p, nf, a, light_visibility);
    } else {
      SUM_LIGHTS(c, LIGHT_AT, kLightGroups, m, sp.p, nf, a);
    }
  } else {
    c = corner_shading(s.t.shading, s.corners, w) * modulation;
  }
  aov = AovTexel(nf.x, nf.y, nf.z, m.odr, m.odg, m.odb);
  return c;
}

// The linear color of pixel (x, y) of the band showing triangle `id` (0: the
// background) and line buffer entry `line`, and its AOVs; the kernel stores them.
vec3 shade_visible(uint x, uint y, uint id, uint line, out AovTexel aov) {
  vec3 c = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
  aov = AovTexel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
#ifndef SHADE_KERNEL_NO_POINTS
  if ((kFeatures & SHADE_FEATURE_POINTS) != 0u && id >= pc.point_id_base) {  // a point: its color, unlit
    c = F4_(TEXEL_(point_color_texels, id - pc.point_id_base)).xyz;
    aov = AovTexel(0.0, 0.0, 0.0, c.x, c.y, c.z);
  } else
#endif
      if (id != 0u && (kOutputs & SHADE_SHOW_SOLID) != 0u) {
    c = shade_surface(x, y, shade_inputs(id), aov);
  }
  if (line != 0u)
    c = line == LINE_EDGE ? vec3(pc.line_r, pc.line_g, pc.line_b)
                          : albedo(material_at(material_texels, line - LINE_MATERIAL));
  return c;
}

#endif
