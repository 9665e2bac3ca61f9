#version 460
// Lines into the line buffer: one invocation per job (a run of steps of one
// segment); with hidden-line removal each pixel is tested against the solid
// z-buffer first. Wide lines repeat each pixel across the minor axis.
#extension GL_GOOGLE_include_directive : require
#include "shared/lines.h"

layout(local_size_x = LINES_GROUP_SIZE) in;

layout(std430, binding = LINES_BINDING_SEGS) readonly buffer Segs { LineSeg segs[]; };
layout(std430, binding = LINES_BINDING_JOBS) readonly buffer Jobs { LineJob jobs[]; };
layout(std430, binding = LINES_BINDING_ZBUF) readonly buffer ZBuf { uint64_t zbuf[]; };
layout(std430, binding = LINES_BINDING_TRI_FACES) readonly buffer TriFaces { uint tri_faces[]; };
layout(std430, binding = LINES_BINDING_EDGES) readonly buffer Edges { EdgeFaces edges[]; };
layout(std430, binding = LINES_BINDING_LBUF) buffer LBuf { uint lbuf[]; };

layout(push_constant) uniform Push { LinePush push; };
LinePush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)

void main() {
  pc = push;
  uint j = LINEAR_INVOCATION;
  if (j >= pc.job_count) return;
  LineJob job = jobs[j];
  LineSeg s = segs[job.seg];
  bool xm = line_x_major(s);
  int first, steps;
  line_range(s, first, steps);
  for (uint i = job.first; i < job.first + job.count; ++i) {
    int x, y;
    float z;
    line_pixel(s, first, int(i), x, y, z);
    for (int k = 0; k < pc.line_width; ++k) {
      int off = k - (pc.line_width - 1) / 2;
      int px = xm ? x : x + off, py = xm ? y + off : y;
      if (px < 0 || py < int(pc.row0) || px >= int(pc.width) || py >= int(pc.row0 + pc.rows)) continue;
      uint p = uint(py - int(pc.row0)) * pc.width + uint(px);
      if (pc.hidden != 0u) {
        uint64_t solid = zbuf[p];
        uint id = key_id(solid);
        uint face = id != 0u && id < pc.point_id_base ? tri_faces[id - 1u] : 0u;
        if (!line_visible(z, solid, face, edges[s.edge])) continue;
      }
      atomicMax(lbuf[p], s.value);
    }
  }
}
