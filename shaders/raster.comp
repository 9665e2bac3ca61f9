#version 460
// Scanline rasterization (textbook ch. 18) into the 64-bit z-buffer (textbook 17.2):
// one invocation per job (a band of rows of one triangle), spans from the
// exact edge bounds, fragments merged by atomicMax of depth|inverted id.
#extension GL_GOOGLE_include_directive : require
#include "shared/raster.h"
#extension GL_EXT_shader_atomic_int64 : require

layout(local_size_x = RASTER_GROUP_SIZE) in;

layout(binding = RASTER_BINDING_TRIS) uniform usamplerBuffer tri_words;
layout(binding = RASTER_BINDING_JOBS) uniform usamplerBuffer job_words;
layout(std430, binding = RASTER_BINDING_ZBUF) buffer ZBuf { uint64_t zbuf[]; };

layout(push_constant) uniform Push { RasterPush push; };
RasterPush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)

void main() {
  pc = push;
  uint j = LINEAR_INVOCATION;
  if (j >= pc.job_count) return;
  RasterJob job = raster_job_at(job_words, j);
  RasterTri t = raster_tri_of(raster_tri_words_at(tri_words, job.tri));
  for (int y = job.row_begin; y <= job.row_end; ++y) {
    int xl, xr;
    triangle_span(t, y, job.col_begin, job.col_end, xl, xr);
    uint row = pc.zbuf_offset + uint(y) * pc.width;
    for (int x = xl; x <= xr; ++x) {
      atomicMax(zbuf[row + uint(x)], depth_key(depth_at(t, x, y), t.id));
    }
  }
}
