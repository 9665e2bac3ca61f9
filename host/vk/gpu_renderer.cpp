#include <algorithm>
#include <map>
#include <stdexcept>

#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/gpu.h"
#include "vk/gpu_prepared.h"
#include "vk/kernel.h"
#include "vk/spirv.h"
#include "frame/bands.h"
#include "kernels/kernels.h"

namespace vks {

Gpu::Gpu(const GpuOptions& options) : ctx_(std::make_unique<Context>()) {
  try {
    create_context(*ctx_, {options.device, options.validation, options.instance_extensions, options.swapchain});
  } catch (...) {
    destroy_context(*ctx_);
    throw;
  }
}
Gpu::~Gpu() { destroy_context(*ctx_); }
std::string Gpu::device_name() const { return ctx_->props.deviceName; }
std::string Gpu::driver() const {
  VkPhysicalDeviceDriverProperties d{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &d};
  vkGetPhysicalDeviceProperties2(ctx_->physical, &p);
  return std::string(d.driverName) + " " + d.driverInfo;
}
uint32_t Gpu::max_image_dimension() const { return ctx_->props.limits.maxImageDimension2D; }
uint64_t Gpu::max_storage_buffer_range() const { return ctx_->props.limits.maxStorageBufferRange; }
uint64_t Gpu::binding_limit() const {
  return std::min<uint64_t>(max_storage_buffer_range(), uint64_t(ctx_->props.limits.maxTexelBufferElements) * 4);
}
uint64_t Gpu::validation_messages() const { return ctx_->validation_messages; }
Gpu::PipelineStats Gpu::pipeline_stats() const {
  return {ctx_->pipelines_created, ctx_->variants_from_cache, ctx_->pipeline_ms};
}

std::vector<const Kernel*> GpuRenderer::kernels(const std::vector<KernelKey>& wanted) {
  std::vector<KernelRequest> missing;
  std::vector<const Kernel*> found;
  for (const KernelKey& key : wanted) {
    auto [at, fresh] = k_->made.try_emplace(key);
    if (fresh) missing.push_back({&kKernels[key.first], key.second, &at->second});
    found.push_back(&at->second);
  }
  try {
    create_kernels(gpu_.context(), missing);
  } catch (...) {  // none of this batch is kept, so that a later frame tries again
    for (const KernelRequest& r : missing) destroy_kernel(gpu_.context(), *r.out);
    for (const KernelKey& key : wanted)
      if (auto at = k_->made.find(key); at != k_->made.end() && !at->second.pipeline) k_->made.erase(at);
    throw;
  }
  return found;
}

GpuRenderer::GpuRenderer(Gpu& gpu)
    : gpu_(gpu),
      shade_passes_(gpu.context().props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? SHADE_PASSES_CPU : 1u),
      k_(std::make_unique<Kernels>()),
      pool_(std::make_shared<BufferPool>(gpu.context())),
      kept_(std::make_unique<KeptBuffers>()) {}

GpuRenderer::~GpuRenderer() {
  for (auto& [key, k] : k_->made) destroy_kernel(gpu_.context(), k);
  if (k_->hemicube_queries) vkDestroyQueryPool(gpu_.context().device, k_->hemicube_queries, nullptr);
}

namespace {

using Prepared = GpuRenderer::Prepared;

// A window of `buf` for a chunk: elements [first, end) of `elem` bytes.
BufferRange window(const Buffer* buf, uint64_t first, uint64_t end, uint64_t elem) {
  if (end <= first || end * elem > buf->size) return buf;  // nothing of it read, or unused
  return {buf, first * elem, (end - first) * elem};
}

// A pass's jobs, one buffer per band (cut to the band's rows when there are several).
void add_jobs(Context& ctx, Prepared& p, Prepared::Pass& pass, std::span<const RasterJob> jobs) {
  BufferSet& b = p.buffers;
  if (p.plan.bands.size() == 1) {
    upload(ctx, b.add(jobs.size() * sizeof(RasterJob), 0, "the raster jobs"), jobs);
    pass.jobs.push_back({&b.buffers.back(), uint32_t(jobs.size())});
    return;
  }
  for (const Band& band : split_into_bands(jobs, p.f.height, p.plan.band_rows)) {
    upload(ctx, b.add(band.jobs.size() * sizeof(RasterJob), 0, "the raster jobs of a band"), band.jobs);
    pass.jobs.push_back({&b.buffers.back(), uint32_t(band.jobs.size())});
  }
}

// The per-triangle buffers (windowed where the plan has chunks), the
// materials and lights, and the passes over the triangles with their jobs.
void add_triangle_buffers(Context& ctx, Prepared& p) {
  const Frame& f = p.f;
  BufferSet& b = p.buffers;
  const bool windowed = !p.plan.chunks.empty();
  p.tris = &b.add(f.tris.size() * sizeof(RasterTri), 0, "the raster setup of the triangles", windowed);
  p.shade = &b.add(f.shade.size() * sizeof(TriShade), 0, "the shading records of the triangles", windowed);
  p.vertices = &b.add(f.vertices.size() * sizeof(Vertex), 0, "the vertices", windowed);
  p.corners = &b.add(p.any_corners ? f.shade.size() * sizeof(Corners) : 0, 0, "the lit corners", windowed);
  p.materials = &b.add(f.materials.size() * sizeof(Material));
  p.lights = &b.add(f.lights.size() * sizeof(Light));
  if (!windowed) {
    auto& pass = p.passes.emplace_back(
        Prepared::Pass{p.tris, p.shade, p.vertices, p.corners, uint32_t(f.shade.size()), 0, UINT32_MAX, 0, 0, {}});
    add_jobs(ctx, p, pass, p.plan.jobs);
  }
  for (const Chunk& c : p.plan.chunks) {
    auto& pass = p.passes.emplace_back(Prepared::Pass{window(p.tris, c.tri_base, c.tri_end, sizeof(RasterTri)),
                                                      window(p.shade, c.first, c.end, sizeof(TriShade)),
                                                      window(p.vertices, c.vertex_base, c.vertex_end, sizeof(Vertex)),
                                                      window(p.corners, c.first, c.end, sizeof(Corners)),
                                                      c.end - c.first,
                                                      c.first == 0 ? 0 : c.first + 1,
                                                      // the last chunk's pass shades the points too
                                                      c.end == f.shade.size() ? UINT32_MAX : c.end + 1,
                                                      c.first,
                                                      c.vertex_base,
                                                      {}});
    add_jobs(ctx, p, pass, c.jobs);
  }
}

// The per-pixel buffers of one band, the tile lists and the lines.
void add_pixel_buffers(Context& ctx, Prepared& p, bool color) {
  const Frame& f = p.f;
  BufferSet& b = p.buffers;
  const bool tiled = p.plan.tiled();
  const uint64_t px = uint64_t(f.width) * uint64_t(p.plan.band_rows);
  // Padded to an even pixel count: classify.comp reads it as texels of two entries.
  // (An odd band still fits its binding: the limits are powers of two.)
  p.zbuf = &b.add(p.keep_zbuf ? (px + px % 2) * sizeof(uint64_t) : 0, 0, "the z-buffer (8 bytes per pixel)");
  p.color = &b.add(color ? px * sizeof(glm::vec4) : 0, 0, "the linear color (16 bytes per pixel)");
  p.aov = &b.add(p.aovs ? px * sizeof(AovTexel) : 0);
  p.image = &b.add(px * sizeof(uint32_t));
  p.counters = &b.add(sizeof(uint32_t));
  p.runs = &b.add(tiled ? 0 : (RUN_LIST_HEADER + (px + RUN_PIXELS - 1) / RUN_PIXELS) * sizeof(uint32_t),
                  VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, "the list of runs to shade");  // the raster path's
  p.tile_entries = &b.add(tiled ? f.tiles.size() * sizeof(TileEntry) : 0);
  p.tile_tris = &b.add(tiled ? f.tile_tris.size() * sizeof(uint32_t) : 0);
  if (tiled) upload(ctx, *p.tile_entries, f.tiles), upload(ctx, *p.tile_tris, f.tile_tris);
  p.segs = &b.add(f.segs.size() * sizeof(LineSeg));
  p.line_jobs = &b.add(f.line_jobs.size() * sizeof(LineJob));
  p.edges = &b.add(f.edges.size() * sizeof(EdgeFaces));
  p.tri_faces = &b.add(p.wire ? f.tri_faces.size() * sizeof(uint) : 0);
  p.lbuf = &b.add(p.wire ? px * sizeof(uint32_t) : 0);
  p.points = &b.add(f.points.size() * sizeof(PointSplat), 0, "the points");
  p.point_colors = &b.add(f.points.empty() ? 0 : f.point_colors.size() * sizeof(PointColor), 0, "the points' colors");
  if (!f.points.empty()) upload(ctx, *p.points, f.points), upload(ctx, *p.point_colors, f.point_colors);
}

// A buffer of the pool's that goes back to it when the last holder lets go.
std::shared_ptr<Buffer> held_buffer(std::shared_ptr<BufferPool> pool, Buffer b) {
  return std::shared_ptr<Buffer>(new Buffer(b), [pool](Buffer* held) {
    pool->give(*held);
    delete held;
  });
}

// The textures, and their texels: the kept ones where the frame's are those.
void add_texture_buffers(Context& ctx, Prepared& p, KeptBuffers& kept, const std::shared_ptr<BufferPool>& pool) {
  const Frame& f = p.f;
  p.textures = &p.buffers.add(f.textures.size() * sizeof(TextureInfo));
  upload(ctx, *p.textures, f.textures);
  if (!f.texels) {
    p.texels = &p.buffers.add(0, 0, "the texture texels");
    return;
  }
  if (kept.texels_source != f.texels || kept.texels_size != f.texels->size()) {
    kept.texels.reset();  // back to the pool first: the new one may take its memory
    kept.texels = held_buffer(pool, pool->take(f.texels->size() * sizeof(uint32_t), 0, "the texture texels", false));
    upload(ctx, *kept.texels, *f.texels);
    kept.texels_source = f.texels, kept.texels_size = f.texels->size();
  }
  p.texels = kept.texels.get();
  p.held.push_back(kept.texels);
}

// The shadow maps' frames and texels (the kept ones, where this frame keeps them).
void add_map_buffers(Context& ctx, Prepared& p, KeptBuffers& kept) {
  const Frame& f = p.f;
  BufferSet& b = p.buffers;
  uint64_t texels = 0;
  for (const Frame& sf : f.shadow_frames) {
    texels += uint64_t(sf.width) * sf.height;
    p.shadow_tris.push_back(&b.add(sf.tris.size() * sizeof(RasterTri)));
    p.shadow_jobs.push_back(&b.add(sf.jobs.size() * sizeof(RasterJob)));
    p.shadow_tiles.push_back(&b.add(sf.tiles.size() * sizeof(TileEntry)));
    p.shadow_tile_tris.push_back(&b.add(sf.tile_tris.size() * sizeof(uint32_t)));
    upload(ctx, *p.shadow_tris.back(), sf.tris);
    upload(ctx, *p.shadow_jobs.back(), sf.jobs);
    upload(ctx, *p.shadow_tiles.back(), sf.tiles);
    upload(ctx, *p.shadow_tile_tris.back(), sf.tile_tris);
  }
  p.shadow_maps = &b.add(f.shadow_maps.size() * sizeof(ShadowMap));
  if (f.shadow_maps_kept) {
    for (const ShadowMap& m : f.shadow_maps) texels += uint64_t(m.size) * m.size;
    if (!kept.shadow_texels || kept.shadow_texels->size != std::max<uint64_t>(texels * sizeof(uint64_t), 16))
      throw std::logic_error("a frame keeps shadow maps that the renderer does not hold");
    p.shadow_texels = kept.shadow_texels.get();
    p.held.push_back(kept.shadow_texels);
  } else {
    p.shadow_texels = &b.add(texels * sizeof(uint64_t), 0, "the shadow maps");
  }
  upload(ctx, *p.shadow_maps, f.shadow_maps);
}

void upload_records(Context& ctx, Prepared& p, const GroupedLights& lights) {
  const Frame& f = p.f;
  upload(ctx, *p.segs, f.segs);
  upload(ctx, *p.line_jobs, f.line_jobs);
  upload(ctx, *p.edges, f.edges);
  if (p.wire) upload(ctx, *p.tri_faces, f.tri_faces);
  upload(ctx, *p.tris, f.tris);
  upload(ctx, *p.shade, f.shade);
  upload(ctx, *p.vertices, f.vertices);
  upload(ctx, *p.materials, f.materials);
  upload(ctx, *p.lights, lights.lights);
  upload(ctx, *p.corners, f.given_corners);  // light_corners.comp fills in the lit ones
}

}  // namespace

// The kernels the frame's path dispatches, and only those (lavapipe compiles
// each), created together.
void GpuRenderer::select_kernels(Prepared& p, const LightGroups& groups) {
  const Frame& f = p.f;
  std::vector<KernelKey> wanted;
  std::vector<const Kernel**> slots;
  auto want = [&](const Kernel** slot, KernelId id, std::vector<uint32_t> constants) {
    wanted.push_back({id, std::move(constants)});
    slots.push_back(slot);
  };
  // Shadow maps on the tile path where their frames took it, else rasterized.
  auto shadow_tiled = [](const Frame& sf) { return !sf.tiles.empty(); };
  if (!p.plan.tiled() || !std::all_of(f.shadow_frames.begin(), f.shadow_frames.end(), shadow_tiled))
    want(&p.raster_kernel, kRaster, {});
  if (std::any_of(f.shadow_frames.begin(), f.shadow_frames.end(), shadow_tiled))
    want(&p.shadow_tiles_kernel, kShadowTiles, {});
  if (!p.plan.tiled() && p.wire) want(&p.lines_kernel, kRasterLines, {});
  if (!f.points.empty()) want(&p.points_kernel, kRasterPoints, {});  // never on the tile path (frame.cpp)
  if (f.needs_corners) want(&p.corners_kernel, kLightCorners, light_group_constants(groups));  // as shade.comp's
  std::vector<uint32_t> constants = shade_constants(f, groups, p.outputs, shade_passes_);
  if (p.plan.tiled()) {
    constants.push_back(0);
    for (uint g = 0; g < TILE_GROUPS; ++g) {
      constants.back() = g;  // kListed; group 0 only for the color and AOVs of the tiles without triangles
      if (f.tiles_in_group[g] != 0 && (g != 0 || p.aovs || p.write_color)) want(&p.tile_kernels[g], kTiles, constants);
    }
  } else {
    want(&p.classify_kernel, kClassify, {p.outputs, shade_passes_});
    want(&p.shade_kernel, kShade, constants);
  }
  const std::vector<const Kernel*> made = kernels(wanted);
  for (size_t i = 0; i < made.size(); ++i) *slots[i] = made[i];
}

std::shared_ptr<GpuRenderer::Prepared> GpuRenderer::prepare(const Frame& f, bool aovs, bool color, bool zbuf) {
  Context& ctx = gpu_.context();
  auto p = std::make_shared<Prepared>(ctx, f, aovs, color, pool_);
  p->tiles_per_subgroup = shade_passes_;
  p->pixels = uint64_t(f.width) * uint64_t(f.height);
  p->wire = !f.segs.empty();  // wireframe edges, or line and point primitives
  p->any_corners = has_corners(f);
  const GroupedLights lights = group_lights(f.lights, f.highlights);
  const bool show_solid = f.wireframe == Wireframe::off || f.wireframe == Wireframe::overlay;
  p->outputs = (aovs ? SHADE_WRITE_AOVS : 0u) | (color ? SHADE_WRITE_COLOR : 0u) |
               (show_solid ? SHADE_SHOW_SOLID : 0u) | (p->wire ? SHADE_SHOW_LINES : 0u);
  const uint64_t limit = std::min(band_limit_, gpu_.binding_limit());
  // The largest per-pixel buffer sets the band: AOVs 24, color 16, z-buffer 8 bytes.
  const uint64_t widest = aovs ? sizeof(AovTexel) : color ? sizeof(glm::vec4) : sizeof(uint64_t);
  p->plan = plan_frame(f, {limit, widest, 1ull << 24, tile_path_});
  p->keep_zbuf = zbuf || !p->plan.tiled();
  if (p->keep_zbuf) p->outputs |= SHADE_WRITE_ZBUF;
  select_kernels(*p, lights.groups);
  add_triangle_buffers(ctx, *p);
  add_pixel_buffers(ctx, *p, color);
  add_map_buffers(ctx, *p, *kept_);
  add_texture_buffers(ctx, *p, *kept_, pool_);
  upload_records(ctx, *p, lights);
  // The records the kernels read pixel by pixel.
  share_with_every_core(ctx, {{p->tris, f.tris.size() * sizeof(RasterTri)},
                              {p->shade, f.shade.size() * sizeof(TriShade)},
                              {p->vertices, f.vertices.size() * sizeof(Vertex)},
                              {p->tile_entries, f.tiles.size() * sizeof(TileEntry)},
                              {p->tile_tris, f.tile_tris.size() * sizeof(uint32_t)}});
  pool_->trim();  // what the earlier frames left and this one did not take
  VkQueryPoolCreateInfo qpi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  qpi.queryType = VK_QUERY_TYPE_TIMESTAMP;
  qpi.queryCount = Prepared::kStamps;
  VK_CHECK(vkCreateQueryPool(ctx.device, &qpi, nullptr, &p->queries));
  return p;
}

// The per-pixel buffers' first `rows` rows, downloaded to row `row0` of `out`
// (sized for the whole frame on first use).
void GpuRenderer::download_rows(Prepared& p, int row0, int rows, FrameImages& out, bool image,
                                const PixelViews& in_place) {
  Context& ctx = gpu_.context();
  auto fit = [&](auto& v, bool wanted) {
    if (wanted && v.size() != p.pixels) v.resize(p.pixels);
  };
  const bool zbuf = p.keep_zbuf && !in_place.zbuf, color = p.write_color && !in_place.color,
             aovs = p.aovs && !in_place.aovs;
  fit(out.rgba8, image), fit(out.zbuf, zbuf), fit(out.color, color), fit(out.lines, p.wire), fit(out.aovs, aovs);
  const uint64_t px = uint64_t(p.f.width) * uint64_t(rows), at = uint64_t(p.f.width) * uint64_t(row0);
  if (zbuf) download(ctx, *p.zbuf, out.zbuf.data() + at, px * sizeof(uint64_t));
  if (color) download(ctx, *p.color, out.color.data() + at, px * sizeof(glm::vec4));
  if (image) download(ctx, *p.image, out.rgba8.data() + at, px * sizeof(uint32_t));
  if (p.wire) download(ctx, *p.lbuf, out.lines.data() + at, px * sizeof(uint32_t));
  if (aovs) download(ctx, *p.aov, out.aovs.data() + at, px * sizeof(AovTexel));
}

std::vector<StageTime> GpuRenderer::run(Prepared& p) {
  if (p.plan.tiled()) return run_tiles(p);
  if (p.plan.bands.size() == 1) return run_band(p, 0);
  // Several bands: each band's rows are read back before the next reuses the buffers.
  std::vector<StageTime> total;
  for (size_t b = 0; b < p.plan.bands.size(); ++b) {
    std::vector<StageTime> times = run_band(p, b);
    download_rows(p, p.plan.bands[b].row0, p.plan.bands[b].rows, p.banded);
    if (total.empty())
      total = times;
    else
      for (size_t i = 0; i < times.size(); ++i) total[i].ms += times[i].ms;
  }
  return total;
}

FrameImages GpuRenderer::read(Prepared& p, bool image, const PixelViews& in_place) {
  FrameImages out;
  if (p.plan.bands.size() == 1) {
    download_rows(p, 0, p.f.height, out, image, in_place);
  } else {
    out = std::move(p.banded);
  }
  out.width = p.f.width, out.height = p.f.height;
  uint32_t covered = 0;
  download(gpu_.context(), *p.counters, &covered, sizeof(covered));
  out.covered = covered;
  return out;
}

PixelViews GpuRenderer::in_place(const Prepared& p) const {
  if (p.plan.bands.size() != 1) return {};
  auto mapped = [](const Buffer* b, bool kept) { return kept && b->size ? b->mapped : nullptr; };
  return {static_cast<const uint64_t*>(mapped(p.zbuf, p.keep_zbuf)),
          static_cast<const glm::vec4*>(mapped(p.color, p.write_color)),
          static_cast<const AovTexel*>(mapped(p.aov, p.aovs))};
}

std::shared_ptr<const uint32_t> GpuRenderer::release_image(Prepared& p) {
  if (p.plan.bands.size() != 1 || !p.image->mapped) return nullptr;
  struct Held {
    std::shared_ptr<BufferPool> pool;
    Buffer buffer;
    ~Held() { pool->give(buffer); }
  };
  std::shared_ptr<Held> held(new Held{pool_, p.buffers.release(*p.image)});
  return std::shared_ptr<const uint32_t>(held, static_cast<const uint32_t*>(held->buffer.mapped));
}

bool GpuRenderer::keep_shadow_maps(Prepared& p) {
  if (p.f.shadow_maps.empty()) {
    kept_->shadow_texels.reset();
    return false;
  }
  if (p.f.shadow_maps_kept) return true;
  kept_->shadow_texels = held_buffer(pool_, p.buffers.release(*p.shadow_texels));
  p.shadow_texels = kept_->shadow_texels.get();  // the prepared frame still reads it
  p.held.push_back(kept_->shadow_texels);
  return true;
}

std::vector<uint64_t> GpuRenderer::read_shadow_maps(Prepared& p) {
  std::vector<uint64_t> keys(p.shadow_texels->size / sizeof(uint64_t));
  download(gpu_.context(), *p.shadow_texels, keys.data(), keys.size() * sizeof(uint64_t));
  return keys;
}

double GpuRenderer::bytes_per_pixel(const Prepared& p) const {
  double bytes = 0;
  for (const Buffer* b : {p.zbuf, p.color, p.image, p.aov, p.lbuf, p.runs})
    if (b->size > 16) bytes += double(b->size);               // the others are unused (16-byte stand-ins)
  return bytes / (double(p.image->size) / sizeof(uint32_t));  // per pixel of a band
}

FrameImages GpuRenderer::render(const Frame& f, bool aovs, bool shadow_maps) {
  std::shared_ptr<Prepared> p = prepare(f, aovs);
  std::vector<StageTime> times = run(*p);
  FrameImages out = read(*p);
  if (shadow_maps) out.shadow_texels = read_shadow_maps(*p);
  out.times = std::move(times);
  return out;
}

}  // namespace vks
