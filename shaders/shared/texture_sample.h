// Texture lookups (textbook 18.4): the pixel's color is the weighted average of the
// texels its footprint covers, approximated by trilinear filtering between mip
// levels (or several trilinear probes along an anisotropic footprint). Shared
// by shade.comp, which defines TEXTURE_HEAD(i), TEXTURE_LEVEL_OFFSET(i, level)
// and TEXEL_PAIR(i) (words i and i + 1, i even) before it includes this (texel fetches: lavapipe loads a
// storage buffer word by word, lane by lane, and the texture's fields were
// loaded again for each texel a lookup reads), and the CPU reference, which
// passes the arrays (TEXTURE_ARGS). A lookup loads its texture's TextureHead
// once and each level's offset once; a local copy of the whole TextureInfo
// doubled the cost, as lavapipe indexes a local array lane by lane.
#ifndef VKSCAN_TEXTURE_SAMPLE_H
#define VKSCAN_TEXTURE_SAMPLE_H
#include "texture.h"
#include "shade.h"

// FRAME_HAS(SHADE_FEATURE_*): false where the kernel is specialized for a frame
// without that kind of map (shade.comp's constant kFeatures); the reference
// tests each material's fields alone, which gives the same answers.
#ifdef __cplusplus
#define TEXTURE_PARAMS , const TextureInfo *textures, const uint *texels
#define TEXTURE_ARGS , textures, texels
#define TEXEL_PARAMS , const uint* texels
#define TEXEL_ARGS , texels
#define TEXTURE_HEAD(i) texture_head(textures[i])
#define TEXTURE_LEVEL_OFFSET(i, level) textures[i].level_offset[level]
#define TEXEL_PAIR(i) uvec2(texels[i], texels[(i) + 1u])
#define FRAME_HAS(feature) true
#define PROCEDURAL_KINDS 0xFFFFFFFFu
#include <glm/gtc/packing.hpp>
using glm::unpackHalf2x16;
#else
#define TEXTURE_PARAMS
#define TEXTURE_ARGS
#define TEXEL_PARAMS
#define TEXEL_ARGS
#define FRAME_HAS(feature) ((kFeatures & (feature)) != 0u)
#define PROCEDURAL_KINDS (kFeatures >> SHADE_FEATURE_PROC_SHIFT)
#endif

// Texel i of the level whose texels start at word `base`. `format` is the
// caller's constant, not the texture's field: color maps are always RGBA16F
// and height maps R32F (scene/texture.cpp), so that the other format's
// fetches fold away (lavapipe would run both sides of a branch on the field).
SHARED_FN vec4 fetch_texel(uint format, uint base, uint i TEXEL_PARAMS) {
  // Words are fetched in pairs (one gather for an RGBA16F texel, not two):
  // every texture starts at an even word (scene/texture.cpp).
  if (format == TEX_FORMAT_R32F) {
    uint word = base + i;
    uvec2 pair = TEXEL_PAIR(word & ~1u);
    float v = uintBitsToFloat((word & 1u) != 0u ? pair.y : pair.x);
    return vec4(v, v, v, 1.0f);
  }
  uvec2 pair = TEXEL_PAIR(base + 2u * i);
  vec2 rg = unpackHalf2x16(pair.x), ba = unpackHalf2x16(pair.y);
  return vec4(rg.x, rg.y, ba.x, ba.y);
}

// Texels i and i + 1 along a side of n texels, clamped, or wrapped where i
// lies in [-1, n - 1] (bilinear's repeat coordinates are taken into [0, 1)
// first: a modulus of a tiled coordinate was four divisions a bilinear lookup).
SHARED_FN void address_pair(int i, int n, uint address, OUT(int) first, OUT(int) second) {
  if (address == TEX_ADDRESS_CLAMP) {
    first = clamp(i, 0, n - 1), second = clamp(i + 1, 0, n - 1);
  } else {
    first = i < 0 ? i + n : i;
    second = first + 1 == n ? 0 : first + 1;
  }
}

// Bilinear at texture coordinates st (texel centres at (i + 1/2) / size).
SHARED_FN vec4 bilinear(TextureHead ti, uint format, uint base, uint level, vec2 st TEXEL_PARAMS) {
  int w = level_size(ti.width, level), h = level_size(ti.height, level);
  if (ti.address != TEX_ADDRESS_CLAMP) st -= floor(st);  // exact: x - floor(x) loses no bit
  float x = st.x * float(w) - 0.5f, y = st.y * float(h) - 0.5f;
  float x0 = floor(x), y0 = floor(y);
  float fx = x - x0, fy = y - y0;
  int ax, bx, ay, by;
  address_pair(int(x0), w, ti.address, ax, bx);
  address_pair(int(y0), h, ti.address, ay, by);
  vec4 a = fetch_texel(format, base, uint(ay * w + ax) TEXEL_ARGS);
  vec4 b = fetch_texel(format, base, uint(ay * w + bx) TEXEL_ARGS);
  vec4 c = fetch_texel(format, base, uint(by * w + ax) TEXEL_ARGS);
  vec4 d = fetch_texel(format, base, uint(by * w + bx) TEXEL_ARGS);
  vec4 top = a + (b - a) * fx, bottom = c + (d - c) * fx;
  return top + (bottom - top) * fy;
}

// Trilinear: bilinear in the two levels around lod, blended.
SHARED_FN vec4 trilinear(uint tex, TextureHead ti, uint format, vec2 st, float lod TEXTURE_PARAMS) {
  float top = float(ti.levels - 1u);
  lod = clamp(lod, 0.0f, top);
  float l0 = floor(lod), f = lod - l0;
  uint level = uint(l0);
  vec4 a = bilinear(ti, format, TEXTURE_LEVEL_OFFSET(tex, level), level, st TEXEL_ARGS);
  if (f == 0.0f) return a;
  vec4 b = bilinear(ti, format, TEXTURE_LEVEL_OFFSET(tex, level + 1u), level + 1u, st TEXEL_ARGS);
  return a + (b - a) * f;
}

// The filtered texture at st whose pixel steps are dst_dx and dst_dy (in
// texture coordinates): trilinear, or the mean of N trilinear probes spread
// along the footprint's major axis (EXT_texture_filter_anisotropic).
SHARED_FN vec4 sample_texture(uint tex, vec2 st, vec2 dst_dx, vec2 dst_dy TEXTURE_PARAMS) {
  TextureHead ti = TEXTURE_HEAD(tex);
  vec2 size = vec2(float(ti.width), float(ti.height));
  uint probes;
  float lod = footprint_lod(dst_dx * size, dst_dy * size, ti.max_aniso, probes);
  if (!FRAME_HAS(SHADE_FEATURE_ANISO) || probes <= 1u)
    return trilinear(tex, ti, TEX_FORMAT_RGBA16F, st, lod TEXTURE_ARGS);
  vec2 major = dot(dst_dx * size, dst_dx * size) >= dot(dst_dy * size, dst_dy * size) ? dst_dx : dst_dy;
  vec4 sum = vec4(0.0f);
  for (uint i = 0u; i < probes; ++i)
    sum += trilinear(tex, ti, TEX_FORMAT_RGBA16F, st + major * ((float(i) + 0.5f) / float(probes) - 0.5f),
                     lod TEXTURE_ARGS);
  return sum / float(probes);
}

// What a pixel of a textured, procedural or bump-mapped material sees: w and
// its pixel steps dw_dx, dw_dy are the perspective-correct barycentrics.
// Od becomes the texture's (or the procedural texture's) color, and the
// normal n is tilted by the height map's gradient (Blinn's bump mapping).
SHARED_FN void apply_maps(INOUT(Material) m, INOUT(vec3) n, Vertex a, Vertex b, Vertex c, vec3 w, vec3 dw_dx,
                          vec3 dw_dy TEXTURE_PARAMS) {
  vec2 scale = vec2(m.uv_scale_s, m.uv_scale_t);
  vec2 t0 = vertex_st(a) * scale, t1 = vertex_st(b) * scale, t2 = vertex_st(c) * scale;
  vec2 st = t0 * w.x + t1 * w.y + t2 * w.z;
  vec2 st_dx = t0 * dw_dx.x + t1 * dw_dx.y + t2 * dw_dx.z, st_dy = t0 * dw_dy.x + t1 * dw_dy.y + t2 * dw_dy.z;
  if (FRAME_HAS(SHADE_FEATURE_TEXTURE) && m.texture != 0u) {
    vec4 t = sample_texture(m.texture - 1u, st, st_dx, st_dy TEXTURE_ARGS);
    m.odr = t.x, m.odg = t.y, m.odb = t.z;
  } else if (FRAME_HAS(SHADE_FEATURE_PROCEDURAL) && m.procedural != PROC_NONE) {
    vec3 q, q_dx, q_dy;
    if (m.procedural == PROC_CHECKER) {
      q = vec3(st, 0.0f) * m.proc_scale;
      q_dx = vec3(st_dx, 0.0f) * m.proc_scale, q_dy = vec3(st_dy, 0.0f) * m.proc_scale;
    } else {
      vec3 o0 = vertex_model(a), o1 = vertex_model(b), o2 = vertex_model(c);
      q = (o0 * w.x + o1 * w.y + o2 * w.z) * m.proc_scale;
      q_dx = (o0 * dw_dx.x + o1 * dw_dx.y + o2 * dw_dx.z) * m.proc_scale;
      q_dy = (o0 * dw_dy.x + o1 * dw_dy.y + o2 * dw_dy.z) * m.proc_scale;
    }
    float k = procedural_weight(m.procedural, q, abs(q_dx) + abs(q_dy), m.turbulence, PROCEDURAL_KINDS);
    m.odr += (m.od2r - m.odr) * k, m.odg += (m.od2g - m.odg) * k, m.odb += (m.od2b - m.odb) * k;
  }
  if (FRAME_HAS(SHADE_FEATURE_BUMP) && m.bump != 0u) {
    // Central differences of the filtered height one texel of the pixel's level apart.
    uint tex = m.bump - 1u;
    TextureHead ti = TEXTURE_HEAD(tex);
    vec2 size = vec2(float(ti.width), float(ti.height));
    uint probes;
    float lod = clamp(footprint_lod(st_dx * size, st_dy * size, 1u, probes), 0.0f, float(ti.levels - 1u));
    vec2 step = exp2(floor(lod)) / size;
    float hs = trilinear(tex, ti, TEX_FORMAT_R32F, st + vec2(step.x, 0.0f), lod TEXTURE_ARGS).x -
               trilinear(tex, ti, TEX_FORMAT_R32F, st - vec2(step.x, 0.0f), lod TEXTURE_ARGS).x;
    float ht = trilinear(tex, ti, TEX_FORMAT_R32F, st + vec2(0.0f, step.y), lod TEXTURE_ARGS).x -
               trilinear(tex, ti, TEX_FORMAT_R32F, st - vec2(0.0f, step.y), lod TEXTURE_ARGS).x;
    vec3 ps, pt;
    triangle_tangents(vertex_position(a), vertex_position(b), vertex_position(c), t0, t1, t2, ps, pt);
    n = bumped_normal(n, ps, pt, m.bump_scale * hs / (2.0f * step.x), m.bump_scale * ht / (2.0f * step.y));
  }
}

#endif
