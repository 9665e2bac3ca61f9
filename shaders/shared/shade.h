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
// vertices, and what perspective-correct interpolation needs: with V_i the
// clip-space (x, y, w) of vertex i, e_i are the rows of adj[V0 V1 V2], so
// e_i . (x_ndc, y_ndc, 1) is proportional to the barycentric weight of vertex
// i of the point seen through that pixel (2D homogeneous rasterization, Olano
// and Greer 1997). It holds for any visible part, so clipped pieces share
// their original's record and get correctly interpolated attributes.
struct TriShade {
  float nx, ny, nz;
  float p0x, p0y, p0z, p1x, p1y, p1z, p2x, p2y, p2z;
  float e0x, e0y, e0z, e1x, e1y, e1z, e2x, e2y, e2z;
};
SHARED_STRUCT(TriShade, 84);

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

// NDC of the centre of pixel (x, y); row 0 is the top, NDC y points up.
SHARED_FN vec2 pixel_ndc(int x, int y, uint width, uint height) {
  return vec2((float(x) + 0.5f) / float(width) * 2.0f - 1.0f,
              1.0f - (float(y) + 0.5f) / float(height) * 2.0f);
}

// Perspective-correct barycentric weights of the original triangle at `ndc`.
SHARED_FN vec3 perspective_barycentrics(TriShade t, vec2 ndc) {
  precise vec3 u = vec3(t.e0x * ndc.x + t.e0y * ndc.y + t.e0z,
                        t.e1x * ndc.x + t.e1y * ndc.y + t.e1z,
                        t.e2x * ndc.x + t.e2y * ndc.y + t.e2z);
  precise float sum = u.x + u.y + u.z;
  // Only a triangle seen exactly edge-on has sum 0, and it covers no pixel centre.
  return sum != 0.0f ? u / sum : vec3(1.0f / 3.0f);
}

SHARED_FN vec3 interpolate_position(TriShade t, vec3 b) {
  return vec3(t.p0x, t.p0y, t.p0z) * b.x + vec3(t.p1x, t.p1y, t.p1z) * b.y +
         vec3(t.p2x, t.p2y, t.p2z) * b.z;
}

// Lambert under a light at the eye, per pixel from the interpolated position:
// |cos| so that faces seen from behind (with culling off) stay visible.
SHARED_FN vec3 headlight(TriShade t, vec2 ndc, vec4 eye) {
  vec3 n = vec3(t.nx, t.ny, t.nz);
  vec3 p = interpolate_position(t, perspective_barycentrics(t, ndc));
  vec3 to_eye = normalize(vec3(eye.x, eye.y, eye.z) - p * eye.w);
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
