// Hemicube form factors (textbook 20.4): each face of the hemicube is rendered by
// the ordinary rasterizer into the z-buffer (the item buffer: depth | triangle
// id), then every cell adds its delta form factor to the patch it sees. The
// delta form factors are integrated exactly per cell on the host (in double)
// and stored in fixed point, 2^-50 per unit, so that the sums are exact,
// independent of the order of the atomics, and equal on both backends.
#ifndef VKSCAN_HEMICUBE_H
#define VKSCAN_HEMICUBE_H
#include "bridge.h"
#include "raster.h"

#define HEMICUBE_BINDING_ZBUF 0
#define HEMICUBE_BINDING_TRI_PATCH 1
#define HEMICUBE_BINDING_WEIGHTS 2
#define HEMICUBE_BINDING_ROW 3
#define HEMICUBE_BINDING_COUNT 4
#define HEMICUBE_GROUP_SIZE 64

#ifdef __cplusplus
constexpr double HEMICUBE_UNIT_SCALE = 1125899906842624.0;  // 2^50 fixed-point units per 1
#endif

struct HemicubePush {
  uint width, height;  // N x N (top) or N x N/2 (a side)
  uint weight_offset;  // the face's first cell in the weight table
  uint pad;
};
SHARED_STRUCT(HemicubePush, 16);

#endif
