// Texture mapping (textbook 18.4): texture maps with mipmaps, procedural textures
// and bump mapping, shared by shade.comp and the CPU reference. This header is
// the part that reads no buffer; texture_sample.h fetches texels.
#ifndef VKSCAN_TEXTURE_H
#define VKSCAN_TEXTURE_H
#include "bridge.h"

#define TEX_ADDRESS_REPEAT 0u
#define TEX_ADDRESS_CLAMP 1u

#define TEX_FORMAT_RGBA16F 0u  // two uints per texel: half (r, g), half (b, a); linear RGB
#define TEX_FORMAT_R32F 1u     // one float per texel: height maps need more than 11 bits

#define TEX_MAX_LEVELS 15u  // 16384 texels per side at most

#define PROC_NONE 0u
#define PROC_CHECKER 1u  // on the texture coordinates: `scale` squares per unit
#define PROC_WOOD 2u     // solid, in model coordinates: rings around the y axis
#define PROC_MARBLE 3u   // solid, in model coordinates: veins across x

// A texture in the texel buffer: its mip levels one after another, level l of
// size max(1, width >> l) x max(1, height >> l), row 0 at the top.
struct TextureInfo {
  uint width, height, levels;
  uint address;    // TEX_ADDRESS_*
  uint format;     // TEX_FORMAT_*
  uint max_aniso;  // 1: trilinear; more: up to that many trilinear probes along the footprint
  uint pad0, pad1;
  uint level_offset[16];  // first uint of each level in the texel buffer
};
SHARED_STRUCT(TextureInfo, 96);

// What a lookup needs of a TextureInfo besides its level offsets, loaded once
// per lookup (its first six words; texture_sample.h).
struct TextureHead {
  uint width, height, levels, address, format, max_aniso;
};
SHARED_FN TextureHead texture_head(TextureInfo t) {
  TextureHead h;  // field by field: clang 14 has no C++20 parenthesized aggregate init
  h.width = t.width, h.height = t.height, h.levels = t.levels;
  h.address = t.address, h.format = t.format, h.max_aniso = t.max_aniso;
  return h;
}

SHARED_FN int level_size(uint size, uint level) { return max(1, int(size >> level)); }

// The level of detail of a footprint whose pixel steps are dx and dy in level-0
// texels (OpenGL 4.6, 8.14.1: rho = max(|dx|, |dy|), lambda = log2 rho), and for
// anisotropic filtering (EXT_texture_filter_anisotropic) the number of probes
// N = min(ceil(Pmax / Pmin), max_aniso) with lambda = log2(Pmax / N).
SHARED_FN float footprint_lod(vec2 dx, vec2 dy, uint max_aniso, OUT(uint) probes) {
  float px = length(dx), py = length(dy);
  float pmax = max(px, py), pmin = min(px, py);
  probes = 1u;
  if (max_aniso > 1u && pmin > 0.0f) probes = uint(min(ceil(pmax / pmin), float(max_aniso)));
  float rho = pmax / float(probes);
  return rho > 0.0f ? log2(rho) : -128.0f;
}

// --- Procedural textures --------------------------------------------------

// An integer hash (a 3D PCG variant, Jarzynski and Olano 2020): uint arithmetic
// wraps alike in GLSL and C++, so both sides see the same lattice values.
SHARED_FN uint hash3(int x, int y, int z) {
  uint a = uint(x) * 1664525u + 1013904223u, b = uint(y) * 1664525u + 1013904223u, c = uint(z) * 1664525u + 1013904223u;
  a += b * c;
  b += c * a;
  c += a * b;
  a ^= a >> 16u;
  b ^= b >> 16u;
  c ^= c >> 16u;
  a += b * c;
  b += c * a;
  c += a * b;
  return a ^ b ^ c;
}

SHARED_FN float lattice(int x, int y, int z) { return float(hash3(x, y, z) >> 8u) / 8388607.5f - 1.0f; }

SHARED_FN float quintic(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// Value noise in [-1, 1]: lattice values blended with the quintic fade.
SHARED_FN float value_noise(vec3 p) {
  vec3 f = floor(p);
  int x = int(f.x), y = int(f.y), z = int(f.z);
  vec3 t = p - f;
  float u = quintic(t.x), v = quintic(t.y), w = quintic(t.z);
  float x00 = lattice(x, y, z) + (lattice(x + 1, y, z) - lattice(x, y, z)) * u;
  float x10 = lattice(x, y + 1, z) + (lattice(x + 1, y + 1, z) - lattice(x, y + 1, z)) * u;
  float x01 = lattice(x, y, z + 1) + (lattice(x + 1, y, z + 1) - lattice(x, y, z + 1)) * u;
  float x11 = lattice(x, y + 1, z + 1) + (lattice(x + 1, y + 1, z + 1) - lattice(x, y + 1, z + 1)) * u;
  float y0 = x00 + (x10 - x00) * v, y1 = x01 + (x11 - x01) * v;
  return y0 + (y1 - y0) * w;
}

// Perlin's turbulence, sum |noise(2^k p)| / 2^k, with only the octaves finer
// than the pixel's footprint `width` left out (the last one faded): detail
// beyond the Nyquist limit would alias (frequency clamping, Norton et al. 1982).
SHARED_FN float turbulence(vec3 p, float width) {
  float sum = 0.0f, scale = 1.0f;
  for (int k = 0; k < 8; ++k) {
    float fade = clamp(2.0f - 4.0f * width * scale, 0.0f, 1.0f);  // 1 below a quarter period, 0 at half
    if (fade == 0.0f) break;
    sum += fade * abs(value_noise(p * scale)) / scale;
    scale *= 2.0f;
  }
  return sum;
}

// The integral of the square wave that is +1 on [0, 1) and -1 on [1, 2).
SHARED_FN float square_integral(float x) {
  float t = x - 2.0f * floor(x * 0.5f);
  return t < 1.0f ? t : 2.0f - t;
}

// The square wave box-filtered over [x - w/2, x + w/2] (exact).
SHARED_FN float filtered_square(float x, float w) {
  if (w < 1e-6f) return x - 2.0f * floor(x * 0.5f) < 1.0f ? 1.0f : -1.0f;
  return (square_integral(x + 0.5f * w) - square_integral(x - 0.5f * w)) / w;
}

// A procedural texture's weight of its second color at texture point q whose
// footprint per axis is fw (the box over the pixel: |dq/dx| + |dq/dy|).
// checker: the box-filtered checker is separable, 1/2 - 1/2 s(x) s(y), exact.
// wood: rings around the y axis, their radius perturbed by turbulence; marble:
// a sine across x perturbed by turbulence. Both fade to their mean where the
// rings or veins get finer than a pixel. `kinds` (bits 1 << PROC_*) holds at
// least the frame's kinds: a kernel specialized for fewer skips the others.
SHARED_FN float procedural_weight(uint type, vec3 q, vec3 fw, float amount, uint kinds) {
  float width = max(fw.x, max(fw.y, fw.z));
  if ((kinds & (1u << PROC_CHECKER)) != 0u && type == PROC_CHECKER)
    return 0.5f - 0.5f * filtered_square(q.x, fw.x) * filtered_square(q.y, fw.y);
  if ((kinds & (1u << PROC_WOOD)) != 0u && type == PROC_WOOD) {
    float r = length(vec2(q.x, q.z)) + amount * turbulence(q * 2.0f, width * 2.0f);
    float ring = r - floor(r);
    float late = ring * ring * ring;  // early wood light, late wood dark at the ring's end
    return late + (0.25f - late) * clamp(2.0f * width - 1.0f, 0.0f, 1.0f);
  }
  if ((kinds & (1u << PROC_MARBLE)) != 0u && type == PROC_MARBLE) {
    float s = 0.5f + 0.5f * sin(6.2831853f * q.x + 8.0f * amount * turbulence(q, width));
    float vein = pow(1.0f - s, 4.0f);
    return vein + (0.2734375f - vein) * clamp(4.0f * width - 1.0f, 0.0f, 1.0f);
  }
  return 0.0f;
}

// --- Bump mapping -----------------------------------------------------------

// Blinn (1978): the surface displaced by a height F along the unit normal n has
// the normal n - g to first order, g the surface gradient of F, which satisfies
// g . Ps = Fs, g . Pt = Ft and g . n = 0 for the tangents Ps = dP/ds, Pt = dP/dt:
// g = (Fs (Pt x n) + Ft (n x Ps)) / (n . (Ps x Pt)).
SHARED_FN vec3 bumped_normal(vec3 n, vec3 ps, vec3 pt, float fs, float ft) {
  float d = dot(n, cross(ps, pt));
  if (abs(d) < 1e-20f) return n;
  vec3 g = (fs * cross(pt, n) + ft * cross(n, ps)) / d;
  return normalize(n - g);
}

// The tangents dP/ds and dP/dt of a triangle from its corners' positions and
// texture coordinates; zero where the texture coordinates are degenerate.
SHARED_FN void triangle_tangents(vec3 p0, vec3 p1, vec3 p2, vec2 t0, vec2 t1, vec2 t2, OUT(vec3) ps, OUT(vec3) pt) {
  vec3 e1 = p1 - p0, e2 = p2 - p0;
  vec2 d1 = t1 - t0, d2 = t2 - t0;
  float det = d1.x * d2.y - d2.x * d1.y;
  ps = vec3(0.0f);
  pt = vec3(0.0f);
  if (det == 0.0f) return;
  ps = (e1 * d2.y - e2 * d1.y) / det;
  pt = (e2 * d1.x - e1 * d2.x) / det;
}

#endif
