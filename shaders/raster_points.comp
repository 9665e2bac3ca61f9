#version 460
// Point primitives into the 64-bit z-buffer (shared/points.h): one invocation
// per point, its square's pixels merged by atomicMax of depth|inverted id as
// the triangles' fragments are, so that points and surfaces hide each other.
#extension GL_GOOGLE_include_directive : require
#include "shared/points.h"
#extension GL_EXT_shader_atomic_int64 : require

layout(local_size_x = POINTS_GROUP_SIZE) in;

layout(std430, binding = POINTS_BINDING_SPLATS) readonly buffer Splats { PointSplat splats[]; };
layout(std430, binding = POINTS_BINDING_ZBUF) buffer ZBuf { uint64_t zbuf[]; };

layout(push_constant) uniform Push { PointsPush push; };
PointsPush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)

void main() {
  pc = push;
  uint k = LINEAR_INVOCATION;
  if (k >= pc.count) return;
  PointSplat s = splats[k];
  uint64_t key = depth_key(s.z, s.id);
  for (int j = 0; j < pc.size; ++j) {
    int y = s.y0 + j;
    if (y < int(pc.row0) || y >= int(pc.row0 + pc.rows)) continue;
    for (int i = 0; i < pc.size; ++i) {
      int x = s.x0 + i;
      if (x < 0 || x >= int(pc.width) || !point_covers(i, j, pc.size, pc.shape)) continue;
      atomicMax(zbuf[uint(y - int(pc.row0)) * pc.width + uint(x)], key);
    }
  }
}
