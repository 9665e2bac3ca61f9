#version 460
// Baseline fragment stage: Phong shading per pixel, the same formulas as shade.comp,
// with the same shadow test and maps where the frame has them.
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"
#include "shared/shade.h"

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 2) in vec2 texture_st;
layout(location = 3) in vec3 model_position;
layout(location = 0) out vec4 color;

// Read as texel buffers, as shade.comp reads them (lavapipe gathers those fastest).
layout(binding = BASELINE_BINDING_MATERIALS) uniform usamplerBuffer material_texels;
layout(binding = BASELINE_BINDING_LIGHTS) uniform usamplerBuffer light_texels;
layout(binding = BASELINE_BINDING_TRI_MATERIAL) uniform usamplerBuffer tri_material;
layout(binding = BASELINE_BINDING_SHADOW_MAPS) uniform usamplerBuffer shadow_map_texels;
layout(binding = BASELINE_BINDING_SHADOW_DEPTH) uniform sampler2DArray shadow_depth;
layout(binding = BASELINE_BINDING_TEXTURE) uniform sampler2D color_map;
#include "shared/shade_words.h"

layout(push_constant) uniform Push { BaselinePush push; };
BaselinePush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)
LIGHT_GROUP_CONSTANTS(0)  // constant_id 0-4: kLightGroups, as shade.comp's
layout(constant_id = BASELINE_CONSTANT_FEATURES) const uint kFeatures = 0u;
layout(constant_id = BASELINE_CONSTANT_PCF) const uint kShadowPcf = 0u;  // shadow.h's PCF_RADIUS
#define FETCH_LIGHT(i) light_at(light_texels, i)
LIGHT_CACHE(FETCH_LIGHT)  // as shade.comp reads them
#define LIGHT_AT(i) light_cache[i]

// Texel (x, y) of map `layer`, compared as shade.comp compares its map's keys.
#define DEPTH_TEXEL_LIT(MAP, TX, TY, LIT_BITS, LAYER) \
  shadow_texel_lit(floatBitsToUint(texelFetch(shadow_depth, ivec3(TX, TY, int(LAYER)), 0).r), LIT_BITS)

float light_visibility(Light l, uint i, vec3 p, vec3 n) {
  uint k = shadow_map_of(l.shadow_map - 1u, l.shadow_maps, vec3(l.px, l.py, l.pz), p);
  ShadowMap m = shadow_map_at(shadow_map_texels, k);
  vec3 to_light;
  incident_light(l, p, to_light);
  float v;
  SHADOW_VISIBILITY_BY(v, m, p, dot(n, to_light), DEPTH_TEXEL_LIT, k);
  return v;
}

// Od from the material's texture (the hardware's trilinear filter over the
// image's mip levels) or procedural texture (over the hardware's derivatives).
void apply_maps(inout Material m) {
  vec2 st = texture_st * vec2(m.uv_scale_s, m.uv_scale_t);
  if ((kFeatures & SHADE_FEATURE_TEXTURE) != 0u && m.texture != 0u) {
    vec4 t = texture(color_map, st);
    m.odr = t.x, m.odg = t.y, m.odb = t.z;
  } else if ((kFeatures & SHADE_FEATURE_PROCEDURAL) != 0u && m.procedural != PROC_NONE) {
    vec3 q = m.procedural == PROC_CHECKER ? vec3(st, 0.0) * m.proc_scale : model_position * m.proc_scale;
    float k = procedural_weight(m.procedural, q, fwidth(q), m.turbulence, kFeatures >> SHADE_FEATURE_PROC_SHIFT);
    m.odr += (m.od2r - m.odr) * k, m.odg += (m.od2g - m.odg) * k, m.odb += (m.od2b - m.odb) * k;
  }
}

void main() {
  pc = push;
  load_lights();
  Material m = material_at(material_texels, texelFetch(tri_material, int(pc.first_triangle) + gl_PrimitiveID).x);
  vec3 a = direction_to_eye(vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w), world_position);
  // Vertices without normals (zero) use the face normal, as shade.comp does;
  // only front faces get here, so it is the one facing the eye.
  vec3 n = world_normal;
  if (dot(n, n) == 0.0) {
    n = cross(dFdx(world_position), dFdy(world_position));
    if (dot(n, a) < 0.0) n = -n;
  }
  n = normalize(n);
  if ((kFeatures & (SHADE_FEATURE_TEXTURE | SHADE_FEATURE_PROCEDURAL)) != 0u) apply_maps(m);
  vec3 nf = facing_normal(m, n, a);
  vec3 c;
  if ((kFeatures & SHADE_FEATURE_SHADOWS) != 0u) {
    SUM_LIGHTS_VIS(c, LIGHT_AT, kLightGroups, m, world_position, nf, a, light_visibility);
  } else {
    SUM_LIGHTS(c, LIGHT_AT, kLightGroups, m, world_position, nf, a);
  }
  color = vec4(tone_map(c, pc.exposure, pc.tonemap), 1.0);  // the sRGB attachment encodes
}
