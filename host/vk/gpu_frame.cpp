// Recording a prepared frame's commands: the raster path band by band
// (run_band) and the tile path (run_tiles), each stage between timestamps.
#include <functional>
#include <stdexcept>

#include "vk/check.h"
#include "vk/gpu_prepared.h"
#include "frame/tiles.h"

namespace vks {
namespace {

// The times between the frame's consecutive timestamps, one name each.
std::vector<StageTime> stage_times(Context& ctx, VkQueryPool queries, const std::vector<const char*>& names) {
  uint64_t ticks[GpuRenderer::kMaxStages + 1];
  const uint32_t stamps = uint32_t(names.size()) + 1;
  if (stamps > GpuRenderer::kMaxStages + 1) throw std::logic_error("stage_times: more stages than timestamps");
  VK_CHECK(vkGetQueryPoolResults(ctx.device, queries, 0, stamps, sizeof(ticks), ticks, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double ms = ctx.props.limits.timestampPeriod * 1e-6;
  std::vector<StageTime> times;
  for (uint32_t i = 0; i + 1 < stamps; ++i) times.push_back({names[i], double(ticks[i + 1] - ticks[i]) * ms});
  return times;
}

// Timestamp i of the frame, once the work recorded before it is done.
void stamp(VkCommandBuffer cmd, VkQueryPool queries, uint32_t i) {
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, i);
}

// Pass 1 of the shadows (textbook 18.3): every shadow map's z-buffer, tile
// by tile where its frame took the tile path (no atomics), else rasterized.
void record_shadow_maps(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p) {
  const Frame& f = p.f;
  for (size_t k = 0; k < f.shadow_frames.size(); ++k) {
    const Frame& sf = f.shadow_frames[k];
    const uint32_t offset = f.shadow_maps[k].offset;
    if (!sf.tiles.empty()) {
      const uint32_t tiles = tiles_with_triangles(sf);
      dispatch(ctx, cmd, *p.shadow_tiles_kernel,
               {{SHADOW_TILES_BINDING_TEXELS, p.shadow_texels},
                {SHADOW_TILES_BINDING_ENTRIES, p.shadow_tiles[k]},
                {SHADOW_TILES_BINDING_TILE_TRIS, p.shadow_tile_tris[k]},
                {SHADOW_TILES_BINDING_RASTER_TRIS, p.shadow_tris[k]}},
               ShadowTilesPush{uint(sf.width), offset, tiles, p.tiles_per_subgroup},
               (uint64_t(tiles) + p.tiles_per_subgroup - 1) / p.tiles_per_subgroup * TILE_WIDTH);
      continue;
    }
    dispatch(ctx, cmd, *p.raster_kernel,
             {{RASTER_BINDING_TRIS, p.shadow_tris[k]},
              {RASTER_BINDING_JOBS, p.shadow_jobs[k]},
              {RASTER_BINDING_ZBUF, p.shadow_texels}},
             RasterPush{uint(sf.width), uint(sf.height), uint(sf.jobs.size()), offset}, sf.jobs.size());
  }
}

// The lit corners of every flat or Gouraud triangle, chunk by chunk.
void record_corners(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p) {
  const Frame& f = p.f;
  if (!f.needs_corners) return;
  for (const GpuRenderer::Prepared::Pass& pass : p.passes)
    dispatch(ctx, cmd, *p.corners_kernel,
             {{CORNERS_BINDING_TRIS, pass.shade},
              {CORNERS_BINDING_VERTICES, pass.vertices},
              {CORNERS_BINDING_MATERIALS, p.materials},
              {CORNERS_BINDING_LIGHTS, p.lights},
              {CORNERS_BINDING_CORNERS, pass.corners}},
             CornersPush{pass.count, pass.vertex_base, 0, 0, f.eye.x, f.eye.y, f.eye.z, f.eye.w}, pass.count);
}

ShadePush shade_push(const Frame& f, const GpuRenderer::Prepared::Pass& pass, int row0, int rows) {
  return {uint(f.width),
          uint(f.height),
          f.eye.x,
          f.eye.y,
          f.eye.z,
          f.eye.w,
          f.background.r,
          f.background.g,
          f.background.b,
          f.exposure,
          f.line_color.r,
          f.line_color.g,
          f.line_color.b,
          f.tonemap,
          uint(row0),
          uint(rows),
          pass.id_begin,
          pass.id_end,
          pass.tri_base,
          pass.vertex_base,
          f.point_id_base,
          f.shared_material == kNoMaterial ? 0u : f.shared_material,
          0,
          0};
}

// A band's rows of the frame: where its per-pixel buffers start.
struct BandRows {
  int row0, rows;
  bool first;  // the first band also clears the counts and renders the shadow maps and corners
};

void record_clear(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p, BandRows b) {
  const Frame& f = p.f;
  vkCmdResetQueryPool(cmd, p.queries, 0, GpuRenderer::Prepared::kStamps);
  stamp(cmd, p.queries, 0);
  vkCmdFillBuffer(cmd, p.zbuf->buffer, 0, VK_WHOLE_SIZE, 0);  // the textbook's z = 0: the back plane
  vkCmdFillBuffer(cmd, p.lbuf->buffer, 0, VK_WHOLE_SIZE, 0);
  vkCmdFillBuffer(cmd, p.image->buffer, 0, VK_WHOLE_SIZE, pack_srgb8(tone_map(f.background, f.exposure, f.tonemap)));
  if (b.first) {
    vkCmdFillBuffer(cmd, p.counters->buffer, 0, VK_WHOLE_SIZE, 0);
    if (!f.shadow_maps_kept) vkCmdFillBuffer(cmd, p.shadow_texels->buffer, 0, VK_WHOLE_SIZE, 0);
  }
  barrier(cmd);
  stamp(cmd, p.queries, 1);
  if (b.first) record_shadow_maps(ctx, cmd, p);
  barrier(cmd);
}

void record_raster(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p, const GpuRenderer::Prepared::Pass& pass,
                   size_t band, BandRows b) {
  const Frame& f = p.f;
  const auto [jobs, count] = pass.jobs[band];
  dispatch(ctx, cmd, *p.raster_kernel,
           {{RASTER_BINDING_TRIS, pass.tris}, {RASTER_BINDING_JOBS, jobs}, {RASTER_BINDING_ZBUF, p.zbuf}},
           RasterPush{uint(f.width), uint(f.height), count, 0u - uint(b.row0) * uint(f.width)}, count);
  barrier(cmd);
}

void record_lines_and_corners(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p, BandRows b) {
  const Frame& f = p.f;
  stamp(cmd, p.queries, 2);
  if (p.points_kernel) {  // into the z-buffer, before the lines test against it
    dispatch(
        ctx, cmd, *p.points_kernel, {{POINTS_BINDING_SPLATS, p.points}, {POINTS_BINDING_ZBUF, p.zbuf}},
        PointsPush{uint(f.points.size()), uint(f.width), f.point_size, f.point_shape, uint(b.row0), uint(b.rows), 0, 0},
        f.points.size());
    barrier(cmd);
  }
  if (p.wire)
    dispatch(
        ctx, cmd, *p.lines_kernel,
        {{LINES_BINDING_SEGS, p.segs},
         {LINES_BINDING_JOBS, p.line_jobs},
         {LINES_BINDING_ZBUF, p.zbuf},
         {LINES_BINDING_TRI_FACES, p.tri_faces},
         {LINES_BINDING_EDGES, p.edges},
         {LINES_BINDING_LBUF, p.lbuf}},
        LinePush{uint(f.width), uint(f.height), uint(f.line_jobs.size()), f.wireframe == Wireframe::lines ? 0u : 1u,
                 f.line_width, uint(b.row0), uint(b.rows), f.point_id_base},
        f.line_jobs.size());
  stamp(cmd, p.queries, 3);
  if (b.first) record_corners(ctx, cmd, p);
  barrier(cmd);
  stamp(cmd, p.queries, 4);
}

void record_classify(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p, BandRows b) {
  const Frame& f = p.f;
  const uint64_t pixels = uint64_t(f.width) * uint64_t(b.rows);
  const uint32_t header[RUN_LIST_HEADER] = {0, 1, 1, 0};  // no groups yet, no runs
  vkCmdUpdateBuffer(cmd, p.runs->buffer, 0, sizeof(header), header);
  barrier(cmd);
  dispatch(ctx, cmd, *p.classify_kernel,
           {{CLASSIFY_BINDING_ZBUF, p.zbuf},
            {CLASSIFY_BINDING_LBUF, p.lbuf},
            {CLASSIFY_BINDING_COLOR, p.color},
            {CLASSIFY_BINDING_AOVS, p.aov},
            {CLASSIFY_BINDING_COUNTERS, p.counters},
            {CLASSIFY_BINDING_RUNS, p.runs}},
           ClassifyPush{uint(pixels), f.background.r, f.background.g, f.background.b},
           (pixels + RUN_PIXELS * CLASSIFY_RUNS - 1) / (RUN_PIXELS * CLASSIFY_RUNS));
  barrier(cmd);
  stamp(cmd, p.queries, 5);
}

// The bindings shade.comp and tiles.comp share (shade_kernel.h): the z-buffer,
// a pass's triangles, the materials, lights, maps and the per-pixel outputs.
std::vector<Bound> shading_inputs(const GpuRenderer::Prepared& p, const GpuRenderer::Prepared::Pass& pass) {
  return {{SHADE_BINDING_ZBUF, p.zbuf},
          {SHADE_BINDING_TRIS, pass.shade},
          {SHADE_BINDING_VERTICES, pass.vertices},
          {SHADE_BINDING_MATERIALS, p.materials},
          {SHADE_BINDING_LIGHTS, p.lights},
          {SHADE_BINDING_CORNERS, pass.corners},
          {SHADE_BINDING_COLOR, p.color},
          {SHADE_BINDING_AOVS, p.aov},
          {SHADE_BINDING_IMAGE, p.image},
          {SHADE_BINDING_SHADOW_MAPS, p.shadow_maps},
          {SHADE_BINDING_SHADOW_TEXELS, p.shadow_texels},
          {SHADE_BINDING_TEXTURES, p.textures},
          {SHADE_BINDING_TEXELS, p.texels}};
}

void record_shade(Context& ctx, VkCommandBuffer cmd, GpuRenderer::Prepared& p, const GpuRenderer::Prepared::Pass& pass,
                  BandRows b) {
  std::vector<Bound> bindings = shading_inputs(p, pass);
  bindings.push_back({SHADE_BINDING_RUNS, p.runs});
  bindings.push_back({SHADE_BINDING_LBUF, p.lbuf});
  bindings.push_back({SHADE_BINDING_POINT_COLORS, p.point_colors});  // tiles.comp binds its triangles there
  dispatch_indirect(ctx, cmd, *p.shade_kernel, bindings, shade_push(p.f, pass, b.row0, b.rows), *p.runs);
  barrier(cmd);
}

}  // namespace

// One band of rows: clear, raster, lines, shade, each over every chunk of
// triangles. The first band also clears the covered-pixel count, renders the
// shadow maps and lights the corners, which the later bands reuse.
std::vector<StageTime> GpuRenderer::run_band(Prepared& p, size_t band) {
  Context& ctx = gpu_.context();
  const BandRows b{p.plan.bands[band].row0, p.plan.bands[band].rows, band == 0};
  // The band's steps, each ending in a barrier. With several chunks each
  // chunk's raster and shading is a submit of its own, so that no submit's
  // work grows with the triangle count (a GPU watchdog's concern).
  using Step = std::function<void(VkCommandBuffer)>;
  std::vector<Step> steps;
  steps.push_back([&](VkCommandBuffer cmd) { record_clear(ctx, cmd, p, b); });
  for (const Prepared::Pass& pass : p.passes)
    steps.push_back([&](VkCommandBuffer cmd) { record_raster(ctx, cmd, p, pass, band, b); });
  steps.push_back([&](VkCommandBuffer cmd) { record_lines_and_corners(ctx, cmd, p, b); });
  steps.push_back([&](VkCommandBuffer cmd) { record_classify(ctx, cmd, p, b); });
  for (const Prepared::Pass& pass : p.passes)
    steps.push_back([&](VkCommandBuffer cmd) { record_shade(ctx, cmd, p, pass, b); });
  steps.push_back([&](VkCommandBuffer cmd) { stamp(cmd, p.queries, 6); });
  if (p.passes.size() == 1) {
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
      for (const Step& step : steps) step(cmd);
    });
  } else {
    for (const Step& step : steps) submit_and_wait(ctx, step);
  }
  return stage_times(ctx, p.queries, {"clear", "raster", "lines", "corners", "classify", "shade"});
}

// The tile path: shadow maps and lit corners as run_band makes them, then the
// tiles of each group (tiles.h: tile_group), the background's first, one
// dispatch of tiles.comp each.
std::vector<StageTime> GpuRenderer::run_tiles(Prepared& p) {
  Context& ctx = gpu_.context();
  const Frame& f = p.f;
  const Prepared::Pass& pass = p.passes[0];
  const ShadePush sp = shade_push(f, pass, 0, f.height);
  auto tiles = [&](VkCommandBuffer cmd, uint g) {  // group g's tiles
    const uint32_t count = f.tiles_in_group[g];
    if (!p.tile_kernels[g] || count == 0) return;
    std::vector<Bound> bindings = shading_inputs(p, pass);
    bindings.insert(bindings.end(), {{TILES_BINDING_ENTRIES, p.tile_entries},
                                     {TILES_BINDING_TILE_TRIS, p.tile_tris},
                                     {TILES_BINDING_RASTER_TRIS, pass.tris},
                                     {TILES_BINDING_COUNTERS, p.counters}});
    dispatch(ctx, cmd, *p.tile_kernels[g], bindings, TilesPush{sp, first_tile_of_group(f, g), count, 0, 0},
             (uint64_t(count) + shade_passes_ - 1) / shade_passes_ * TILE_WIDTH);  // kPasses tiles each
  };
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, p.queries, 0, Prepared::kStamps);
    stamp(cmd, p.queries, 0);
    vkCmdFillBuffer(cmd, p.counters->buffer, 0, VK_WHOLE_SIZE, 0);
    if (!f.shadow_maps_kept) vkCmdFillBuffer(cmd, p.shadow_texels->buffer, 0, VK_WHOLE_SIZE, 0);
    if (f.tiles_in_group[0] != 0) {  // a fill is several times faster than a kernel's stores
      if (p.keep_zbuf) vkCmdFillBuffer(cmd, p.zbuf->buffer, 0, VK_WHOLE_SIZE, 0);
      vkCmdFillBuffer(cmd, p.image->buffer, 0, VK_WHOLE_SIZE,
                      pack_srgb8(tone_map(f.background, f.exposure, f.tonemap)));
    }
    barrier(cmd);
    stamp(cmd, p.queries, 1);
    record_shadow_maps(ctx, cmd, p);
    barrier(cmd);
    stamp(cmd, p.queries, 2);
    record_corners(ctx, cmd, p);  // no lines on this path
    barrier(cmd);
    stamp(cmd, p.queries, 3);
    for (uint g = 0; g < TILE_GROUPS; ++g) {  // TILE_GROUPS + 3 stages
      tiles(cmd, g);
      stamp(cmd, p.queries, 4 + g);
    }
  });
  static_assert(TILE_GROUPS == 4, "one stage name per group");
  return stage_times(ctx, p.queries, {"clear", "shadows", "corners", "background", "tiles 1", "tiles 2", "tiles 3+"});
}

}  // namespace vks
