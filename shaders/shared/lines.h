// Edges as lines (textbook 17.3, the 3D-wire applet), shared by raster_lines.comp
// and the CPU reference. Endpoints are snapped to 8 subpixel bits like
// triangle vertices. A line steps along its major axis through every pixel
// centre in [start, end) (half open, so that the edges of a closed polygon
// draw each corner once) and takes, in that column (row), the pixel that
// contains the exact point of the line: one pixel per step, found by one exact
// integer division, so both backends draw the same pixels.
#ifndef VKSCAN_LINES_H
#define VKSCAN_LINES_H
#include "bridge.h"
#include "raster.h"

#define LINES_BINDING_SEGS 0
#define LINES_BINDING_JOBS 1
#define LINES_BINDING_ZBUF 2
#define LINES_BINDING_TRI_FACES 3
#define LINES_BINDING_EDGES 4
#define LINES_BINDING_LBUF 5
#define LINES_BINDING_COUNT 6
#define LINES_GROUP_SIZE 64

// Line buffer values (the larger wins a pixel): 0 nothing, LINE_EDGE a
// wireframe edge (drawn in the line color), LINE_MATERIAL + m a line or point
// primitive of material m (drawn in its Od, unlit).
#define LINE_EDGE 1u
#define LINE_MATERIAL 2u

// Long lines are cut into jobs of at most this many steps.
#define LINE_JOB_STEPS 512

// Hidden-line removal: a line pixel on another face than its own counts as in
// front if its depth is within this fraction of the face's depth (reversed
// depth is proportional to 1 / distance, so this is a relative distance).
CONST float HIDDEN_LINE_OFFSET = 1e-4f;

// A clipped, snapped edge. Depth along it is affine in the major coordinate.
struct LineSeg {
  int x0, y0, x1, y1;  // device coordinates in 1/256 pixel, y down
  float z0;            // reversed depth at (x0, y0)
  float dz;            // depth change per subpixel unit along the major axis
  uint edge;           // index into the edge records
  uint value;          // what the line buffer gets: LINE_EDGE, or LINE_MATERIAL + a material
};
SHARED_STRUCT(LineSeg, 32);

// The faces on either side of an edge (0: none), for hidden-line removal.
struct EdgeFaces {
  uint face0, face1;
};
SHARED_STRUCT(EdgeFaces, 8);

struct LineJob {
  uint seg;
  uint first, count;  // steps [first, first + count) of the segment
};
SHARED_STRUCT(LineJob, 12);

struct LinePush {
  uint width, height;
  uint job_count;
  uint hidden;         // 1: test against the solid z-buffer
  int line_width;      // pixels across the line (1 exact)
  uint row0, rows;     // the band of rows the z-buffer and line buffer hold
  uint point_id_base;  // ids from it on are points (points.h), which have no face
};
SHARED_STRUCT(LinePush, 32);

SHARED_FN bool line_x_major(LineSeg s) { return abs(s.x1 - s.x0) >= abs(s.y1 - s.y0); }

// The first pixel index along the major axis and the step count: the pixel
// centres 256i + 128 in [a0, a1) when a1 > a0, in (a1, a0] when a1 < a0.
SHARED_FN void line_range(LineSeg s, OUT(int) first, OUT(int) steps) {
  bool xm = line_x_major(s);
  int64_t a0 = int64_t(xm ? s.x0 : s.y0), a1 = int64_t(xm ? s.x1 : s.y1);
  if (a1 > a0) {
    first = int(-floor_div_pos(-(a0 - SUBPIXEL_HALF), SUBPIXEL_ONE));  // ceil
    int end = int(-floor_div_pos(-(a1 - SUBPIXEL_HALF), SUBPIXEL_ONE));
    steps = max(end - first, 0);
  } else if (a1 < a0) {
    first = int(floor_div_pos(a0 - SUBPIXEL_HALF, SUBPIXEL_ONE));
    int end = int(floor_div_pos(a1 - SUBPIXEL_HALF, SUBPIXEL_ONE));
    steps = max(first - end, 0);
  } else {
    first = 0;
    steps = 0;  // zero length: nothing
  }
}

// Pixel and depth of step i.
SHARED_FN void line_pixel(LineSeg s, int first, int i, OUT(int) x, OUT(int) y, OUT(float) z) {
  bool xm = line_x_major(s);
  int64_t a0 = int64_t(xm ? s.x0 : s.y0), a1 = int64_t(xm ? s.x1 : s.y1);
  int64_t b0 = int64_t(xm ? s.y0 : s.x0), b1 = int64_t(xm ? s.y1 : s.x1);
  int64_t da = a1 - a0, db = b1 - b0;
  int a = a1 > a0 ? first + i : first - i;
  int64_t c = int64_t(a) * SUBPIXEL_ONE + SUBPIXEL_HALF;  // the pixel centre on the major axis
  // The minor coordinate there is b0 + (c - a0) db / da; its pixel is floor(. / 256).
  int64_t num = b0 * da + (c - a0) * db, den = da * SUBPIXEL_ONE;
  int b = int(den > 0 ? floor_div_pos(num, den) : floor_div_pos(-num, -den));
  x = xm ? a : b;
  y = xm ? b : a;
  precise float zz = s.z0 + s.dz * float(c - a0);
  z = clamp(zz, 0.0f, 1.0f);
}

// Hidden-line removal against the solid z-buffer entry of the pixel: visible
// over the background, on one of the edge's own faces, or in front of
// another face (by the relative offset above).
SHARED_FN bool line_visible(float z, uint64_t solid, uint winner_face, EdgeFaces e) {
  if (solid == uint64_t(0)) return true;
  if (winner_face != 0u && (winner_face == e.face0 || winner_face == e.face1)) return true;
  return z >= key_depth(solid) * (1.0f - HIDDEN_LINE_OFFSET);
}

#endif
