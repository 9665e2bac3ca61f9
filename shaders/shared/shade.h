// The shading and resolve passes, shared by shade.comp / resolve.comp and the
// CPU reference. For now the shading is a headlight on the visible triangle's
// face normal; the lighting issue replaces it with the seed's Phong model.
#ifndef VKSCAN_SHADE_H
#define VKSCAN_SHADE_H
#include "bridge.h"
#include "raster.h"

#define SHADE_BINDING_ZBUF 0
#define SHADE_BINDING_TRIS 1
#define SHADE_BINDING_COLOR 2
#define SHADE_BINDING_COUNTERS 3
#define SHADE_BINDING_COUNT 4
#define SHADE_GROUP_SIZE 64

#define RESOLVE_BINDING_COLOR 0
#define RESOLVE_BINDING_IMAGE 1
#define RESOLVE_BINDING_COUNT 2

// Per original triangle (indexed by id - 1): its world-space face normal and
// centroid. Clipped pieces share their original's record.
struct TriShade {
  float nx, ny, nz;
  float cx, cy, cz;
};
SHARED_STRUCT(TriShade, 24);

struct ShadePush {
  uint width, height;
  float eye_x, eye_y, eye_z, eye_w;  // homogeneous eye: w = 0 for a parallel camera
  float bg_r, bg_g, bg_b;
  uint pad;
};
SHARED_STRUCT(ShadePush, 40);

struct ResolvePush {
  uint width, height;
};
SHARED_STRUCT(ResolvePush, 8);

CONST float HEADLIGHT_ALBEDO = 0.8f;
CONST float HEADLIGHT_AMBIENT = 0.15f;

// Lambert under a light at the eye: |cos| so that faces seen from behind
// (with culling off) stay visible.
SHARED_FN vec3 headlight(TriShade t, vec4 eye) {
  vec3 n = vec3(t.nx, t.ny, t.nz);
  vec3 c = vec3(t.cx, t.cy, t.cz);
  vec3 to_eye = normalize(vec3(eye.x, eye.y, eye.z) - c * eye.w);
  precise float lambert = abs(dot(n, to_eye));
  precise float k = HEADLIGHT_ALBEDO * (HEADLIGHT_AMBIENT + (1.0f - HEADLIGHT_AMBIENT) * lambert);
  return vec3(k, k, k);
}

// The exact sRGB transfer curve (IEC 61966-2-1) after clamping to [0, 1].
SHARED_FN float linear_to_srgb(float c) {
  c = clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * pow(c, 1.0f / 2.4f) - 0.055f;
}

// Linear RGB -> 8-bit sRGB packed as RGBA in little-endian byte order.
SHARED_FN uint pack_srgb8(vec3 c) {
  uint r = uint(linear_to_srgb(c.x) * 255.0f + 0.5f);
  uint g = uint(linear_to_srgb(c.y) * 255.0f + 0.5f);
  uint b = uint(linear_to_srgb(c.z) * 255.0f + 0.5f);
  return r | (g << 8) | (b << 16) | (255u << 24);
}

#endif
