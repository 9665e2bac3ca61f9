#version 460
// One hemicube face: every cell adds its delta form factor to the patch that
// won the cell's z-buffer entry (integer atomics: exact and order independent).
#extension GL_GOOGLE_include_directive : require
#include "shared/hemicube.h"
#extension GL_EXT_shader_atomic_int64 : require

layout(local_size_x = HEMICUBE_GROUP_SIZE) in;

layout(std430, binding = HEMICUBE_BINDING_ZBUF) readonly buffer ZBuf { uint64_t zbuf[]; };
layout(std430, binding = HEMICUBE_BINDING_TRI_PATCH) readonly buffer TriPatch { uint tri_patch[]; };
layout(std430, binding = HEMICUBE_BINDING_WEIGHTS) readonly buffer Weights { uint64_t weights[]; };
layout(std430, binding = HEMICUBE_BINDING_ROW) buffer Row { uint64_t row[]; };

layout(push_constant) uniform Push { HemicubePush push; };
HemicubePush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)

void main() {
  pc = push;
  uint p = LINEAR_INVOCATION;
  if (p >= pc.width * pc.height) return;
  uint id = key_id(zbuf[p]);
  if (id != 0u) atomicAdd(row[tri_patch[id - 1u]], weights[pc.weight_offset + p]);
}
