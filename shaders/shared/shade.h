// The shading passes (textbook 18.2), shared by light_corners.comp,
// shade.comp, tiles.comp and the CPU reference. Shading reads the visibility
// buffer: each pixel knows its original triangle, recomputes the perspective-
// correct barycentrics of that triangle and shades flat, Gouraud or Phong.
#ifndef VKSCAN_SHADE_H
#define VKSCAN_SHADE_H
#include "bridge.h"
#include "lighting.h"
#include "lines.h"
#include "points.h"
#include "raster.h"
#include "shadow.h"
#include "texture.h"

#define SHADING_FLAT 0u
#define SHADING_GOURAUD 1u
#define SHADING_PHONG 2u
#define SHADING_GIVEN 3u  // corner colors given by the host (radiosity), interpolated

#define CORNERS_BINDING_TRIS 0
#define CORNERS_BINDING_VERTICES 1
#define CORNERS_BINDING_MATERIALS 2
#define CORNERS_BINDING_LIGHTS 3
#define CORNERS_BINDING_CORNERS 4
#define CORNERS_BINDING_COUNT 5

#define SHADE_BINDING_ZBUF 0
#define SHADE_BINDING_TRIS 1
#define SHADE_BINDING_VERTICES 2
#define SHADE_BINDING_MATERIALS 3
#define SHADE_BINDING_LIGHTS 4
#define SHADE_BINDING_CORNERS 5
#define SHADE_BINDING_COLOR 6
#define SHADE_BINDING_AOVS 7
#define SHADE_BINDING_RUNS 8
#define SHADE_BINDING_LBUF 9
#define SHADE_BINDING_IMAGE 10
#define SHADE_BINDING_SHADOW_MAPS 11
#define SHADE_BINDING_SHADOW_TEXELS 12
#define SHADE_BINDING_TEXTURES 13
#define SHADE_BINDING_TEXELS 14
#define SHADE_BINDING_POINT_COLORS 15
#define SHADE_BINDING_COUNT 16
// The bindings shade.comp reads as texel buffers (host/kernels/kernels.h, shade_words.h).
#define SHADE_TEXEL_BINDINGS                                                                  \
  (TEXEL_BINDING(SHADE_BINDING_ZBUF, 2) | TEXEL_BINDING(SHADE_BINDING_TRIS, 4) |              \
   TEXEL_BINDING(SHADE_BINDING_VERTICES, 4) | TEXEL_BINDING(SHADE_BINDING_MATERIALS, 4) |     \
   TEXEL_BINDING(SHADE_BINDING_LIGHTS, 4) | TEXEL_BINDING(SHADE_BINDING_CORNERS, 4) |         \
   TEXEL_BINDING(SHADE_BINDING_LBUF, 1) | TEXEL_BINDING(SHADE_BINDING_SHADOW_MAPS, 4) |       \
   TEXEL_BINDING(SHADE_BINDING_SHADOW_TEXELS, 2) | TEXEL_BINDING(SHADE_BINDING_TEXTURES, 4) | \
   TEXEL_BINDING(SHADE_BINDING_TEXELS, 2) | TEXEL_BINDING(SHADE_BINDING_POINT_COLORS, 4))
#define SHADE_GROUP_SIZE 64

// The shading pass runs only where there is something to shade: the classify
// pass writes the background pixels itself and lists the runs of RUN_PIXELS
// consecutive pixels that hold a triangle or a line. lavapipe executes both
// sides of every branch, so a kernel over all pixels paid for Phong shading
// on the background too (88% of the bunny's 1080p frame). The list starts
// with the indirect dispatch of the shading pass and the run count.
#define RUN_PIXELS 8u
#define RUNS_PER_PASS (SHADE_GROUP_SIZE / RUN_PIXELS)  // the runs a group's invocations shade at once
// Each group of the shading pass walks `passes` x RUNS_PER_PASS consecutive
// runs of the list (a specialization constant of classify.comp and
// shade.comp). lavapipe pays for every invocation it starts, about 100 ns per
// 8 lanes, which is more than a run's shading costs: on a CPU device a group
// makes SHADE_PASSES_CPU passes (the shading pass 1.6x faster on lavapipe);
// a GPU wants many groups in flight, so one pass there. The tile path's
// subgroups take as many tiles each (tiles.comp).
#define SHADE_PASSES_CPU 32u
#define RUN_LIST_HEADER 4u          // groups x, y, z of the shading dispatch; runs listed
#define RUN_LIST_COUNT 3u           // the header word that counts the runs listed
#define RUN_LIST_MAX_GROUPS 65535u  // the least maxComputeWorkGroupCount[0] allowed

// Runs per invocation of the classify pass (for lavapipe's cost per
// invocation; 8 runs were no faster than 4).
#define CLASSIFY_RUNS 4u
#define CLASSIFY_BINDING_ZBUF 0
#define CLASSIFY_BINDING_LBUF 1
#define CLASSIFY_BINDING_COLOR 2
#define CLASSIFY_BINDING_AOVS 3
#define CLASSIFY_BINDING_COUNTERS 4
#define CLASSIFY_BINDING_RUNS 5
#define CLASSIFY_BINDING_COUNT 6
// The z-buffer as texels of two pixels' entries (it is padded to an even pixel count).
#define CLASSIFY_TEXEL_BINDINGS (TEXEL_BINDING(CLASSIFY_BINDING_ZBUF, 4) | TEXEL_BINDING(CLASSIFY_BINDING_LBUF, 1))

// The shading kernel's specialization constants: what a frame needs of it
// (constant_id 0, SHADE_FEATURE_*) and what it writes (constant_id 1, and
// the classify kernel's constant_id 0: SHADE_WRITE_* and SHADE_SHOW_* bits).
// A pipeline per combination: lavapipe runs every branch, even one no lane
// takes (a store skipped by all still costs a loop over the lanes), so only
// code a constant switches off costs nothing.
#define SHADE_FEATURE_SHADOWS 1u
#define SHADE_FEATURE_MAPS 2u
#define SHADE_FEATURE_PHONG 4u    // some triangle is shaded Phong
#define SHADE_FEATURE_CORNERS 8u  // some triangle is shaded flat, Gouraud or by given corner colors
// Which maps the frame's materials use (SHADE_FEATURE_MAPS: any of them), so
// that a pixel runs only those: each pixel ran every kind before, a textured
// one also the anisotropic loop and four more trilinear lookups for the bump
// map it did not have (half of a textured frame's shading time).
#define SHADE_FEATURE_TEXTURE 16u
#define SHADE_FEATURE_BUMP 32u
#define SHADE_FEATURE_ANISO 64u       // a texture is filtered anisotropically (max_aniso > 1)
#define SHADE_FEATURE_VERTEX_OD 128u  // some triangle's vertices carry their own Od (vertex colors)
#define SHADE_FEATURE_POINTS 0x8000u  // the frame draws point primitives (points.h)
// The frame's triangles share one material (ShadePush::material): the
// kernels load it once, not per pixel.
#define SHADE_FEATURE_ONE_MATERIAL 0x10000u
// Else bits 17-20: how many materials the frame has where they are at most
// MATERIAL_CACHE_MAX and an invocation shades many pixels (a CPU device): the
// kernels load them once and a pixel picks its triangle's; 0 where not (each
// pixel loads its own).
#define SHADE_FEATURE_MATERIALS_SHIFT 17u
#define MATERIAL_CACHE_MAX 8u
// Bit 8 + PROC_* for each kind of procedural texture in the frame (texture.h):
// wood and marble each sum eight octaves of noise.
#define SHADE_FEATURE_PROC_SHIFT 8u
#define SHADE_FEATURE_PROCEDURAL \
  (((1u << PROC_CHECKER) | (1u << PROC_WOOD) | (1u << PROC_MARBLE)) << SHADE_FEATURE_PROC_SHIFT)

#define TONEMAP_CLAMP 0u
#define TONEMAP_REINHARD 1u

// A vertex in WC. A zero normal means "none": the face normal is used. (s, t)
// are its texture coordinates (t = 0 at an image's top row), (mx, my, mz)
// its model coordinates, where solid procedural textures are evaluated, and
// (odr, odg, odb) its own diffuse color (vertex colors; read only where its
// triangle's record says so, TriShade::vertex_od).
struct Vertex {
  float px, py, pz;
  float nx, ny, nz;
  float s, t;
  float mx, my, mz;
  float odr, odg, odb;
  float pad0, pad1;
};
SHARED_STRUCT(Vertex, 64);

// Per original triangle (indexed by id - 1). With V_i the clip-space (x, y, w)
// of vertex i, e_i are the rows of adj[V0 V1 V2], so e_i . (x_ndc, y_ndc, 1) is
// proportional to the barycentric weight of vertex i of the point seen through
// that pixel (2D homogeneous rasterization, Olano and Greer 1997). That holds
// for any visible part, so clipped pieces share their original's record and
// get correctly interpolated attributes.
struct TriShade {
  // The vertices and the planes first: the three texels Phong shading reads
  // where the frame's kernel needs neither the material index (one
  // material), nor the mode (Phong only), nor vertex colors.
  uint v0, v1, v2;
  float e0x, e0y, e0z, e1x, e1y, e1z, e2x, e2y, e2z;
  uint material;
  uint shading;    // SHADING_*
  uint vertex_od;  // 1: the vertices' Od replaces the material's (vertex colors)
  uint pad0;       // to 4 texels of 16 bytes (shade_words.h)
};
SHARED_STRUCT(TriShade, 64);

// The three vertex colors of a flat or Gouraud triangle, lit in WC.
struct Corners {
  float c[9];
  float pad[3];  // to 3 texels of 16 bytes (shade_words.h)
};
SHARED_STRUCT(Corners, 48);

// The normal and albedo AOVs of one pixel.
struct AovTexel {
  float nx, ny, nz;
  float ar, ag, ab;
};
SHARED_STRUCT(AovTexel, 24);

struct CornersPush {
  uint tri_count;
  uint vertex_base;  // the first vertex bound (a chunk's, see ShadePush)
  uint pad0, pad1;
  float eye_x, eye_y, eye_z, eye_w;  // homogeneous eye: w = 0 for a parallel camera
};
SHARED_STRUCT(CornersPush, 32);

// Output bits (the specialization constants above).
#define SHADE_WRITE_AOVS 1u
#define SHADE_WRITE_COLOR 2u  // the linear color (an AOV); the image is always written
#define SHADE_SHOW_SOLID 4u   // 0: the faces only hide lines (wireframe lines, hidden)
#define SHADE_SHOW_LINES 8u   // composite the line buffer
// The tile path: store each pixel's z-buffer key (depth and id) for the caller;
// the raster path always has its z-buffer, where its passes meet.
#define SHADE_WRITE_ZBUF 16u

struct ShadePush {
  uint width, height;
  float eye_x, eye_y, eye_z, eye_w;
  float bg_r, bg_g, bg_b;
  float exposure;  // linear scale, 2^EV
  float line_r, line_g, line_b;
  uint tonemap;  // TONEMAP_*
  // The band of rows this dispatch shades (the per-pixel buffers hold only
  // these rows when the image is larger than one storage binding).
  uint row0, rows;
  // The chunk of triangles this dispatch shades when the triangles exceed one
  // binding (host/frame/bands.h): the pixels whose id lies in [id_begin, id_end)
  // (id 0, the background, with the first chunk), the shading records and
  // corners bound from record tri_base on, the vertices from vertex_base on.
  uint id_begin, id_end;
  uint tri_base, vertex_base;
  uint point_id_base;  // the first point's id (Frame::point_id_base): ids from it on are points
  uint material;       // every triangle's, where SHADE_FEATURE_ONE_MATERIAL (Frame::shared_material)
  uint pad1, pad2;
};
SHARED_STRUCT(ShadePush, 96);

// What the classify pass needs of a band (a subset of ShadePush).
struct ClassifyPush {
  uint pixels;  // of the band
  float bg_r, bg_g, bg_b;
};
SHARED_STRUCT(ClassifyPush, 16);

// A pixel the shading pass must visit: a triangle shown there, or a line.
SHARED_FN bool needs_shading(uint id, uint line, uint outputs) {
  return (id != 0u && (outputs & SHADE_SHOW_SOLID) != 0u) || line != 0u;
}

// NDC of the centre of pixel (x, y); row 0 is the top, NDC y points up.
SHARED_FN vec2 pixel_ndc(int x, int y, uint width, uint height) {
  return vec2((float(x) + 0.5f) / float(width) * 2.0f - 1.0f, 1.0f - (float(y) + 0.5f) / float(height) * 2.0f);
}

// Perspective-correct barycentric weights of the original triangle at `ndc`.
SHARED_FN vec3 perspective_barycentrics(TriShade t, vec2 ndc) {
  precise vec3 u = vec3(t.e0x * ndc.x + t.e0y * ndc.y + t.e0z, t.e1x * ndc.x + t.e1y * ndc.y + t.e1z,
                        t.e2x * ndc.x + t.e2y * ndc.y + t.e2z);
  precise float sum = u.x + u.y + u.z;
  // Only a triangle seen exactly edge-on has sum 0, and it covers no pixel centre.
  return sum != 0.0f ? u / sum : vec3(1.0f / 3.0f);
}

SHARED_FN vec3 vertex_position(Vertex v) { return vec3(v.px, v.py, v.pz); }
SHARED_FN vec2 vertex_st(Vertex v) { return vec2(v.s, v.t); }
SHARED_FN vec3 vertex_model(Vertex v) { return vec3(v.mx, v.my, v.mz); }
SHARED_FN vec3 vertex_od(Vertex v) { return vec3(v.odr, v.odg, v.odb); }

// The exact change of the perspective-correct barycentrics per pixel step in x
// and y: the derivatives of u / sum(u) with u = E (x_ndc, y_ndc, 1), times the
// NDC size of a pixel (2 / width across, -2 / height down). A compute kernel
// has no 2x2 quads to difference, and needs none.
SHARED_FN void barycentric_steps(TriShade t, vec2 ndc, uint width, uint height, OUT(vec3) dx, OUT(vec3) dy) {
  vec3 u = vec3(t.e0x * ndc.x + t.e0y * ndc.y + t.e0z, t.e1x * ndc.x + t.e1y * ndc.y + t.e1z,
                t.e2x * ndc.x + t.e2y * ndc.y + t.e2z);
  float sum = u.x + u.y + u.z;
  vec3 ex = vec3(t.e0x, t.e1x, t.e2x), ey = vec3(t.e0y, t.e1y, t.e2y);
  float sx = ex.x + ex.y + ex.z, sy = ey.x + ey.y + ey.z;
  dx = vec3(0.0f);
  dy = vec3(0.0f);
  if (sum == 0.0f) return;
  dx = (ex * sum - u * sx) / (sum * sum) * (2.0f / float(width));
  dy = (ey * sum - u * sy) / (sum * sum) * (-2.0f / float(height));
}

SHARED_FN vec3 face_normal(Vertex a, Vertex b, Vertex c) {
  vec3 n = cross(vertex_position(b) - vertex_position(a), vertex_position(c) - vertex_position(a));
  float len = length(n);
  return len > 0.0f ? n / len : vec3(0.0f);
}

// The vertex's own normal, or the face normal where it has none.
SHARED_FN vec3 vertex_normal(Vertex v, vec3 face) {
  vec3 n = vec3(v.nx, v.ny, v.nz);
  return dot(n, n) > 0.0f ? n : face;
}

SHARED_FN vec3 corner_color(Corners c, int i) { return vec3(c.c[3 * i], c.c[3 * i + 1], c.c[3 * i + 2]); }

// A point of the original triangle seen through a pixel: WC position and the
// interpolated unit normal (Phong shading interpolates both, textbook 18.2).
struct SurfacePoint {
  vec3 p;
  vec3 n;
};

SHARED_FN SurfacePoint surface_point(Vertex a, Vertex b, Vertex c, vec3 w) {
  vec3 face = face_normal(a, b, c);
  SurfacePoint s;
  s.p = vertex_position(a) * w.x + vertex_position(b) * w.y + vertex_position(c) * w.z;
  vec3 n = vertex_normal(a, face) * w.x + vertex_normal(b, face) * w.y + vertex_normal(c, face) * w.z;
  float len = length(n);
  s.n = len > 0.0f ? n / len : face;
  return s;
}

// Flat: the mean of the three vertex colors; Gouraud (and given colors): the
// vertex colors interpolated (perspective-correct). Phong is lit per pixel.
SHARED_FN vec3 corner_shading(uint shading, Corners c, vec3 w) {
  if (shading == SHADING_FLAT) return (corner_color(c, 0) + corner_color(c, 1) + corner_color(c, 2)) / 3.0f;
  return corner_color(c, 0) * w.x + corner_color(c, 1) * w.y + corner_color(c, 2) * w.z;
}

SHARED_FN vec3 albedo(Material m) { return vec3(m.odr, m.odg, m.odb); }

// Flat and Gouraud shading of a textured (or procedural) material light the
// corners with Od = 1 and multiply the pixel's texture color in afterwards
// (OpenGL's GL_MODULATE): the texture is not sampled only at the corners.
SHARED_FN bool colored_by_map(Material m) { return m.texture != 0u || m.procedural != PROC_NONE; }
SHARED_FN Material corner_material(Material m) {
  if (colored_by_map(m)) m.odr = m.odg = m.odb = 1.0f;
  return m;
}
SHARED_FN vec3 corner_modulation(Material m) { return colored_by_map(m) ? albedo(m) : vec3(1.0f); }

// A vertex color `od` in place of the material's Od: multiplied by the
// texture's (or procedural) color where the material has one, as OpenGL's
// GL_MODULATE and glTF's COLOR_0 times baseColorTexture do.
SHARED_FN Material with_vertex_od(Material m, vec3 od) {
  vec3 c = colored_by_map(m) ? albedo(m) * od : od;
  m.odr = c.x, m.odg = c.y, m.odb = c.z;
  return m;
}

// The exact sRGB transfer curve (IEC 61966-2-1) after clamping to [0, 1].
SHARED_FN float linear_to_srgb(float c) {
  c = clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * pow(c, 1.0f / 2.4f) - 0.055f;
}

// Exposure, then the tone map (clamp, or Reinhard's c / (1 + c) per channel).
SHARED_FN vec3 tone_map(vec3 c, float exposure, uint tonemap) {
  c = c * exposure;
  return tonemap == TONEMAP_REINHARD ? c / (vec3(1.0f) + c) : c;
}

// The 8-bit code of linear c, round(255 linear_to_srgb(c)), without pow()
// (lavapipe's pow is a log2 and an exp2 polynomial per channel; this is 3-4%
// faster over the 4K Cornell box's shading pass). With q = c^(1/4) the curve's power
// c^(1/2.4) is q^(5/3), smooth enough on [0.0031308, 1] for a cubic in q (the
// interpolant at 4 Chebyshev nodes) to stay within 0.075 of 255
// linear_to_srgb(c). The one code boundary that close to the estimate is the
// half-integer h next to it, and c lies above h's linear value exactly when
// c^(1/2.4) >= T = (h / 255 + 0.055) / 1.055, that is c^5 >= T^12: products
// only, so the code is exact except within a few float ulps of a boundary.
SHARED_FN uint srgb8(float c) {
  c = clamp(c, 0.0f, 1.0f);
  if (c <= 0.0031308f) return uint(12.92f * c * 255.0f + 0.5f);
  float q = sqrt(sqrt(c));
  float estimate = ((-33.652938f * q + 240.58535f) * q + 66.545207f) * q - 18.516744f;
  float h = floor(estimate) + 0.5f;
  precise float t = (h + 14.025f) / 269.025f;  // (h / 255 + 0.055) / 1.055
  precise float t3 = t * t * t, t6 = t3 * t3, c2 = c * c;
  return uint(h) + (c2 * c2 * c >= t6 * t6 ? 1u : 0u);
}

// Linear RGB -> 8-bit sRGB packed as RGBA in little-endian byte order.
SHARED_FN uint pack_srgb8(vec3 c) { return srgb8(c.x) | (srgb8(c.y) << 8) | (srgb8(c.z) << 16) | (255u << 24); }

#endif
