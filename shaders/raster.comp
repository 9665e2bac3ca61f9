#version 460
// Scanline rasterization (seed ch. 18) into the 64-bit z-buffer (seed 17.2):
// one invocation per job (a band of rows of one triangle), spans from the
// exact edge bounds, fragments merged by atomicMax of depth|inverted id.
#extension GL_GOOGLE_include_directive : require
#include "shared/raster.h"
#extension GL_EXT_shader_atomic_int64 : require

layout(local_size_x = RASTER_GROUP_SIZE) in;

layout(std430, binding = RASTER_BINDING_TRIS) readonly buffer Tris { RasterTri tris[]; };
layout(std430, binding = RASTER_BINDING_JOBS) readonly buffer Jobs { RasterJob jobs[]; };
layout(std430, binding = RASTER_BINDING_ZBUF) buffer ZBuf { uint64_t zbuf[]; };

layout(push_constant) uniform Push { RasterPush pc; };

void main() {
  uint j = LINEAR_INVOCATION;
  if (j >= pc.job_count) return;
  RasterJob job = jobs[j];
  RasterTri t = tris[job.tri];
  for (int y = job.row_begin; y <= job.row_end; ++y) {
    int xl, xr;
    triangle_span(t, y, job.col_begin, job.col_end, xl, xr);
    uint row = pc.zbuf_offset + uint(y) * pc.width;
    for (int x = xl; x <= xr; ++x) {
      atomicMax(zbuf[row + uint(x)], depth_key(depth_at(t, x, y), t.id));
    }
  }
}
