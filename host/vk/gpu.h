// The GPU as the rest of vkscan sees it: no Vulkan types cross this header.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frame/frame.h"
#include "kernels/kernels.h"

namespace vks {

struct Context;

struct GpuOptions {
  int device = -1;          // --device N; -1 picks discrete > integrated > virtual > cpu
  bool validation = false;  // enable VK_LAYER_KHRONOS_validation and count its messages
  // For a window (vk/present.h): its instance extensions, and VK_KHR_swapchain.
  std::vector<std::string> instance_extensions;
  bool swapchain = false;
};

// What `vkscan devices` prints about each Vulkan device.
struct DeviceInfo {
  int index = 0;
  std::string name, type, driver, api, missing;  // missing: what vkscan needs and it lacks
  uint32_t subgroup_size = 0, max_groups_x = 0, max_image = 0;
  uint64_t max_storage_buffer = 0, device_local_bytes = 0;
  bool int64_atomics = false;
  bool chosen = false;  // the one vkscan picks without --device
};
std::vector<DeviceInfo> list_devices();

class Gpu {
 public:
  explicit Gpu(const GpuOptions& options);
  ~Gpu();
  Gpu(const Gpu&) = delete;
  Gpu& operator=(const Gpu&) = delete;

  std::string device_name() const;
  std::string driver() const;  // driver name and version string
  uint32_t max_image_dimension() const;
  uint64_t max_storage_buffer_range() const;
  // The bytes one binding of the renderer may hold: a storage buffer's range,
  // and a texel buffer's element limit at the smallest texels (4 bytes).
  uint64_t binding_limit() const;
  uint64_t validation_messages() const;
  // Compute pipelines created, how many from modules an earlier process had
  // specialized, and the milliseconds spent creating them.
  struct PipelineStats {
    uint32_t created = 0, from_cache = 0;
    double ms = 0;
  };
  PipelineStats pipeline_stats() const;
  Context& context() { return *ctx_; }

 private:
  std::unique_ptr<Context> ctx_;
};

// The compute path: clear, raster, lines, light corners, shade; one submit,
// timestamps per stage. With `aovs` the normal and albedo AOVs are read back
// too, with `shadow_maps` the shadow maps' z-buffers.
class GpuRenderer {
 public:
  explicit GpuRenderer(Gpu& gpu);
  ~GpuRenderer();
  FrameImages render(const Frame& frame, bool aovs = false, bool shadow_maps = false);

  // The same in three steps, for benchmarks: upload once, run many frames
  // (returning the GPU stage times from timestamp queries), read back once.
  struct Prepared;
  // `color`: keep the linear color too (render() always does). `zbuf`: keep
  // the z-buffer (depth and id keys) for read(); without it a frame on the
  // tile path neither clears nor writes one (read() then returns none).
  std::shared_ptr<Prepared> prepare(const Frame& frame, bool aovs = false, bool color = true, bool zbuf = true);
  std::vector<StageTime> run(Prepared& prepared);
  // `image`: read the 8-bit image back too (else take it with release_image);
  // the per-pixel buffers `in_place` has are not read back.
  FrameImages read(Prepared& prepared, bool image = true, const PixelViews& in_place = {});
  // The z-buffer, linear color and AOV buffers the frame keeps, in the
  // device's memory where the host sees it and the frame is one band (else
  // null: read() them); valid while `prepared` lives. Unpacked from there,
  // a 1080p frame's keys are not copied first.
  PixelViews in_place(const Prepared& prepared) const;
  // The 8-bit image's buffer itself, handed over where the host sees the
  // device's memory and the frame is one band (else null: read() it): it
  // goes back to this renderer's pool when the last copy of the pointer goes.
  std::shared_ptr<const uint32_t> release_image(Prepared& prepared);
  std::vector<uint64_t> read_shadow_maps(Prepared& prepared);  // every map's z-buffer keys
  // Keeps the frame's shadow maps for a later frame that keeps them
  // (Frame::shadow_maps_kept: the frame after must be prepared after this
  // call); returns whether there are any. A frame without maps lets go of them.
  bool keep_shadow_maps(Prepared& prepared);
  // Device memory the prepared frame keeps per pixel (z-buffer, color, image, AOVs, lines, run list).
  double bytes_per_pixel(const Prepared& prepared) const;
  // The most bytes one per-pixel buffer may take before the image is split
  // into bands of rows (the device's largest storage binding, or less: tests
  // lower it to render in bands at small sizes).
  void set_band_limit(uint64_t bytes) { band_limit_ = bytes; }
  // The passes of a shading group over the run list (shade.h: SHADE_PASSES_CPU
  // on a CPU device, 1 on a GPU); tests set 1 to walk a list longer than one dispatch.
  void set_shade_passes(uint32_t passes) { shade_passes_ = passes; }
  // Whether frames of large triangles take the tile path (shaders/shared/tiles.h;
  // on by default); tests turn it off to compare it with the raster path.
  void set_tile_path(bool on) { tile_path_ = on; }
  static constexpr uint32_t kMaxStages = 7;  // timed per frame (FrameImages::times)

  // A hemicube's form-factor row: the five item-buffer frames rasterized, each
  // cell's fixed-point delta form factor (`weights`: top N x N, then a side
  // N x N/2) added to the patch of the triangle it sees; with `items`, each
  // face's z-buffer too (the item buffer that closed-form form factors take
  // visibility from). No weights: no row, the item buffers only.
  // With `times`, the GPU's time in the rasters and in the sums is added to it.
  struct HemicubeGpuTimes {
    double raster_ms = 0, sum_ms = 0;
  };
  static constexpr uint32_t kHemicubeStamps = 11;  // around five faces' rasters and sums
  std::vector<uint64_t> hemicube(const std::vector<Frame>& faces, const std::vector<uint32_t>& tri_patch,
                                 const std::vector<uint64_t>& weights, uint32_t patches,
                                 std::vector<std::vector<uint64_t>>* items = nullptr,
                                 HemicubeGpuTimes* times = nullptr);

 private:
  struct Kernels;
  // The kernels `wanted` names (a kernel and its specialization constants),
  // those this renderer has not made yet created together, in order.
  using KernelKey = std::pair<KernelId, std::vector<uint32_t>>;
  std::vector<const struct Kernel*> kernels(const std::vector<KernelKey>& wanted);
  void select_kernels(Prepared& p, const LightGroups& groups);
  std::vector<StageTime> run_band(Prepared& p, size_t band);
  std::vector<StageTime> run_tiles(Prepared& p);
  void download_rows(Prepared& p, int row0, int rows, FrameImages& out, bool image = true,
                     const PixelViews& in_place = {});
  Gpu& gpu_;
  uint64_t band_limit_ = UINT64_MAX;
  uint32_t shade_passes_;
  bool tile_path_ = true;
  std::unique_ptr<Kernels> k_;
  // The buffers of frames this renderer prepared and that are gone, for the next (vk/buffer.h).
  std::shared_ptr<struct BufferPool> pool_;
  std::unique_ptr<struct KeptBuffers> kept_;  // from frame to frame (vk/gpu_prepared.h)
};

// The benchmark baseline: the frame's triangles (all of them, culled and
// clipped by the hardware) drawn by the graphics pipeline with the same Phong
// shading in a fragment shader and the hardware depth test.
class GraphicsBaseline {
 public:
  // `meshes`: the frame's, whose every triangle casts shadows into its maps.
  GraphicsBaseline(Gpu& gpu, const Frame& frame, const std::vector<Mesh>& meshes);
  ~GraphicsBaseline();
  void run();                     // one frame: shadow maps, clear, draw
  std::vector<uint32_t> image();  // one more frame, read back as RGBA8 (sRGB)
  struct State;                   // host/vk/graphics_baseline.cpp's

 private:
  void draw(bool copy_out);
  std::unique_ptr<State> s_;
};

// The benchmark baseline of a point cloud: every point of `meshes` (the
// frame's, clipped by the hardware) drawn by the graphics pipeline as a
// POINT_LIST of squares of the frame's point size, in the frame's point
// colors, with the hardware depth test.
class PointsBaseline {
 public:
  PointsBaseline(Gpu& gpu, const Frame& frame, const std::vector<Mesh>& meshes);
  ~PointsBaseline();
  void run();                     // one frame: clear, draw
  std::vector<uint32_t> image();  // one more frame, read back as RGBA8 (sRGB)

 private:
  void draw(bool copy_out);
  struct State;
  std::unique_ptr<State> s_;
};

// The peer rasterizer no one here wrote: the same clip-space triangles drawn by
// the Vulkan graphics pipeline (hardware depth test, GREATER, cleared to 0),
// returning per pixel the id (1 + index in `clip`, 0 = background) and depth.
struct PeerImages {
  std::vector<uint32_t> ids;
  std::vector<float> depth;
};
PeerImages render_peer(Gpu& gpu, const std::vector<glm::vec4>& clip, int width, int height, bool cull_back);

}  // namespace vks
