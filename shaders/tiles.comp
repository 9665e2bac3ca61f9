#version 460
// The tile path (shared/tiles.h): a subgroup of TILE_WIDTH invocations takes
// kPasses consecutive tiles, each invocation a column of TILE_ROWS pixels of
// each. For each triangle a tile lists, the exact edge functions (raster.h's
// fill rule) are stepped down the column and the nearest fragment kept as the
// z-buffer would keep it;
// then each pixel is shaded as shade.comp shades it (shared/shade_kernel.h).
// A dispatch takes one group of tiles (kListed, tiles.h): where a tile lists
// at most TILE_PRELOAD_MAX triangles, their shading inputs are loaded once
// for the column and each pixel picks its triangle's; where it lists more,
// each pixel loads its own (the triangles' raster records, though, are
// loaded a subgroup's worth at a time and handed round); where none, only
// the linear color and the AOVs are written (the host fills the z-buffer and
// the image). The z-buffer is written only where the caller reads it back
// (SHADE_WRITE_ZBUF): 8 bytes a pixel stored lane by lane on lavapipe.
#extension GL_GOOGLE_include_directive : require
#include "shared/tiles.h"
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = TILES_BINDING_ZBUF) writeonly buffer ZBuf { uint64_t zbuf[]; };
layout(binding = TILES_BINDING_ENTRIES) uniform usamplerBuffer tile_texels;
layout(binding = TILES_BINDING_TILE_TRIS) uniform usamplerBuffer tile_tri_texels;
layout(binding = TILES_BINDING_RASTER_TRIS) uniform usamplerBuffer raster_tri_texels;
layout(std430, binding = TILES_BINDING_COUNTERS) buffer Counters { uint covered; };
layout(push_constant) uniform Push { TilesPush push; };
ShadePush pc;  // = push.shade, read at the top of main() (bridge.h: PUSH_ONCE)
#define SHADE_KERNEL_NO_POINTS
#include "shared/shade_kernel.h"
layout(constant_id = 9) const uint kListed = TILE_LISTED_SEVERAL;
const bool kPreloaded = kListed != 0u && kListed <= TILE_PRELOAD_MAX;

#define TILE_KEY uint64_t  // which triangle is nearest: the shading needs its id
#define TILE_KEY_OF(depth, id) depth_key(depth, id)
#include "shared/tile_columns.h"

// Column lane_linear % TILE_WIDTH of tile `tile` of the dispatch's
// entries; returns how many of its pixels show a triangle.
uint shade_tile_column(uint tile) {
  uvec4 entry = texelFetch(tile_texels, int(push.tile_first + tile));
  int x = int(entry.x + lane_linear % TILE_WIDTH), y0 = int(entry.y);
  uint64_t key[TILE_ROWS];
  for (uint r = 0u; r < TILE_ROWS; ++r) key[r] = uint64_t(0);
  uint ids[TILE_PRELOAD_MAX];  // kPreloaded: the listed triangles' ids
  if (kPreloaded) {
    for (uint k = 0u; k < kListed; ++k) {  // a constant count: unrolled
      RasterTri t = raster_tri_of(raster_tri_texels_at(raster_tri_texels, texelFetch(tile_tri_texels, int(entry.z + k)).x));
      ids[k] = t.id;
      nearest_in_column(t, x, y0, key);
    }
  } else if (kListed != 0u) {
    nearest_of_listed(entry, x, y0, key);
  }
  ShadeInputs inputs[TILE_PRELOAD_MAX];
  for (uint j = 0u; j < TILE_PRELOAD_MAX; ++j)
    if (kPreloaded && j < kListed) inputs[j] = shade_inputs(ids[j]);
  uint covered_here = 0u;
  // Not unrolled: the shading is inlined once, not TILE_ROWS times (the
  // driver compiles each variant when it first runs, and lavapipe took
  // 0.7 s a variant unrolled). key[] stays in registers: row r's key is
  // picked by constant indices, not read at a variable one.
  [[dont_unroll]] for (uint r = 0u; r < TILE_ROWS; ++r) {
    uint64_t key_r = key[0];
    [[unroll]] for (uint q = 1u; q < TILE_ROWS; ++q)
      if (r == q) key_r = key[q];
    uint y = uint(y0) + r;
    bool inside = uint(x) < pc.width && y < pc.rows;
    uint id = key_id(key_r);
    covered_here += inside && id != 0u ? 1u : 0u;
    if (!inside) continue;
    uint p = y * pc.width + uint(x);
    AovTexel aov = AovTexel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    vec3 c = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
    if (kListed != 0u) {  // else the host fills the z-buffer and the image
      if ((kOutputs & SHADE_WRITE_ZBUF) != 0u) zbuf[p] = key_r;
      if (!kPreloaded) {
        c = shade_visible(uint(x), y, id, 0u, aov);
      } else if (id != 0u && (kOutputs & SHADE_SHOW_SOLID) != 0u) {
        ShadeInputs s = inputs[0];
        for (uint j = 1u; j < TILE_PRELOAD_MAX; ++j)
          if (j < kListed && id == ids[j]) s = inputs[j];
        c = shade_surface(uint(x), y, s, aov);
      }
      image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap));
    }
    if ((kOutputs & SHADE_WRITE_COLOR) != 0u) color[p] = vec4(c, 1.0);
    if ((kOutputs & SHADE_WRITE_AOVS) != 0u) aovs[p] = aov;
  }
  return covered_here;
}

// Each subgroup takes kPasses consecutive tiles (SHADE_PASSES_CPU on a CPU
// device, whose cost per invocation was about a tenth of a tile's; 1 on a GPU).
void main() {
  pc = push.shade;
  load_frame_constants();
  set_lane_linear(SHADE_GROUP_SIZE);
  uint first = lane_linear / TILE_WIDTH * kPasses;
  uint covered_here = 0u;  // this lane's, summed over the subgroup at the end
  [[dont_unroll]] for (uint i = 0u; i < kPasses && first + i < push.tile_count; ++i)
    covered_here += shade_tile_column(first + i);
  // One sum and one atomic per subgroup (a ballot per row was 8-10% of the
  // tile pass: lavapipe builds a ballot lane by lane).
  uint covered_by_subgroup = subgroupAdd(covered_here);
  if (subgroupElect() && covered_by_subgroup != 0u) atomicAdd(covered, covered_by_subgroup);
}
