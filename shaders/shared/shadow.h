// Shadow maps (textbook 18.3): pass 1 renders the scene from each shadow-casting
// light into a depth buffer with the ordinary rasterizer; pass 2, in the
// shading kernel, takes each visible point into the light's space and
// compares. Directional lights get an orthographic map fitted to the scene's
// bounds, spots a perspective map over their cone, point lights six faces.
#ifndef VKSCAN_SHADOW_H
#define VKSCAN_SHADOW_H
#include "bridge.h"
#include "raster.h"

#define SHADOW_ORTHO 0u
#define SHADOW_PERSPECTIVE 1u

struct ShadowMap {
  mat4 clip_from_world;
  uint offset;  // its first texel in the shadow buffer
  uint size;    // size x size texels
  uint kind;    // SHADOW_*
  uint pcf;     // percentage-closer filtering over (2 pcf + 1)^2 texels
  float near, far;
  float texel;                      // a texel's world size: absolute (ortho) or per unit distance (perspective)
  float bias_constant, bias_slope;  // in texels: constant, and times tan(angle of incidence)
  float pad0, pad1, pad2;           // to 7 texels of 16 bytes (shade_words.h)
};
SHARED_STRUCT(ShadowMap, 112);

// Distance from the light's plane (ortho) or position (perspective, along its
// axis) for a reversed depth in [0, 1] (near 1, far 0).
SHARED_FN float shadow_distance(ShadowMap m, float depth) {
  if (m.kind == SHADOW_ORTHO) return m.far - depth * (m.far - m.near);
  return m.near * m.far / (depth * (m.far - m.near) + m.near);
}

// Texel coordinates (x, y, row 0 at the top) and reversed depth of p in the map.
SHARED_FN vec3 shadow_project(ShadowMap m, vec3 p) {
  vec4 c = m.clip_from_world * vec4(p, 1.0f);
  float s = float(m.size);
  return vec3((c.x / c.w * 0.5f + 0.5f) * s, (0.5f - c.y / c.w * 0.5f) * s, c.z / c.w);
}

// Constant and slope-scaled bias in world units at distance d.
SHARED_FN float shadow_bias(ShadowMap m, float d, float cos_ln) {
  float texel = m.kind == SHADOW_ORTHO ? m.texel : m.texel * d;
  float c = clamp(cos_ln, 0.05f, 1.0f);
  float tan_angle = min(sqrt(1.0f - c * c) / c, 10.0f);
  return texel * (m.bias_constant + m.bias_slope * tan_angle);
}

// The bits of the largest reversed depth a texel may hold and still let the
// light reach a point at distance point_distance: the point is lit where
// point_distance <= shadow_distance(depth) + bias, and shadow_distance
// decreases with the depth, so one comparison a texel with these bits
// replaces a distance computed for each (non-negative floats order like
// their bits). A depth of 0 (nothing drawn there, or drawn at the far plane)
// always lets the light through: the bits are at least 0, also where the
// point, less the bias, lies beyond the far plane; +infinity's where it lies
// at the light.
SHARED_FN int shadow_lit_bits(ShadowMap m, float point_distance, float bias) {
  float d = point_distance - bias;
  if (m.kind != SHADOW_ORTHO && d <= 0.0f) return 0x7F800000;
  float depth =
      m.kind == SHADOW_ORTHO ? (m.far - d) / (m.far - m.near) : (m.near * m.far / d - m.near) / (m.far - m.near);
  return max(floatBitsToInt(depth), 0);
}

// Whether a texel whose depth has these bits lets the light through.
SHARED_FN bool shadow_texel_lit(uint depth_bits, int lit_bits) { return int(depth_bits) <= lit_bits; }

// Which of a point light's six maps (+x, -x, +y, -y, +z, -z) sees direction d.
SHARED_FN uint cube_face(vec3 d) {
  vec3 a = abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x > 0.0f ? 0u : 1u;
  if (a.y >= a.z) return d.y > 0.0f ? 2u : 3u;
  return d.z > 0.0f ? 4u : 5u;
}

// The map of light l that sees p.
SHARED_FN uint shadow_map_of(uint first, uint count, vec3 light_position, vec3 p) {
  return count == 6u ? first + cube_face(p - light_position) : first;
}

// The (2 pcf + 1)^2 samples around p's texel, as a fraction lit.
// TEXEL_LIT(MAP, TX, TY, LIT_BITS, ARG) says whether texel (TX, TY) of MAP
// lets the light reach the point, its depth's bits at most LIT_BITS
// (shadow_lit_bits): SHADOW_VISIBILITY reads the maps' shared buffer of
// z-buffer keys, FETCH(i) the depth bits of its entry i (the kernel's buffer
// or the reference's vector); the graphics baseline reads a depth image's layer.
// Every map of a frame has the same pcf (ShadowSettings): shade.comp takes it
// as a specialization constant, kShadowPcf, so that the loops are unrolled.
#ifdef __cplusplus
#define PCF_RADIUS(MAP) int(MAP.pcf)
#else
#define PCF_RADIUS(MAP) int(kShadowPcf)
#endif
#define SHADOW_VISIBILITY_BY(result, MAP, p, cos_ln, TEXEL_LIT, ARG)            \
  {                                                                             \
    vec3 q_ = shadow_project(MAP, p);                                           \
    float d_ = shadow_distance(MAP, q_.z);                                      \
    int lit_bits_ = shadow_lit_bits(MAP, d_, shadow_bias(MAP, d_, cos_ln));     \
    int r_ = PCF_RADIUS(MAP), n_ = int(MAP.size);                               \
    int cx_ = int(floor(q_.x)), cy_ = int(floor(q_.y));                         \
    float lit_ = 0.0f;                                                          \
    for (int dy_ = -r_; dy_ <= r_; ++dy_)                                       \
      for (int dx_ = -r_; dx_ <= r_; ++dx_) {                                   \
        int x_ = clamp(cx_ + dx_, 0, n_ - 1), y_ = clamp(cy_ + dy_, 0, n_ - 1); \
        if (TEXEL_LIT(MAP, x_, y_, lit_bits_, ARG)) lit_ += 1.0f;               \
      }                                                                         \
    result = lit_ / float((2 * r_ + 1) * (2 * r_ + 1));                         \
  }
// FETCH(i): texel i's depth bits (the high word of its z-buffer key).
#define SHADOW_KEY_LIT_(MAP, TX, TY, LIT_BITS, FETCH) \
  shadow_texel_lit(FETCH(MAP.offset + uint((TY) * int(MAP.size) + (TX))), LIT_BITS)
#define SHADOW_VISIBILITY(result, MAP, p, cos_ln, FETCH) \
  SHADOW_VISIBILITY_BY(result, MAP, p, cos_ln, SHADOW_KEY_LIT_, FETCH)

#endif
