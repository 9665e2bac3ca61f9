// Point primitives, shared by raster_points.comp, the shading kernels and the
// CPU reference. A point is a square of size x size pixels around its
// projected centre, snapped as OpenGL's unsmoothed points are: an odd size
// centres it on the pixel that holds the point, an even size on the pixel
// corner nearest to it. A disc keeps the pixels of that square whose centres
// lie inside the circle of diameter `size` about the snapped centre. Points
// write the z-buffer like triangles, at one depth across the point and with
// ids after every triangle's, so surfaces and other points hide them by depth.
#ifndef VKSCAN_POINTS_H
#define VKSCAN_POINTS_H
#include "bridge.h"
#include "raster.h"

#define POINTS_BINDING_SPLATS 0
#define POINTS_BINDING_ZBUF 1
#define POINTS_BINDING_COUNT 2
#define POINTS_GROUP_SIZE 64

#define POINT_SQUARE 0u
#define POINT_DISC 1u

// One point inside the view volume: the top-left pixel of its square, its
// reversed depth and its id (Frame::point_id_base + its index in the scene).
struct PointSplat {
  int x0, y0;
  float z;
  uint id;
};
SHARED_STRUCT(PointSplat, 16);

// What a point's pixels show (indexed by id - point_id_base): linear RGB, unlit.
struct PointColor {
  float r, g, b;
  float pad;
};
SHARED_STRUCT(PointColor, 16);

struct PointsPush {
  uint count;       // splats
  uint width;       // of the image
  int size;         // pixels across
  uint shape;       // POINT_*
  uint row0, rows;  // the band of rows the z-buffer holds
  uint pad0, pad1;
};
SHARED_STRUCT(PointsPush, 32);

// The first pixel column (row) of a point of `size` pixels whose centre lies
// at device coordinate `sub` in 1/256 pixel: floor((sub - 128 (size - 1)) / 256).
SHARED_FN int point_origin(int sub, int size) {
  return int(floor_div_pos(int64_t(sub) - int64_t(SUBPIXEL_HALF) * int64_t(size - 1), SUBPIXEL_ONE));
}

// Whether pixel (i, j) of a point's square belongs to it. With u, v twice the
// offsets of that pixel's centre from the square's (integers), a disc keeps
// u^2 + v^2 < size^2: exact, so both backends keep the same pixels.
SHARED_FN bool point_covers(int i, int j, int size, uint shape) {
  int u = 2 * i - (size - 1), v = 2 * j - (size - 1);
  return shape == POINT_SQUARE || u * u + v * v < size * size;
}

#endif
