#version 460
// Baseline fragment stage: Phong shading per pixel, the same formulas as shade.comp.
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"
#include "shared/shade.h"

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 0) out vec4 color;

// Read as texel buffers, as shade.comp reads them (lavapipe gathers those fastest).
layout(binding = BASELINE_BINDING_MATERIALS) uniform usamplerBuffer material_texels;
layout(binding = BASELINE_BINDING_LIGHTS) uniform usamplerBuffer light_texels;
layout(binding = BASELINE_BINDING_TRI_MATERIAL) uniform usamplerBuffer tri_material;
#include "shared/shade_words.h"

layout(push_constant) uniform Push { BaselinePush push; };
BaselinePush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)
LIGHT_GROUP_CONSTANTS(0)  // constant_id 0-4: kLightGroups, as shade.comp's
#define FETCH_LIGHT(i) light_at(light_texels, i)
LIGHT_CACHE(FETCH_LIGHT)  // as shade.comp reads them
#define LIGHT_AT(i) light_cache[i]

void main() {
  pc = push;
  load_lights();
  Material m = material_at(material_texels, texelFetch(tri_material, gl_PrimitiveID).x);
  vec3 a = direction_to_eye(vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w), world_position);
  // Vertices without normals (zero) use the face normal, as shade.comp does;
  // only front faces get here, so it is the one facing the eye.
  vec3 n = world_normal;
  if (dot(n, n) == 0.0) {
    n = cross(dFdx(world_position), dFdy(world_position));
    if (dot(n, a) < 0.0) n = -n;
  }
  n = normalize(n);
  vec3 nf = facing_normal(m, n, a);
  vec3 c;
  SUM_LIGHTS(c, LIGHT_AT, kLightGroups, m, world_position, nf, a);
  color = vec4(tone_map(c, pc.exposure, pc.tonemap), 1.0);  // the sRGB attachment encodes
}
