// The library API's Renderer (include/vkscan/vkscan.h): a frame is the
// scene's settings with the caller's replaced (api/frame_settings.h), then
// build_frame and the GPU path or the CPU reference, the frame's memory kept
// for the next; the images are the renderer's own buffers where they can be.
#include <cmath>
#include <mutex>

#include "api/frame_settings.h"
#include "api/scene_impl.h"
#include "frame/camera.h"
#include "frame/motion.h"
#include "kernels/shader_compiler.h"
#include "reference/cpu_reference.h"
#include "scene/names.h"
#include "util/parallel.h"
#include "vk/gpu.h"

namespace vkscan {
namespace {

template <class T, size_t N>
std::optional<T> choice(const std::optional<std::string>& name, const vks::Named<T> (&table)[N], const char* what) {
  if (!name) return std::nullopt;
  if (std::optional<T> v = vks::find_name(table, *name)) return v;
  throw std::invalid_argument(std::string(what) + ": '" + *name + "' is not " + vks::name_list(table));
}

glm::vec3 vec3(const Vec3& v) { return glm::vec3(float(v[0]), float(v[1]), float(v[2])); }

// The caller's settings and camera parts as the frame's overrides.
vks::FrameOverrides overrides(const Settings& s, const Camera& c, int width, int height) {
  vks::FrameOverrides o;
  o.width = width, o.height = height;
  o.shading = choice(s.shading, vks::kShadingNames, "shading");
  o.cull = choice(s.cull, vks::kCullNames, "cull");
  o.wireframe = choice(s.wireframe, vks::kWireframeNames, "wireframe");
  o.tonemap = choice(s.tonemap, vks::kTonemapNames, "tonemap");
  o.max_anisotropy = choice(s.texture_filter, vks::kTextureFilterNames, "texture_filter");
  if (s.exposure && !std::isfinite(*s.exposure)) throw std::invalid_argument("exposure: must be finite");
  if (s.exposure) o.exposure = float(*s.exposure);
  o.shadows = s.shadows;
  if (s.line_color) {
    const glm::vec3 lc = vec3(*s.line_color);
    if (!(lc.x >= 0 && lc.y >= 0 && lc.z >= 0) || !std::isfinite(lc.x + lc.y + lc.z))
      throw std::invalid_argument("line_color: three finite numbers >= 0");
    o.line_color = lc;
  }
  if (s.line_width && (*s.line_width < 1 || *s.line_width > 64))
    throw std::invalid_argument("line_width: from 1 to 64 pixels");
  o.line_width = s.line_width;
  if (s.point_size && (*s.point_size < 1 || *s.point_size > 64))
    throw std::invalid_argument("point_size: from 1 to 64 pixels");
  o.point_size = s.point_size;
  o.point_shape = choice(s.point_shape, vks::kPointShapeNames, "point_shape");
  if (!c.from_scene) return o;
  o.camera_name = c.scene_camera;
  const Camera::Parts& p = c.parts;
  if (p.eye) o.camera.eye = vec3(*p.eye);
  if (p.target) o.camera.target = vec3(*p.target);
  if (p.up) o.camera.up = vec3(*p.up);
  if (p.fovy) o.camera.fovy = float(*p.fovy);
  if (p.near) o.camera.near = float(*p.near);
  if (p.far) o.camera.far = float(*p.far);
  if (p.parallel) o.camera.projection = *p.parallel ? vks::Projection::parallel : vks::Projection::perspective;
  if (p.window) o.camera.window = glm::vec2(float((*p.window)[0]), float((*p.window)[1]));
  return o;
}

// A look-at or intrinsic camera (not the scene's), fitted to the box where
// near and far are not given.
vks::Camera frame_camera(const Camera& c, const vks::Bounds& bounds, int w, int h) {
  vks::CameraSpec spec;
  spec.eye = vec3(c.eye), spec.target = vec3(c.target), spec.up = vec3(c.up);
  spec.fovy = float(c.fovy);
  if (c.near > 0) spec.near = float(c.near);
  if (c.far > 0) spec.far = float(c.far);
  vks::Camera out = vks::resolve_camera({}, spec, bounds, double(w) / double(h));
  if (c.intrinsic) out.lens = glm::dvec4(2 * c.fx / w, 2 * c.fy / h, 1 - (2 * c.cx + 1) / w, (2 * c.cy + 1) / h - 1);
  return out;
}

// Every light's maps side by side, as `vkscan render --aov shadow` writes them.
std::vector<ShadowMaps> shadow_maps_of(const vks::Frame& f, const std::vector<uint64_t>& keys) {
  std::vector<ShadowMaps> out(f.lights.size());
  for (size_t i = 0; i < f.lights.size(); ++i) {
    const Light& l = f.lights[i];
    if (l.shadow_map == 0) continue;
    const int size = int(f.shadow_maps[l.shadow_map - 1].size), count = int(l.shadow_maps);
    ShadowMaps& m = out[i];
    m.width = size * count, m.height = size;
    m.depth.resize(size_t(m.width) * size);
    for (int k = 0; k < count; ++k) {
      const ShadowMap& map = f.shadow_maps[l.shadow_map - 1 + k];
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
          m.depth[size_t(y) * m.width + k * size + x] = key_depth(keys[map.offset + y * size + x]);
    }
  }
  return out;
}

FrameReport report_of(const vks::Frame& f, const vks::FrameImages& im) {
  const vks::FrameStats& st = f.stats;
  FrameReport r;
  r.triangles_in = st.triangles_in, r.culled_box = st.culled_box, r.culled_backface = st.culled_backface;
  r.culled_outside = st.culled_outside, r.clipped = st.clipped, r.pieces = st.pieces, r.rasterized = st.rasterized;
  r.raster_jobs = st.jobs, r.tiles = st.tiles, r.tiles_shaded = st.tiles_shaded, r.tile_entries = st.tile_entries;
  r.tiles_preloaded = st.tiles_preloaded, r.edges = st.edges, r.line_segments = st.line_segments;
  r.points_in = st.points_in, r.points_drawn = st.points_drawn;
  r.pixels_covered = im.covered;
  r.lines = f.wireframe != vks::Wireframe::off;
  r.shadow_maps = f.shadow_maps.size(), r.shadow_maps_kept = f.shadow_maps_kept;
  for (const vks::StageTime& t : st.host) r.host_ms.emplace_back(t.name, t.ms);
  for (const vks::StageTime& t : im.times) r.device_ms.emplace_back(t.name, t.ms);
  return r;
}

// The AOVs asked for, from the frame's buffers: the color buffer is handed
// over as it is (RGBA8, what a PNG holds); the rest are unpacked in parallel,
// from the buffers `from` points to (im's own, or the device's where the
// host sees them).
Images images_of(vks::FrameImages& im, const vks::Frame& f, const vks::Scene& scene, const vks::Camera& cam,
                 unsigned aovs, Pixels<uint32_t> color, const vks::PixelViews& from) {
  Images out;
  out.color = std::move(color);
  out.width = im.width, out.height = im.height, out.exposure = f.exposure;
  out.report = report_of(f, im);
  const size_t n = size_t(im.width) * size_t(im.height);
  if ((aovs & kColor) && out.color.empty()) out.color = Pixels<uint32_t>(std::move(im.rgba8));
  auto rgb = [&](Values<float>& v, auto at) {
    v.resize(n * 3);
    vks::parallel_for(n, [&](size_t p) {
      const glm::vec3 c = at(p);
      v[3 * p] = c.x, v[3 * p + 1] = c.y, v[3 * p + 2] = c.z;
    });
  };
  const uint64_t* const keys = from.zbuf;
  const glm::vec4* const linear = from.color;
  const AovTexel* const texels = from.aovs;
  if (aovs & kLinear) rgb(out.linear, [&](size_t p) { return glm::vec3(linear[p]); });
  if (aovs & kNormal) rgb(out.normal, [&](size_t p) { return glm::vec3(texels[p].nx, texels[p].ny, texels[p].nz); });
  if (aovs & kAlbedo) rgb(out.albedo, [&](size_t p) { return glm::vec3(texels[p].ar, texels[p].ag, texels[p].ab); });
  if (aovs & kDepth) out.depth.resize(n);
  if (aovs & kZ) out.z.resize(n);
  if (aovs & kIds) out.ids.resize(n);
  if (aovs & kObject) out.object.resize(n);
  const std::vector<uint32_t> first = (aovs & kObject) ? vks::object_first_ids(scene.meshes) : std::vector<uint32_t>{};
  if (aovs & (kDepth | kZ | kIds | kObject))
    vks::parallel_for(n, [&](size_t p) {
      const uint64_t key = keys[p];
      const uint32_t id = key_id(key);
      const float depth = key_depth(key);
      if (aovs & kDepth) out.depth[p] = depth;
      if (aovs & kZ) out.z[p] = id == 0 ? 0.0f : float(vks::view_distance(cam, depth));
      if (aovs & kIds) out.ids[p] = id;
      if (aovs & kObject) out.object[p] = vks::object_of(first, id);
    });
  if (aovs & kShadow) out.shadow_maps = shadow_maps_of(f, im.shadow_texels);
  return out;
}

}  // namespace

namespace {

// The camera a frame sees through `camera`, as render() resolves it.
vks::Camera camera_for(const Scene& scene, const Camera& camera, int width, int height) {
  const vks::Bounds& bounds = scene.impl().bounds;
  return camera.from_scene
             ? vks::frame_settings(overrides({}, camera, width, height), scene.impl().scene, bounds).camera
             : frame_camera(camera, bounds, width, height);
}

glm::dmat4 clip_from_world(const vks::Camera& c, int width, int height) {
  return vks::projection_matrix(c, double(width) / double(height)) * vks::view_matrix(c);
}

// The motion AOV of a frame whose triangle ids are `ids`, against `previous`.
Values<float> motion_of(const Scene& scene, const vks::Camera& now, const Previous* previous,
                        const Values<uint32_t>& ids, int width, int height) {
  vks::MotionFrames m;
  m.width = width, m.height = height;
  m.clip_from_world = clip_from_world(now, width, height);
  m.previous_clip_from_world =
      previous ? clip_from_world(camera_for(scene, previous->camera, width, height), width, height) : m.clip_from_world;
  if (previous && !previous->transforms.empty()) {
    if (previous->transforms.size() != size_t(scene.object_count()))
      throw std::invalid_argument("previous transforms: " + std::to_string(previous->transforms.size()) +
                                  " given, one per object (" + std::to_string(scene.object_count()) + ")");
    for (const Mat4& t : previous->transforms) {
      glm::dmat4 g;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          if (!std::isfinite(t[4 * r + c])) throw std::invalid_argument("previous transforms: must be finite");
          g[c][r] = t[4 * r + c];
        }
      m.previous_models.push_back(g);
    }
  }
  const std::vector<glm::vec2> v = vks::motion_vectors(scene.impl().scene.meshes, ids, m);
  Values<float> out(v.size() * 2);
  for (size_t p = 0; p < v.size(); ++p) out[2 * p] = v[p].x, out[2 * p + 1] = v[p].y;
  return out;
}

}  // namespace

LookAt resolve_camera(const Scene& scene, const Camera& camera, int width, int height) {
  if (width < 1 || height < 1) throw std::invalid_argument("width, height: must be at least 1");
  const vks::Camera c = camera_for(scene, camera, width, height);
  auto vec = [](glm::vec3 v) { return Vec3{v.x, v.y, v.z}; };
  return {vec(c.eye), vec(c.target), vec(c.up), c.fovy, c.near, c.far};
}

void use_shaders(const std::string& folder, const std::vector<std::string>& defines) {
  vks::load_runtime_shaders(folder, defines);
}

// What the shadow maps of a frame depend on: the geometry, every object's
// transform, the lights (a headlight's follows the camera) and the shadow
// settings. A frame whose key is the frame before's keeps its maps.
uint64_t shadow_key(const Scene::Impl& scene, const vks::FrameSettings& fs) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  auto add = [&h](const void* data, size_t size) {
    for (size_t i = 0; i < size; ++i) h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;
  };
  add(&scene.geometry, sizeof scene.geometry);
  for (const vks::Mesh& m : scene.scene.meshes) add(&m.model, sizeof m.model);
  for (const Light& l : fs.lights) add(&l, sizeof l);
  const vks::ShadowSettings& s = fs.shadows;
  for (float v : {float(s.enabled), float(s.resolution), s.bias_constant, s.bias_slope, float(s.pcf)})
    add(&v, sizeof v);
  return h;
}

struct Renderer::Impl {
  std::mutex frame;  // one frame at a time: the Python module renders without the GIL
  // Null: the CPU reference. Shared with the images handed out, whose
  // buffers go back to the device's pool: the device outlives them.
  std::shared_ptr<vks::Gpu> gpu;
  std::unique_ptr<vks::GpuRenderer> renderer;
  int width, height;
  vks::Frame reuse;
  // The GPU path's shadow maps of the last frame, and what they depend on.
  bool shadow_maps_held = false;
  uint64_t shadow_key = 0;
};

Renderer::Renderer(int width, int height, int device) : Renderer(width, height, RendererOptions{device}) {}

Renderer::Renderer(int width, int height, const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1) throw std::invalid_argument("width, height: must be at least 1");
  impl_->width = width, impl_->height = height;
  if (!options.cpu) {
    impl_->gpu = std::make_shared<vks::Gpu>(
        vks::GpuOptions{options.device, options.validation, options.instance_extensions, options.swapchain});
    impl_->renderer = std::make_unique<vks::GpuRenderer>(*impl_->gpu);
  }
  const int limit = vks::device_limit(impl_->gpu.get());
  if (width > limit || height > limit)
    throw std::invalid_argument("width, height: " + std::to_string(width) + " x " + std::to_string(height) + ": " +
                                (impl_->gpu ? "the device" : "the CPU reference") + " allows at most " +
                                std::to_string(limit) + " per side (" + device_name() + ")");
}
Renderer::~Renderer() = default;

void Renderer::resize(int width, int height) {
  const int limit = vks::device_limit(impl_->gpu.get());
  if (width < 1 || height < 1 || width > limit || height > limit)
    throw std::invalid_argument("width, height: " + std::to_string(width) + " x " + std::to_string(height) +
                                ": from 1 to " + std::to_string(limit) + " per side");
  std::lock_guard<std::mutex> one_at_a_time(impl_->frame);
  impl_->width = width, impl_->height = height;
}

vks::Gpu* gpu_of(Renderer& r) { return r.impl_->gpu.get(); }
int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
std::string Renderer::device_name() const { return impl_->gpu ? impl_->gpu->device_name() : "cpu reference"; }
uint32_t Renderer::pipelines_created() const { return pipeline_stats().created; }
Renderer::PipelineStats Renderer::pipeline_stats() const {
  if (!impl_->gpu) return {};
  const vks::Gpu::PipelineStats s = impl_->gpu->pipeline_stats();
  return {s.created, s.from_cache, s.ms};
}
uint64_t Renderer::validation_messages() const { return impl_->gpu ? impl_->gpu->validation_messages() : 0; }

Images Renderer::render(const Scene& scene, const Camera& camera, unsigned aovs, const Settings& settings,
                        const Previous* previous) {
  if (aovs == 0 || aovs >= (kMotion << 1)) throw std::invalid_argument("aovs: none, or an unknown one, asked for");
  const vks::FrameOverrides o = overrides(settings, camera, impl_->width, impl_->height);
  std::lock_guard<std::mutex> one_at_a_time(impl_->frame);
  const vks::Scene& s = scene.impl().scene;
  const vks::Bounds& bounds = scene.impl().bounds;
  vks::FrameSettings fs = vks::frame_settings(o, s, bounds);
  if (!camera.from_scene) {
    fs.camera = frame_camera(camera, bounds, impl_->width, impl_->height);
    if (s.headlight) fs.lights = vks::headlight(fs.camera);
  }
  const uint64_t key = shadow_key(scene.impl(), fs);
  fs.keep_shadow_maps = impl_->gpu && impl_->shadow_maps_held && key == impl_->shadow_key;
  impl_->shadow_maps_held = false;  // until this frame's are kept
  vks::Frame f = vks::build_frame(s.meshes, fs, std::move(impl_->reuse));
  vks::check_textures(s, f, impl_->gpu.get());
  const bool normal_albedo = (aovs & (kNormal | kAlbedo)) != 0;
  constexpr unsigned kFromKeys = kDepth | kZ | kIds | kObject | kMotion;
  const unsigned wanted = aovs | ((aovs & kMotion) ? kIds : 0u);
  vks::FrameImages im;
  Images out;
  if (impl_->gpu) {
    // Only what the AOVs read is kept and read back: the tile path then writes
    // no z-buffer for a color-only frame, and no linear color unless asked.
    auto prepared = impl_->renderer->prepare(f, normal_albedo, (aovs & kLinear) != 0, (aovs & kFromKeys) != 0);
    std::vector<vks::StageTime> times = impl_->renderer->run(*prepared);
    impl_->shadow_maps_held = impl_->renderer->keep_shadow_maps(*prepared);
    impl_->shadow_key = key;
    // The image itself is handed over, not copied, where the device allows.
    std::shared_ptr<const uint32_t> image = (aovs & kColor) ? impl_->renderer->release_image(*prepared) : nullptr;
    // Unpacked where they lie, before `prepared` lets go of them.
    const vks::PixelViews in_place = impl_->renderer->in_place(*prepared);
    im = impl_->renderer->read(*prepared, (aovs & kColor) && !image, in_place);
    Pixels<uint32_t> color;
    if (image) {
      // The device outlives the buffer: it goes back to the device's pool.
      auto owner = std::make_shared<std::pair<std::shared_ptr<vks::Gpu>, std::shared_ptr<const uint32_t>>>(
          impl_->gpu, std::move(image));
      color = Pixels<uint32_t>(std::shared_ptr<const uint32_t>(owner, owner->second.get()),
                               size_t(impl_->width) * size_t(impl_->height));
    }
    if (aovs & kShadow) im.shadow_texels = impl_->renderer->read_shadow_maps(*prepared);
    im.times = std::move(times);
    out = images_of(im, f, s, fs.camera, wanted, std::move(color), vks::views_of(im, in_place));
  } else {
    im = vks::render_cpu(f, normal_albedo);
    out = images_of(im, f, s, fs.camera, wanted, {}, vks::views_of(im));
  }
  if (aovs & kMotion) {
    out.motion = motion_of(scene, fs.camera, previous, out.ids, impl_->width, impl_->height);
    if (!(aovs & kIds)) out.ids.clear();
  }
  impl_->reuse = std::move(f);
  return out;
}

}  // namespace vkscan
