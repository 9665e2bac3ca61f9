// The kernels' loads of the shared structs from texel buffers (usamplerBuffer
// views of 4 words per texel, 2 for the z-buffer). The words are the structs'
// std430 layout, so the host uploads the same arrays the CPU reference reads;
// the structs are padded to whole texels of 16 bytes. Each decoder names the
// field every word goes to, and compiles as C++ too (bridge.h's texel buffer
// twin), where a test decodes each struct's bytes and requires the struct
// back field by field.
#ifndef VKSCAN_SHADE_WORDS_H
#define VKSCAN_SHADE_WORDS_H

#include "bridge.h"
#include "lighting.h"
#include "shade.h"
#include "shadow.h"
#include "texture.h"

#define TEXEL_(buf, i) texelFetch(buf, int(i))
#define F4_(u) uintBitsToFloat(u)

// The 64-bit z-buffer entry of pixel p.
SHARED_FN uint64_t zbuf_key(usamplerBuffer zbuf_texels, uint p) {
  uvec4 a = TEXEL_(zbuf_texels, p);
  return packUint2x32(uvec2(a.x, a.y));
}

SHARED_FN TriShade tri_shade_at(usamplerBuffer tri_texels, uint i) {
  uvec4 a = TEXEL_(tri_texels, 4u * i), d = TEXEL_(tri_texels, 4u * i + 3u);
  vec4 b = F4_(TEXEL_(tri_texels, 4u * i + 1u)), c = F4_(TEXEL_(tri_texels, 4u * i + 2u));
  TriShade t;
  t.v0 = a.x, t.v1 = a.y, t.v2 = a.z, t.e0x = F4_(a.w);
  t.e0y = b.x, t.e0z = b.y, t.e1x = b.z, t.e1y = b.w;
  t.e1z = c.x, t.e2x = c.y, t.e2y = c.z, t.e2z = c.w;
  t.material = d.x, t.shading = d.y, t.vertex_od = d.z, t.pad0 = 0u;
  return t;
}

SHARED_FN Vertex vertex_at(usamplerBuffer vertex_texels, uint i) {
  vec4 a = F4_(TEXEL_(vertex_texels, 4u * i)), b = F4_(TEXEL_(vertex_texels, 4u * i + 1u)),
       c = F4_(TEXEL_(vertex_texels, 4u * i + 2u)), d = F4_(TEXEL_(vertex_texels, 4u * i + 3u));
  Vertex v;
  v.px = a.x, v.py = a.y, v.pz = a.z, v.nx = a.w;
  v.ny = b.x, v.nz = b.y, v.s = b.z, v.t = b.w;
  v.mx = c.x, v.my = c.y, v.mz = c.z, v.odr = c.w;
  v.odg = d.x, v.odb = d.y, v.pad0 = 0.0f, v.pad1 = 0.0f;
  return v;
}

SHARED_FN Material material_at(usamplerBuffer material_texels, uint i) {
  vec4 a = F4_(TEXEL_(material_texels, 6u * i)), b = F4_(TEXEL_(material_texels, 6u * i + 1u));
  uvec4 c = TEXEL_(material_texels, 6u * i + 2u), d = TEXEL_(material_texels, 6u * i + 3u);
  vec4 e = F4_(TEXEL_(material_texels, 6u * i + 4u)), f = F4_(TEXEL_(material_texels, 6u * i + 5u));
  Material m;
  m.ka = a.x, m.kd = a.y, m.ks = a.z, m.odr = a.w;
  m.odg = b.x, m.odb = b.y, m.osr = b.z, m.osg = b.w;
  m.osb = F4_(c.x), m.oe = F4_(c.y), m.two_sided = c.z, m.texture = c.w;
  m.bump = d.x, m.bump_scale = F4_(d.y), m.procedural = d.z, m.proc_scale = F4_(d.w);
  m.od2r = e.x, m.od2g = e.y, m.od2b = e.z, m.turbulence = e.w;
  m.uv_scale_s = f.x, m.uv_scale_t = f.y, m.pad0 = 0u, m.pad1 = 0u;
  return m;
}

SHARED_FN Light light_at(usamplerBuffer light_texels, uint i) {
  uvec4 a = TEXEL_(light_texels, 4u * i), d = TEXEL_(light_texels, 4u * i + 3u);
  vec4 b = F4_(TEXEL_(light_texels, 4u * i + 1u)), c = F4_(TEXEL_(light_texels, 4u * i + 2u));
  Light l;
  l.type = a.x, l.r = F4_(a.y), l.g = F4_(a.z), l.b = F4_(a.w);
  l.px = b.x, l.py = b.y, l.pz = b.z, l.dx = b.w;
  l.dy = c.x, l.dz = c.y, l.c1 = c.z, l.c2 = c.w;
  l.cos_spread = F4_(d.x), l.concentration = F4_(d.y), l.shadow_map = d.z, l.shadow_maps = d.w;
  return l;
}

SHARED_FN Corners corners_at(usamplerBuffer corner_texels, uint i) {
  vec4 a = F4_(TEXEL_(corner_texels, 3u * i)), b = F4_(TEXEL_(corner_texels, 3u * i + 1u));
  Corners k;
  k.c[0] = a.x, k.c[1] = a.y, k.c[2] = a.z, k.c[3] = a.w;
  k.c[4] = b.x, k.c[5] = b.y, k.c[6] = b.z, k.c[7] = b.w;
  k.c[8] = F4_(TEXEL_(corner_texels, 3u * i + 2u).x), k.pad[0] = 0.0f, k.pad[1] = 0.0f, k.pad[2] = 0.0f;
  return k;
}

// A TextureInfo's first six words, and level `level`'s offset (its
// level_offset array starts at the third texel).
SHARED_FN TextureHead texture_head_at(usamplerBuffer texture_texels, uint i) {
  uvec4 a = TEXEL_(texture_texels, 6u * i), b = TEXEL_(texture_texels, 6u * i + 1u);
  TextureHead h;
  h.width = a.x, h.height = a.y, h.levels = a.z, h.address = a.w;
  h.format = b.x, h.max_aniso = b.y;
  return h;
}
SHARED_FN uint texture_level_offset_at(usamplerBuffer texture_texels, uint i, uint level) {
  return TEXEL_(texture_texels, 6u * i + 2u + level / 4u)[level % 4u];
}

SHARED_FN ShadowMap shadow_map_at(usamplerBuffer map_texels, uint i) {
  ShadowMap m;
  m.clip_from_world = mat4(F4_(TEXEL_(map_texels, 7u * i)), F4_(TEXEL_(map_texels, 7u * i + 1u)),
                           F4_(TEXEL_(map_texels, 7u * i + 2u)), F4_(TEXEL_(map_texels, 7u * i + 3u)));
  uvec4 a = TEXEL_(map_texels, 7u * i + 4u);
  vec4 b = F4_(TEXEL_(map_texels, 7u * i + 5u));
  m.offset = a.x, m.size = a.y, m.kind = a.z, m.pcf = a.w;
  m.near = b.x, m.far = b.y, m.texel = b.z, m.bias_constant = b.w;
  m.bias_slope = F4_(TEXEL_(map_texels, 7u * i + 6u).x), m.pad0 = 0.0f, m.pad1 = 0.0f, m.pad2 = 0.0f;
  return m;
}

#endif
