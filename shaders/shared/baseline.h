// The benchmark baseline: the same triangles drawn by Vulkan's graphics
// pipeline with the same Phong shading (textbook 18.1-18.2, lighting.h) in a
// fragment shader, the hardware depth test and an sRGB attachment.
#ifndef VKSCAN_BASELINE_H
#define VKSCAN_BASELINE_H
#include "bridge.h"
#include "lighting.h"

#define BASELINE_BINDING_MATERIALS 0
#define BASELINE_BINDING_LIGHTS 1
#define BASELINE_BINDING_TRI_MATERIAL 2
#define BASELINE_BINDING_COUNT 3
// All three read as texel buffers, as shade.comp reads them (an equal peer).
#define BASELINE_TEXEL_BINDINGS                                                               \
  (TEXEL_BINDING(BASELINE_BINDING_MATERIALS, 4) | TEXEL_BINDING(BASELINE_BINDING_LIGHTS, 4) | \
   TEXEL_BINDING(BASELINE_BINDING_TRI_MATERIAL, 1))

struct BaselinePush {
  mat4 clip_from_world;
  float eye_x, eye_y, eye_z, eye_w;
  float exposure;
  uint tonemap;
  uint pad0, pad1;
};
SHARED_STRUCT(BaselinePush, 96);

// The points' baseline (POINT_LIST): the same points as raster_points.comp
// draws, squares of `size` pixels, in their colors.
struct PointsBaselinePush {
  mat4 clip_from_world;
  float size;
  float exposure;
  uint tonemap;
  uint pad0;
};
SHARED_STRUCT(PointsBaselinePush, 80);

#endif
