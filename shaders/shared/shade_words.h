// GLSL only: the kernels' loads of the shared structs from texel buffers
// (usamplerBuffer views of 4 words per texel, 2 for the z-buffer). The words are the structs' std430 layout, so the host uploads
// the same arrays the CPU reference reads; the structs are padded to whole
// texels of 16 bytes.
#ifndef VKSCAN_SHADE_WORDS_H
#define VKSCAN_SHADE_WORDS_H

#define TEXEL_(buf, i) texelFetch(buf, int(i))
#define F4_(u) uintBitsToFloat(u)

// The 64-bit z-buffer entry of pixel p.
uint64_t zbuf_key(usamplerBuffer zbuf_texels, uint p) { return packUint2x32(TEXEL_(zbuf_texels, p).xy); }

TriShade tri_shade_at(usamplerBuffer tri_texels, uint i) {
  uvec4 a = TEXEL_(tri_texels, 4u * i), b = TEXEL_(tri_texels, 4u * i + 1u);
  vec4 c = F4_(TEXEL_(tri_texels, 4u * i + 2u)), d = F4_(TEXEL_(tri_texels, 4u * i + 3u));
  return TriShade(a.x, a.y, a.z, a.w, b.x, F4_(b.y), F4_(b.z), F4_(b.w), c.x, c.y, c.z, c.w, d.x, d.y, 0u, 0u);
}

Vertex vertex_at(usamplerBuffer vertex_texels, uint i) {
  vec4 a = F4_(TEXEL_(vertex_texels, 3u * i)), b = F4_(TEXEL_(vertex_texels, 3u * i + 1u)),
       c = F4_(TEXEL_(vertex_texels, 3u * i + 2u));
  return Vertex(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c.x, c.y, c.z, 0.0);
}

Material material_at(usamplerBuffer material_texels, uint i) {
  vec4 a = F4_(TEXEL_(material_texels, 6u * i)), b = F4_(TEXEL_(material_texels, 6u * i + 1u));
  uvec4 c = TEXEL_(material_texels, 6u * i + 2u), d = TEXEL_(material_texels, 6u * i + 3u);
  vec4 e = F4_(TEXEL_(material_texels, 6u * i + 4u)), f = F4_(TEXEL_(material_texels, 6u * i + 5u));
  return Material(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, F4_(c.x), F4_(c.y), c.z, c.w, d.x, F4_(d.y), d.z, F4_(d.w),
                  e.x, e.y, e.z, e.w, f.x, f.y, 0u, 0u);
}

Light light_at(usamplerBuffer light_texels, uint i) {
  uvec4 a = TEXEL_(light_texels, 4u * i), d = TEXEL_(light_texels, 4u * i + 3u);
  vec4 b = F4_(TEXEL_(light_texels, 4u * i + 1u)), c = F4_(TEXEL_(light_texels, 4u * i + 2u));
  return Light(a.x, F4_(a.y), F4_(a.z), F4_(a.w), b.x, b.y, b.z, b.w, c.x, c.y, c.z, c.w, F4_(d.x), F4_(d.y), d.z, d.w);
}

Corners corners_at(usamplerBuffer corner_texels, uint i) {
  vec4 a = F4_(TEXEL_(corner_texels, 3u * i)), b = F4_(TEXEL_(corner_texels, 3u * i + 1u));
  float c = F4_(TEXEL_(corner_texels, 3u * i + 2u).x);
  return Corners(float[9](a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c), float[3](0.0, 0.0, 0.0));
}

// A TextureInfo's first six words, and level `level`'s offset (its
// level_offset array starts at the third texel).
TextureHead texture_head_at(usamplerBuffer texture_texels, uint i) {
  uvec4 a = TEXEL_(texture_texels, 6u * i), b = TEXEL_(texture_texels, 6u * i + 1u);
  return TextureHead(a.x, a.y, a.z, a.w, b.x, b.y);
}
uint texture_level_offset_at(usamplerBuffer texture_texels, uint i, uint level) {
  return TEXEL_(texture_texels, 6u * i + 2u + level / 4u)[level % 4u];
}

ShadowMap shadow_map_at(usamplerBuffer map_texels, uint i) {
  mat4 clip = mat4(F4_(TEXEL_(map_texels, 7u * i)), F4_(TEXEL_(map_texels, 7u * i + 1u)),
                   F4_(TEXEL_(map_texels, 7u * i + 2u)), F4_(TEXEL_(map_texels, 7u * i + 3u)));
  uvec4 a = TEXEL_(map_texels, 7u * i + 4u);
  vec4 b = F4_(TEXEL_(map_texels, 7u * i + 5u));
  float c = F4_(TEXEL_(map_texels, 7u * i + 6u).x);
  return ShadowMap(clip, a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c, 0.0, 0.0, 0.0);
}

#endif
