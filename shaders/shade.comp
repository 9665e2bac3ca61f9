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

// The per-pixel lookups read texel buffers (KernelSpec::texel_bindings):
// lavapipe gathers those without branches, 16 bytes per lane at a time.
layout(binding = SHADE_BINDING_ZBUF) uniform usamplerBuffer zbuf_texels;
layout(binding = SHADE_BINDING_TRIS) uniform usamplerBuffer tri_texels;
layout(binding = SHADE_BINDING_VERTICES) uniform usamplerBuffer vertex_texels;
layout(binding = SHADE_BINDING_MATERIALS) uniform usamplerBuffer material_texels;
layout(binding = SHADE_BINDING_LIGHTS) uniform usamplerBuffer light_texels;
layout(binding = SHADE_BINDING_CORNERS) uniform usamplerBuffer corner_texels;
layout(std430, binding = SHADE_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, binding = SHADE_BINDING_AOVS) writeonly buffer Aovs { AovTexel aovs[]; };
layout(std430, binding = SHADE_BINDING_RUNS) readonly buffer Runs { uint runs[]; };
layout(binding = SHADE_BINDING_LBUF) uniform usamplerBuffer lbuf_texels;
layout(std430, binding = SHADE_BINDING_IMAGE) writeonly buffer Image { uint image[]; };
layout(binding = SHADE_BINDING_SHADOW_MAPS) uniform usamplerBuffer shadow_map_texels;
layout(binding = SHADE_BINDING_SHADOW_TEXELS) uniform usamplerBuffer shadow_texels;
layout(binding = SHADE_BINDING_TEXTURES) uniform usamplerBuffer texture_texels;
layout(binding = SHADE_BINDING_TEXELS) uniform usamplerBuffer texel_words;
layout(constant_id = 0) const uint kFeatures = 0u;  // SHADE_FEATURE_*
layout(constant_id = 1) const uint kOutputs = SHADE_SHOW_SOLID;  // SHADE_WRITE_*, SHADE_SHOW_*
LIGHT_GROUP_CONSTANTS(2)  // constant_id 2-5: kLightGroups
layout(constant_id = 6) const uint kShadowPcf = 0u;  // every shadow map's pcf (shadow.h)
layout(constant_id = 7) const uint kPasses = 1u;  // of a group over the run list (shade.h)
#include "shared/shade_words.h"
#define TEXTURE_HEAD(i) texture_head_at(texture_texels, i)
#define TEXTURE_LEVEL_OFFSET(i, level) texture_level_offset_at(texture_texels, i, level)
#define TEXEL_WORD(i) texelFetch(texel_words, int(i)).x
#include "shared/texture_sample.h"
#define LIGHT_AT(i) light_at(light_texels, i)

layout(push_constant) uniform Push { ShadePush pc; };

#define FETCH_SHADOW(i) packUint2x32(texelFetch(shadow_texels, int(i)).xy)

// The fraction of light l that reaches p (pass 2 of seed 18.3).
float light_visibility(Light l, vec3 p, vec3 n) {
  ShadowMap m = shadow_map_at(shadow_map_texels, shadow_map_of(l.shadow_map - 1u, l.shadow_maps, vec3(l.px, l.py, l.pz), p));
  vec3 to_light;
  incident_light(l, p, to_light);
  float v;
  SHADOW_VISIBILITY(v, m, p, dot(n, to_light), FETCH_SHADOW);
  return v;
}

// p / width without an integer division (lavapipe divides lane by lane): a
// band holds at most 2^24 pixels (GpuRenderer::prepare), so float(p) is exact
// and the float quotient is within 1 of the row, which one step corrects.
uint row_of(uint p) {
  uint y = uint((float(p) + 0.5) / float(pc.width));
  return y * pc.width > p ? y - 1u : (y + 1u) * pc.width <= p ? y + 1u : y;
}

// Pixel p of the band holds a triangle or a line (classify.comp).
void shade_pixel(uint p) {
  uint id = key_id(zbuf_key(zbuf_texels, p));
  if (id < pc.id_begin || id >= pc.id_end) return;  // another chunk's (host/bands.h)
  uint line = (kOutputs & SHADE_SHOW_LINES) != 0u ? texelFetch(lbuf_texels, int(p)).x : 0u;
  if (!needs_shading(id, line, kOutputs)) return;
  vec3 c = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
  AovTexel aov = AovTexel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  if (id != 0u && (kOutputs & SHADE_SHOW_SOLID) != 0u) {
    TriShade t = tri_shade_at(tri_texels, id - 1u - pc.tri_base);
    uint y = row_of(p);
    vec2 ndc = pixel_ndc(int(p - y * pc.width), int(pc.row0 + y), pc.width, pc.height);
    vec3 w = perspective_barycentrics(t, ndc);
    Material m = material_at(material_texels, t.material);
    Vertex v0 = vertex_at(vertex_texels, t.v0 - pc.vertex_base);
    Vertex v1 = vertex_at(vertex_texels, t.v1 - pc.vertex_base);
    Vertex v2 = vertex_at(vertex_texels, t.v2 - pc.vertex_base);
    SurfacePoint s = surface_point(v0, v1, v2, w);
    if ((kFeatures & SHADE_FEATURE_MAPS) != 0u && has_maps(m)) {
      vec3 dw_dx, dw_dy;
      barycentric_steps(t, ndc, pc.width, pc.height, dw_dx, dw_dy);
      apply_maps(m, s.n, v0, v1, v2, w, dw_dx, dw_dy);
    }
    vec3 a = direction_to_eye(vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w), s.p);
    vec3 nf = facing_normal(m, s.n, a);
    // Folded by the constants where the frame has one kind of shading only.
    const bool phong_only = (kFeatures & SHADE_FEATURE_CORNERS) == 0u;
    if ((kFeatures & SHADE_FEATURE_PHONG) != 0u && (phong_only || t.shading == SHADING_PHONG)) {
      if ((kFeatures & SHADE_FEATURE_SHADOWS) != 0u) {
        SUM_LIGHTS_VIS(c, LIGHT_AT, kLightGroups, m, s.p, nf, a, light_visibility);
      } else {
        SUM_LIGHTS(c, LIGHT_AT, kLightGroups, m, s.p, nf, a);
      }
    } else {
      c = corner_shading(t.shading, corners_at(corner_texels, id - 1u - pc.tri_base), w) * corner_modulation(m);
    }
    aov = AovTexel(nf.x, nf.y, nf.z, m.odr, m.odg, m.odb);
  }
  if (line != 0u)
    c = line == LINE_EDGE ? vec3(pc.line_r, pc.line_g, pc.line_b) : albedo(material_at(material_texels, line - LINE_MATERIAL));
  image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap));
  if ((kOutputs & SHADE_WRITE_COLOR) != 0u) color[p] = vec4(c, 1.0);
  if ((kOutputs & SHADE_WRITE_AOVS) != 0u) aovs[p] = aov;
}

// Each group of RUNS_PER_PASS x RUN_PIXELS invocations takes kPasses x
// RUNS_PER_PASS consecutive runs of the list, RUNS_PER_PASS at a time, and the
// next ones a dispatch further on while the list is longer than the dispatch
// (RUN_LIST_MAX_GROUPS).
void main() {
  uint lane = gl_LocalInvocationID.x % RUN_PIXELS;
  const uint per_group = kPasses * RUNS_PER_PASS;
  uint next_chunk = gl_NumWorkGroups.x * per_group - (kPasses - 1u) * RUNS_PER_PASS;
  uint pass = 0u;
  for (uint slot = gl_WorkGroupID.x * per_group + gl_LocalInvocationID.x / RUN_PIXELS; slot < runs[RUN_LIST_COUNT];) {
    uint p = runs[RUN_LIST_HEADER + slot] * RUN_PIXELS + lane;
    if (p < pc.width * pc.rows) shade_pixel(p);
    pass = pass + 1u == kPasses ? 0u : pass + 1u;
    slot += pass == 0u ? next_chunk : RUNS_PER_PASS;
  }
}
