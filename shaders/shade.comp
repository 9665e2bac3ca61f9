#version 460
// Shading from the visibility buffer (seed 18.2): each pixel looks up the
// triangle that won its z-buffer entry, recomputes that triangle's
// perspective-correct barycentrics, applies its texture, procedural and bump
// maps (seed 18.4), shades it flat, Gouraud or Phong, and writes the 8-bit
// sRGB pixel (after exposure and tone map) and, if asked, the linear color
// and the normal and albedo AOVs.
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = SHADE_BINDING_ZBUF) readonly buffer ZBuf { uint64_t zbuf[]; };
layout(std430, binding = SHADE_BINDING_TRIS) readonly buffer Tris { TriShade tris[]; };
layout(std430, binding = SHADE_BINDING_VERTICES) readonly buffer Vertices { Vertex vertices[]; };
layout(std430, binding = SHADE_BINDING_MATERIALS) readonly buffer Materials { Material materials[]; };
layout(std430, binding = SHADE_BINDING_LIGHTS) readonly buffer Lights { Light lights[]; };
layout(std430, binding = SHADE_BINDING_CORNERS) readonly buffer CornerColors { Corners corners[]; };
layout(std430, binding = SHADE_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, binding = SHADE_BINDING_AOVS) writeonly buffer Aovs { AovTexel aovs[]; };
layout(std430, binding = SHADE_BINDING_COUNTERS) buffer Counters { uint covered; };
layout(std430, binding = SHADE_BINDING_LBUF) readonly buffer LBuf { uint lbuf[]; };
layout(std430, binding = SHADE_BINDING_IMAGE) writeonly buffer Image { uint image[]; };
layout(std430, binding = SHADE_BINDING_SHADOW_MAPS) readonly buffer ShadowMaps { ShadowMap shadow_maps[]; };
layout(std430, binding = SHADE_BINDING_SHADOW_TEXELS) readonly buffer ShadowTexels { uint64_t shadow_texels[]; };
layout(std430, binding = SHADE_BINDING_TEXTURES) readonly buffer Textures { TextureInfo textures[]; };
layout(std430, binding = SHADE_BINDING_TEXELS) readonly buffer Texels { uint texels[]; };
#include "shared/texture_sample.h"

layout(push_constant) uniform Push { ShadePush pc; };
layout(constant_id = 0) const uint kFeatures = 0u;  // SHADE_FEATURE_*

#define FETCH_SHADOW(i) shadow_texels[i]

// The fraction of light li that reaches p (pass 2 of seed 18.3).
float light_visibility(uint li, vec3 p, vec3 n) {
  Light l = lights[li];
  ShadowMap m = shadow_maps[shadow_map_of(l.shadow_map - 1u, l.shadow_maps, vec3(l.px, l.py, l.pz), p)];
  vec3 to_light;
  incident_light(l, p, to_light);
  float v;
  SHADOW_VISIBILITY(v, m, p, dot(n, to_light), FETCH_SHADOW);
  return v;
}

void main() {
  uint p = LINEAR_INVOCATION;
  bool inside = p < pc.width * pc.rows;
  uint id = inside ? key_id(zbuf[p]) : 0u;
  bool mine = inside && id >= pc.id_begin && id < pc.id_end;
  // Count covered pixels with one atomic per subgroup, not one per pixel.
  uint n = subgroupBallotBitCount(subgroupBallot(mine && id != 0u));
  if (subgroupElect() && n != 0u) atomicAdd(covered, n);
  if (!mine) return;
  vec3 c = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
  AovTexel aov = AovTexel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  if (id != 0u && (pc.outputs & SHADE_SHOW_SOLID) != 0u) {
    TriShade t = tris[id - 1u - pc.tri_base];
    vec2 ndc = pixel_ndc(int(p % pc.width), int(pc.row0 + p / pc.width), pc.width, pc.height);
    vec3 w = perspective_barycentrics(t, ndc);
    Material m = materials[t.material];
    Vertex v0 = vertices[t.v0 - pc.vertex_base], v1 = vertices[t.v1 - pc.vertex_base],
           v2 = vertices[t.v2 - pc.vertex_base];
    SurfacePoint s = surface_point(v0, v1, v2, w);
    if ((kFeatures & SHADE_FEATURE_MAPS) != 0u && has_maps(m)) {
      vec3 dw_dx, dw_dy;
      barycentric_steps(t, ndc, pc.width, pc.height, dw_dx, dw_dy);
      apply_maps(m, s.n, v0, v1, v2, w, dw_dx, dw_dy);
    }
    vec3 a = direction_to_eye(vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w), s.p);
    vec3 nf = facing_normal(m, s.n, a);
    if (t.shading == SHADING_PHONG) {
      if ((kFeatures & SHADE_FEATURE_SHADOWS) != 0u) {
        SUM_LIGHTS_VIS(c, lights, pc.light_count, m, s.p, nf, a, light_visibility);
      } else {
        SUM_LIGHTS(c, lights, pc.light_count, m, s.p, nf, a);
      }
    } else {
      c = corner_shading(t.shading, corners[id - 1u - pc.tri_base], w) * corner_modulation(m);
    }
    aov = AovTexel(nf.x, nf.y, nf.z, m.odr, m.odg, m.odb);
  }
  uint line = (pc.outputs & SHADE_SHOW_LINES) != 0u ? lbuf[p] : 0u;
  if (line != 0u) c = line == LINE_EDGE ? vec3(pc.line_r, pc.line_g, pc.line_b) : albedo(materials[line - LINE_MATERIAL]);
  image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap));
  if ((pc.outputs & SHADE_WRITE_COLOR) != 0u) color[p] = vec4(c, 1.0);
  if ((pc.outputs & SHADE_WRITE_AOVS) != 0u) aovs[p] = aov;
}
