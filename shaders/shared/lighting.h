// PHIGS PLUS light sources and the Phong reflection model (seed 18.1), shared
// by the kernels and the CPU reference. A new light type is one LIGHT_ number,
// one case in incident_light(), one parser row (host/scene_json.cpp) and one test.
#ifndef VKSCAN_LIGHTING_H
#define VKSCAN_LIGHTING_H
#include "bridge.h"

#define LIGHT_AMBIENT 0u
#define LIGHT_DIRECTIONAL 1u
#define LIGHT_POINT 2u
#define LIGHT_SPOT 3u

struct Light {
  uint type;
  float r, g, b;      // intensity: Ia, I or I0 per RGB channel
  float px, py, pz;   // position Lp (point, spot), WC
  float dx, dy, dz;   // unit direction the light travels (directional) or points (spot)
  float c1, c2;       // attenuation I(r) = I0 / (C1 + C2 r)
  float cos_spread;   // cos(alpha_s): zero intensity outside the cone
  float concentration;  // Le: I ~ cos(r, l_d)^Le inside the cone
  uint shadow_map;     // 1 + index of its first shadow map, 0: casts no shadows
  uint shadow_maps;    // 1 (directional, spot) or 6 (point: the faces of a cube)
};
SHARED_STRUCT(Light, 64);

struct Material {
  float ka, kd, ks;
  float odr, odg, odb;  // diffuse color Od
  float osr, osg, osb;  // specular color Os
  float oe;             // specular exponent Oe
  uint two_sided;       // light the back side with the flipped normal
  // Maps (seed 18.4, texture.h): 1 + index of a texture, 0 for none.
  uint texture;         // replaces Od
  uint bump;            // a height map that tilts the normal
  float bump_scale;     // heights in scene units per unit of the map
  uint procedural;      // PROC_*: replaces Od by a blend of Od and od2
  float proc_scale;     // texture space per model unit (checker: squares per unit of s, t)
  float od2r, od2g, od2b;  // the procedural texture's second color
  float turbulence;     // how strongly noise perturbs wood rings and marble veins
  float uv_scale_s, uv_scale_t;  // texture coordinates are scaled (tiled) by these
  uint pad0, pad1;  // to 6 texels of 16 bytes (shade_words.h)
};
SHARED_STRUCT(Material, 96);

// A material whose color or normal comes from a map, per pixel.
SHARED_FN bool has_maps(Material m) { return m.texture != 0u || m.bump != 0u || m.procedural != 0u; }

// What light i delivers at point p: its intensity Ie and the unit direction L
// towards it. Ambient light has no direction (L = 0).
SHARED_FN vec3 incident_light(Light l, vec3 p, OUT(vec3) to_light) {
  vec3 intensity = vec3(l.r, l.g, l.b);
  to_light = vec3(0.0f);
  if (l.type == LIGHT_DIRECTIONAL) {
    to_light = -vec3(l.dx, l.dy, l.dz);
    return intensity;
  }
  if (l.type == LIGHT_POINT || l.type == LIGHT_SPOT) {
    vec3 d = vec3(l.px, l.py, l.pz) - p;
    float r = length(d);
    to_light = r > 0.0f ? d / r : vec3(0.0f);
    intensity = intensity / (l.c1 + l.c2 * r);
    if (l.type == LIGHT_SPOT) {
      float c = dot(-to_light, vec3(l.dx, l.dy, l.dz));  // cos(r, l_d)
      intensity = c >= l.cos_spread && c > 0.0f ? intensity * pow(c, l.concentration) : vec3(0.0f);
    }
  }
  return intensity;
}

// One light's term of C = sum_i (C_ai + C_di + C_si), per RGB channel:
// C_a = ka Ia Od, C_d = kd Ie Od cos(L, N), C_s = ks Ie Os cos(R, A)^Oe with R
// the mirrored light direction and A the unit direction to the eye. Both cosines
// are clamped at 0, and a light behind the surface gives no highlight.
SHARED_FN vec3 phong_term(Light l, Material m, vec3 p, vec3 n, vec3 to_eye) {
  vec3 od = vec3(m.odr, m.odg, m.odb);
  vec3 to_light;
  vec3 ie = incident_light(l, p, to_light);
  if (l.type == LIGHT_AMBIENT) return m.ka * ie * od;
  float cos_ln = dot(to_light, n);
  if (cos_ln <= 0.0f) return vec3(0.0f);
  vec3 r = 2.0f * cos_ln * n - to_light;
  float cos_ra = dot(r, to_eye);
  float highlight = cos_ra > 0.0f ? pow(cos_ra, m.oe) : 0.0f;  // GLSL's pow(0, y) is undefined
  vec3 os = vec3(m.osr, m.osg, m.osb);
  return m.kd * ie * od * cos_ln + m.ks * ie * os * highlight;
}

// The unit direction from p to the eye: eye.w = 0 is a parallel camera's
// direction towards the viewer.
SHARED_FN vec3 direction_to_eye(vec4 eye, vec3 p) {
  return normalize(vec3(eye.x, eye.y, eye.z) - p * eye.w);
}

// The normal the reflection model sees: two-sided materials light the side the
// eye is on.
SHARED_FN vec3 facing_normal(Material m, vec3 n, vec3 to_eye) {
  return m.two_sided != 0u && dot(n, to_eye) < 0.0f ? -n : n;
}

// C = sum over the lights of phong_term, written once for both sides: LIGHTS(i)
// is light i (a kernel's load, or the reference's lights[i]); VIS(i, p, n)
// is the fraction of light i that reaches p (its shadow test, seed 18.3):
// a shadowed point keeps only the ambient terms.
#define SUM_LIGHTS_VIS(result, LIGHTS, count, m, p, n, to_eye, VIS)   \
  {                                                                   \
    result = vec3(0.0f);                                              \
    for (uint li_ = 0u; li_ < (count); ++li_) {                       \
      Light l_ = LIGHTS(li_);                                         \
      vec3 term_ = phong_term(l_, m, p, n, to_eye);                   \
      if (l_.shadow_map != 0u) term_ *= VIS(li_, p, n);               \
      result += term_;                                                \
    }                                                                 \
  }
#define SUM_LIGHTS(result, LIGHTS, count, m, p, n, to_eye) \
  SUM_LIGHTS_VIS(result, LIGHTS, count, m, p, n, to_eye, NO_SHADOWS)
#define NO_SHADOWS(i, p, n) 1.0f

#endif
