// The bridge that lets every header in shaders/shared/ compile both as GLSL
// (included by the kernels) and as C++ (included by the host and the CPU
// reference), so that each struct, binding number and formula is written once.
#ifndef VKSCAN_BRIDGE_H
#define VKSCAN_BRIDGE_H

#ifdef __cplusplus
#include <cmath>
#include <cstring>
#include <cstdint>
#include <glm/glm.hpp>
using uint = std::uint32_t;
using glm::abs;
using glm::clamp;
using glm::cross;
using glm::dot;
using glm::floor;
using glm::ivec2;
using glm::length;
using glm::mat4;
using glm::max;
using glm::min;
using glm::normalize;
using glm::pow;
using glm::sqrt;
using glm::uvec2;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using std::ceil;
using std::exp2;
using std::int64_t;
using std::log2;
using std::sin;
using std::uint64_t;
inline float uintBitsToFloat(uint u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline uint floatBitsToUint(float f) {
  uint u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline int floatBitsToInt(float f) {
  int i;
  std::memcpy(&i, &f, 4);
  return i;
}
using glm::uvec4;
inline vec4 uintBitsToFloat(uvec4 u) {
  return vec4(uintBitsToFloat(u.x), uintBitsToFloat(u.y), uintBitsToFloat(u.z), uintBitsToFloat(u.w));
}
inline uint64_t packUint2x32(uvec2 v) { return uint64_t(v.y) << 32 | v.x; }
// The C++ twin of a usamplerBuffer (an R32, RG32 or RGBA32_UINT view of
// `words` words per texel), so that the kernels' decoders (shade_words.h)
// run on the host too; missing components read (0, 0, 1) as Vulkan's do.
struct usamplerBuffer {
  const uint* words;
  uint per_texel;
};
inline uvec4 texelFetch(usamplerBuffer b, int i) {
  uvec4 t(0u, 0u, 0u, 1u);
  for (uint k = 0; k < b.per_texel; ++k) t[int(k)] = b.words[size_t(i) * b.per_texel + k];
  return t;
}
// `precise` forbids fused or reordered float arithmetic in GLSL; the C++
// side gets the same guarantee from -ffp-contract=off (see CMakeLists.txt).
#define precise
#define SHARED_FN inline
#define CONST constexpr
#define INOUT(T) T&
#define OUT(T) T&
#define SHARED_STRUCT(name, bytes) static_assert(sizeof(name) == (bytes), #name " must match its std430 size")
// Binding `binding` of a kernel is read as a texel buffer of `words` 32-bit
// words per texel (host/kernels/kernels.h): 4 bits per binding of a 64-bit mask.
#define TEXEL_BINDING(binding, words) (uint64_t(words) << (4 * (binding)))
// Words per texel of `binding` in such a mask (0: a storage buffer); bindings
// from 16 on are storage buffers.
inline uint texel_words(uint64_t texel_bindings, uint binding) {
  return binding < 16 ? uint(texel_bindings >> (4 * binding)) & 15u : 0u;
}
#else
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define SHARED_FN
#define CONST const
#define INOUT(T) inout T
#define OUT(T) out T
#define SHARED_STRUCT(name, bytes)
// PUSH_ONCE: lavapipe (Mesa 22.3) loads a push constant that is read under
// divergent control flow (in a branch, or a loop some lanes have left) lane
// by lane, a bounds-checked gather per word; read at the top of main(),
// before any branch, it is one scalar load. So each kernel names its push
// block's member `push` and copies it to the global `pc` first thing (the
// tile pass compiles to 22% fewer instructions).
// 1D work is dispatched as a 2D grid of groups (at most 65,535 per dimension).
#define LINEAR_INVOCATION (gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x + gl_GlobalInvocationID.x)
#endif

#endif
