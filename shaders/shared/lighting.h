// PHIGS PLUS light sources and the Phong reflection model (textbook 18.1), shared
// by the kernels and the CPU reference. A new light type is one LIGHT_ number,
// one case in incident_light(), one parser row (host/scene/scene_json.cpp) and one test.
#ifndef VKSCAN_LIGHTING_H
#define VKSCAN_LIGHTING_H
#include "bridge.h"
#ifdef __cplusplus
#include <algorithm>
#include <vector>
#endif

#define LIGHT_AMBIENT 0u
#define LIGHT_DIRECTIONAL 1u
#define LIGHT_POINT 2u
#define LIGHT_SPOT 3u

struct Light {
  uint type;
  float r, g, b;        // intensity: Ia, I or I0 per RGB channel
  float px, py, pz;     // position Lp (point, spot), WC
  float dx, dy, dz;     // unit direction the light travels (directional) or points (spot)
  float c1, c2;         // attenuation I(r) = I0 / (C1 + C2 r)
  float cos_spread;     // cos(alpha_s): zero intensity outside the cone
  float concentration;  // Le: I ~ cos(r, l_d)^Le inside the cone
  uint shadow_map;      // 1 + index of its first shadow map, 0: casts no shadows
  uint shadow_maps;     // 1 (directional, spot) or 6 (point: the faces of a cube)
};
SHARED_STRUCT(Light, 64);

struct Material {
  float ka, kd, ks;
  float odr, odg, odb;  // diffuse color Od
  float osr, osg, osb;  // specular color Os
  float oe;             // specular exponent Oe
  uint two_sided;       // light the back side with the flipped normal
  // Maps (textbook 18.4, texture.h): 1 + index of a texture, 0 for none.
  uint texture;                  // replaces Od
  uint bump;                     // a height map that tilts the normal
  float bump_scale;              // heights in scene units per unit of the map
  uint procedural;               // PROC_*: replaces Od by a blend of Od and od2
  float proc_scale;              // texture space per model unit (checker: squares per unit of s, t)
  float od2r, od2g, od2b;        // the procedural texture's second color
  float turbulence;              // how strongly noise perturbs wood rings and marble veins
  float uv_scale_s, uv_scale_t;  // texture coordinates are scaled (tiled) by these
  uint pad0, pad1;               // to 6 texels of 16 bytes (shade_words.h)
};
SHARED_STRUCT(Material, 96);

// A material whose color or normal comes from a map, per pixel.
SHARED_FN bool has_maps(Material m) { return m.texture != 0u || m.bump != 0u || m.procedural != 0u; }

// What a light delivers at point p: its intensity Ie and the unit direction L
// towards it, one function per type.
SHARED_FN vec3 directional_light(Light l, OUT(vec3) to_light) {
  to_light = -vec3(l.dx, l.dy, l.dz);
  return vec3(l.r, l.g, l.b);
}
SHARED_FN vec3 point_light(Light l, vec3 p, OUT(vec3) to_light) {
  vec3 d = vec3(l.px, l.py, l.pz) - p;
  float r = length(d);
  to_light = r > 0.0f ? d / r : vec3(0.0f);
  return vec3(l.r, l.g, l.b) / (l.c1 + l.c2 * r);
}
SHARED_FN vec3 spot_light(Light l, vec3 p, OUT(vec3) to_light) {
  vec3 intensity = point_light(l, p, to_light);
  float c = dot(-to_light, vec3(l.dx, l.dy, l.dz));  // cos(r, l_d)
  return c >= l.cos_spread && c > 0.0f ? intensity * pow(c, l.concentration) : vec3(0.0f);
}
// Any type; ambient light has no direction (L = 0).
SHARED_FN vec3 incident_light(Light l, vec3 p, OUT(vec3) to_light) {
  to_light = vec3(0.0f);
  if (l.type == LIGHT_DIRECTIONAL) return directional_light(l, to_light);
  if (l.type == LIGHT_POINT) return point_light(l, p, to_light);
  if (l.type == LIGHT_SPOT) return spot_light(l, p, to_light);
  return vec3(l.r, l.g, l.b);
}

// The terms of C = sum_i (C_ai + C_di + C_si), per RGB channel: C_a = ka Ia Od
// (ambient lights), C_d = kd Ie Od cos(L, N) and C_s = ks Ie Os cos(R, A)^Oe
// (the others) with R the mirrored light direction and A the unit direction to
// the eye. Both cosines are clamped at 0, and a light behind the surface gives
// no highlight.
SHARED_FN vec3 ambient_term(Light l, Material m) { return m.ka * vec3(l.r, l.g, l.b) * vec3(m.odr, m.odg, m.odb); }
// `specular` false: no material of the frame has ks != 0, so C_s is 0 and is
// not computed (a kernel's constant; the highlight's pow was a fifth of the
// 4K Cornell box's tile pass).
SHARED_FN vec3 lit_term(vec3 ie, vec3 to_light, Material m, vec3 n, vec3 to_eye, bool specular) {
  float cos_ln = dot(to_light, n);
  if (cos_ln <= 0.0f) return vec3(0.0f);
  vec3 diffuse = m.kd * ie * vec3(m.odr, m.odg, m.odb) * cos_ln;
  if (!specular) return diffuse;
  vec3 r = 2.0f * cos_ln * n - to_light;
  float cos_ra = dot(r, to_eye);
  float highlight = cos_ra > 0.0f ? pow(cos_ra, m.oe) : 0.0f;  // GLSL's pow(0, y) is undefined
  return diffuse + m.ks * ie * vec3(m.osr, m.osg, m.osb) * highlight;
}

// A light array grouped by type (group_lights): ambient lights [0,
// ambient_end), directional [ambient_end, directional_end), point
// [directional_end, point_end), spot [point_end, spot_end), each group in
// scene order. lavapipe runs every branch, so a loop over mixed lights ran
// every type's code for each light; grouped, each loop runs its own only.
// `specular`: whether some triangle's material has a highlight (lit_term).
struct LightGroups {
  uint ambient_end, directional_end, point_end, spot_end;
  uint specular;
};
SHARED_STRUCT(LightGroups, 20);

#ifdef __cplusplus
// A scene's lights grouped by type (a stable sort), and where each group ends.
struct GroupedLights {
  std::vector<Light> lights;
  LightGroups groups;
};
inline GroupedLights group_lights(std::vector<Light> lights, bool specular) {
  std::stable_sort(lights.begin(), lights.end(), [](const Light& a, const Light& b) { return a.type < b.type; });
  auto end_of = [&](uint type) {
    return uint(std::partition_point(lights.begin(), lights.end(), [&](const Light& l) { return l.type <= type; }) -
                lights.begin());
  };
  const LightGroups groups{end_of(LIGHT_AMBIENT), end_of(LIGHT_DIRECTIONAL), end_of(LIGHT_POINT), uint(lights.size()),
                           specular ? 1u : 0u};
  return {std::move(lights), groups};
}
// The groups as LIGHT_GROUP_CONSTANTS declares them, in constant_id order.
inline std::vector<uint32_t> light_group_constants(const LightGroups& g) {
  return {g.ambient_end, g.directional_end, g.point_end, g.spot_end, g.specular};
}
#endif

// The unit direction from p to the eye: eye.w = 0 is a parallel camera's
// direction towards the viewer.
SHARED_FN vec3 direction_to_eye(vec4 eye, vec3 p) { return normalize(vec3(eye.x, eye.y, eye.z) - p * eye.w); }

// The normal the reflection model sees: two-sided materials light the side the
// eye is on.
SHARED_FN vec3 facing_normal(Material m, vec3 n, vec3 to_eye) {
  return m.two_sided != 0u && dot(n, to_eye) < 0.0f ? -n : n;
}

// GLSL: the frame's LightGroups as five specialization constants from
// constant_id FIRST on (the host passes the groups' ends), so that every light
// loop has constant bounds: glslang and NIR unroll it, each light's words are
// loaded at constant offsets, and a type the frame has none of costs nothing.
// lavapipe runs a loop with runtime bounds at least once, every branch too:
// constant bounds made the 4K Cornell box's shading 16% faster.
#ifndef __cplusplus
#define LIGHT_GROUP_CONSTANTS(FIRST)                               \
  layout(constant_id = FIRST) const uint kAmbientEnd = 0u;         \
  layout(constant_id = FIRST + 1) const uint kDirectionalEnd = 0u; \
  layout(constant_id = FIRST + 2) const uint kPointEnd = 0u;       \
  layout(constant_id = FIRST + 3) const uint kSpotEnd = 0u;        \
  layout(constant_id = FIRST + 4) const uint kSpecular = 1u;
#define kLightGroups LightGroups(kAmbientEnd, kDirectionalEnd, kPointEnd, kSpotEnd, kSpecular)
// The frame's lights in a local array that load_lights() fills from
// FETCH(i), called at the top of main() (before any branch): the light loops
// then read them at constant indices instead of fetching every light again
// for every pixel (8 of the 18 texel fetches per pixel of the Cornell box's
// tile pass were its two lights again).
#define LIGHT_CACHE(FETCH)                                          \
  Light light_cache[kSpotEnd + 1u];                                 \
  void load_lights() {                                              \
    for (uint i = 0u; i < kSpotEnd; ++i) light_cache[i] = FETCH(i); \
  }
#endif

// C = the sum of the lights' terms, written once for both sides: LIGHTS(i) is
// light i of the grouped array (a kernel's load, or the reference's
// lights[i]), G its LightGroups; VIS(l, i, p, n) is the fraction of light l
// (LIGHTS(i)) that reaches p (its shadow test, textbook 18.3): a shadowed
// point keeps only the ambient terms.
#define LIGHTS_OF_TYPE_(KIND, ARGS, begin, end, LIGHTS, m, p, n, to_eye, VIS, spec, result) \
  for (uint li_ = (begin); li_ < (end); ++li_) {                                            \
    Light l_ = LIGHTS(li_);                                                                 \
    vec3 to_light_;                                                                         \
    vec3 ie_ = KIND ARGS;                                                                   \
    vec3 term_ = lit_term(ie_, to_light_, m, n, to_eye, spec);                              \
    if (l_.shadow_map != 0u) term_ *= VIS(l_, li_, p, n);                                   \
    result += term_;                                                                        \
  }
#define SUM_LIGHTS_VIS(result, LIGHTS, G, m, p, n, to_eye, VIS)                                                        \
  {                                                                                                                    \
    result = vec3(0.0f);                                                                                               \
    for (uint li_ = 0u; li_ < (G).ambient_end; ++li_) result += ambient_term(LIGHTS(li_), m);                          \
    LIGHTS_OF_TYPE_(directional_light, (l_, to_light_), (G).ambient_end, (G).directional_end, LIGHTS, m, p, n, to_eye, \
                    VIS, (G).specular != 0u, result)                                                                   \
    LIGHTS_OF_TYPE_(point_light, (l_, p, to_light_), (G).directional_end, (G).point_end, LIGHTS, m, p, n, to_eye, VIS, \
                    (G).specular != 0u, result)                                                                        \
    LIGHTS_OF_TYPE_(spot_light, (l_, p, to_light_), (G).point_end, (G).spot_end, LIGHTS, m, p, n, to_eye, VIS,         \
                    (G).specular != 0u, result)                                                                        \
  }
#define SUM_LIGHTS(result, LIGHTS, G, m, p, n, to_eye) SUM_LIGHTS_VIS(result, LIGHTS, G, m, p, n, to_eye, NO_SHADOWS)
#define NO_SHADOWS(l, i, p, n) 1.0f

#endif
