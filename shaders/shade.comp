#version 460
// Shading from the visibility buffer: each pixel looks up the triangle that
// won its z-buffer entry and shades it (a headlight for now).
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = SHADE_BINDING_ZBUF) readonly buffer ZBuf { uint64_t zbuf[]; };
layout(std430, binding = SHADE_BINDING_TRIS) readonly buffer Tris { TriShade tris[]; };
layout(std430, binding = SHADE_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, binding = SHADE_BINDING_COUNTERS) buffer Counters { uint covered; };

layout(push_constant) uniform Push { ShadePush pc; };

void main() {
  uint p = LINEAR_INVOCATION;
  bool inside = p < pc.width * pc.height;
  uint id = inside ? key_id(zbuf[p]) : 0u;
  // Count covered pixels with one atomic per subgroup, not one per pixel.
  uint n = subgroupBallotBitCount(subgroupBallot(id != 0u));
  if (subgroupElect() && n != 0u) atomicAdd(covered, n);
  if (!inside) return;
  vec3 c = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
  if (id != 0u) {
    vec2 ndc = pixel_ndc(int(p % pc.width), int(p / pc.width), pc.width, pc.height);
    c = headlight(tris[id - 1u], ndc, vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w));
  }
  color[p] = vec4(c, 1.0);
}
