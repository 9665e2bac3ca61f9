#include "app/render.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "reference/cpu_reference.h"
#include "app/aovs.h"
#include "util/image_io.h"
#include "kernels/shader_compiler.h"
#include "vk/gpu.h"
#include "vk/spirv.h"

namespace vks {
namespace {

constexpr int kCpuMaxDimension = 16384;  // the CPU reference's limit per side

// The job's times besides the frame's stages: loading the scene, creating
// the Vulkan device, the compute pipelines (and how many), the whole run.
struct JobTimes {
  double load_ms = 0, device_ms = 0, wall_ms = 0;
  Gpu::PipelineStats pipelines;
};

void print_stats(const RenderOptions& o, const std::string& device, const FrameSettings& fs, const FrameStats& st,
                 const FrameImages& im, const JobTimes& job) {
  if (o.json) {
    nlohmann::ordered_json j;
    j["scene"] = o.scene;
    j["width"] = fs.width;
    j["height"] = fs.height;
    j["backend"] = o.backend == Backend::gpu ? "gpu" : "cpu";
    j["device"] = device;
    j["triangles_in"] = st.triangles_in;
    j["culled_box"] = st.culled_box;
    j["culled_backface"] = st.culled_backface;
    j["culled_outside"] = st.culled_outside;
    j["clipped"] = st.clipped;
    j["pieces"] = st.pieces;
    j["rasterized"] = st.rasterized;
    j["raster_jobs"] = st.jobs;
    j["tiles"] = st.tiles;
    j["tiles_shaded"] = st.tiles_shaded;
    j["tile_entries"] = st.tile_entries;
    j["tiles_preloaded"] = st.tiles_preloaded;
    j["edges"] = st.edges;
    j["line_segments"] = st.line_segments;
    j["pixels_covered"] = im.covered;
    j["pipelines"] = job.pipelines.created;
    j["pipelines_from_cache"] = job.pipelines.from_cache;
    j["ms"]["load"] = job.load_ms;
    j["ms"]["device"] = job.device_ms;
    j["ms"]["pipelines"] = job.pipelines.ms;
    j["ms"]["wall"] = job.wall_ms;
    for (auto& t : st.host) j["ms"][t.name] = t.ms;
    for (auto& t : im.times) j["ms"][t.name] = t.ms;
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("device            %s\n", device.c_str());
  std::printf("triangles in      %llu\n", (unsigned long long)st.triangles_in);
  std::printf("culled by box     %llu\n", (unsigned long long)st.culled_box);
  std::printf("culled back faces %llu\n", (unsigned long long)st.culled_backface);
  std::printf("culled outside    %llu\n", (unsigned long long)st.culled_outside);
  std::printf("clipped           %llu (into %llu pieces)\n", (unsigned long long)st.clipped,
              (unsigned long long)st.pieces);
  std::printf("rasterized        %llu (%llu jobs)\n", (unsigned long long)st.rasterized, (unsigned long long)st.jobs);
  if (st.tiles != 0)
    std::printf("tile path         %llu of %llu tiles shaded (%llu triangles listed, %llu tiles list at most %u)\n",
                (unsigned long long)st.tiles_shaded, (unsigned long long)st.tiles, (unsigned long long)st.tile_entries,
                (unsigned long long)st.tiles_preloaded, TILE_PRELOAD_MAX);
  if (fs.wireframe != Wireframe::off)
    std::printf("edges drawn       %llu (%llu segments after clipping)\n", (unsigned long long)st.edges,
                (unsigned long long)st.line_segments);
  std::printf("pixels covered    %llu\n", (unsigned long long)im.covered);
  std::printf("time load         %.3f ms\n", job.load_ms);
  std::printf("time device       %.3f ms\n", job.device_ms);
  std::printf("time pipelines    %.3f ms (%u created, %u of them specialized by an earlier run)\n", job.pipelines.ms,
              job.pipelines.created, job.pipelines.from_cache);
  for (auto& t : st.host) std::printf("time %-12s %.3f ms (host)\n", t.name.c_str(), t.ms);
  for (auto& t : im.times)
    std::printf("time %-12s %.3f ms (%s)\n", t.name.c_str(), t.ms, o.backend == Backend::gpu ? "gpu" : "cpu");
  std::printf("time wall         %.3f ms (the whole render, files written)\n", job.wall_ms);
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

// Fails before any work if a file could not be written, so that no output
// exists at all rather than some of them.
void check_output(const std::string& what, const std::string& path, std::initializer_list<const char*> allowed) {
  bool ok = false;
  for (const char* ext : allowed) ok |= file_extension(path) == ext;
  if (!ok) {
    std::string list;
    for (const char* ext : allowed) list += std::string(list.empty() ? "" : ", ") + ext;
    throw std::invalid_argument(what + " " + path + ": the file type must be one of " + list);
  }
  auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw std::invalid_argument(what + " " + path + ": folder " + dir.string() + " does not exist");
}

Camera resolve_camera(const CameraSpec& scene, const CameraSpec& flags, const Bounds& bounds, double aspect) {
  CameraSpec o = scene;  // the command line's parts override the scene's
  auto take = [](auto& to, const auto& from) {
    if (from) to = from;
  };
  take(o.eye, flags.eye), take(o.target, flags.target), take(o.up, flags.up);
  take(o.projection, flags.projection), take(o.fovy, flags.fovy), take(o.window, flags.window);
  take(o.near, flags.near), take(o.far, flags.far);
  if (o.fovy && !(*o.fovy > 0.0f && *o.fovy < 180.0f))
    throw std::invalid_argument("--fovy " + std::to_string(*o.fovy) + ": must lie in (0, 180)");
  Camera c = frame_bounds(bounds, aspect, o.fovy.value_or(45.0f));
  if (o.eye) c.eye = *o.eye;
  if (o.target) c.target = *o.target;
  if (o.up) c.up = *o.up;
  if (o.projection) c.projection = *o.projection;
  if (c.projection == Projection::parallel) {
    // The default window shows the whole box at the image's aspect.
    float r = glm::length(bounds.hi - bounds.lo) * 0.55f;
    c.window = o.window.value_or(aspect >= 1 ? glm::vec2(2 * r * aspect, 2 * r) : glm::vec2(2 * r, 2 * r / aspect));
  }
  if ((o.eye || o.target) && !(o.near && o.far)) {
    // Fit near and far to the box as seen from the actual eye.
    glm::vec3 center = (bounds.lo + bounds.hi) * 0.5f;
    float r = glm::length(bounds.hi - bounds.lo) * 0.5f;
    glm::vec3 dir = c.target - c.eye;
    float d = glm::length(dir) > 0 ? glm::dot(center - c.eye, glm::normalize(dir)) : 0.0f;
    c.far = std::max(d + r * 1.1f, r * 1e-2f);
    c.near = std::max(d - r * 1.1f, c.far * 1e-4f);
  }
  if (o.near) c.near = *o.near;
  if (o.far) c.far = *o.far;
  validate(c);
  return c;
}

void check_size(const FrameSettings& s, int limit) {
  if (s.width > limit || s.height > limit)
    throw std::invalid_argument("--width/--height " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                                ": the device allows at most " + std::to_string(limit) + " per side");
}

// Textures as the device would take them: no side beyond its maxImageDimension2D
// (like an image), and every texel within one storage buffer binding.
static void check_textures(const Scene& scene, const Frame& f, const Gpu* gpu) {
  const TextureSet& t = *scene.textures;
  const int limit = device_limit(gpu);
  for (size_t i = 0; i < t.infos.size(); ++i)
    if (int(t.infos[i].width) > limit || int(t.infos[i].height) > limit)
      throw std::runtime_error(t.names[i] + ": the texture is " + std::to_string(t.infos[i].width) + " x " +
                               std::to_string(t.infos[i].height) + " texels; the device allows at most " +
                               std::to_string(limit) + " per side");
  const uint64_t bytes = f.texels ? f.texels->size() * sizeof(uint32_t) : 0;
  if (gpu && bytes > gpu->max_storage_buffer_range())
    throw std::runtime_error(scene.path + ": the textures need " + std::to_string(bytes >> 20) +
                             " MiB, more than the device's largest storage buffer (" +
                             std::to_string(gpu->max_storage_buffer_range() >> 20) + " MiB)");
}

int device_limit(const Gpu* gpu) { return gpu ? int(gpu->max_image_dimension()) : kCpuMaxDimension; }

// --camera NAME or INDEX among the cameras the scene's file brings.
static CameraSpec named_camera(const Scene& scene, const std::string& name) {
  for (const NamedCamera& c : scene.cameras)
    if (c.name == name) return c.spec;
  if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos && name.size() < 9 &&
      std::stoul(name) < scene.cameras.size())
    return scene.cameras[std::stoul(name)].spec;
  std::string list;
  for (size_t i = 0; i < scene.cameras.size(); ++i)
    list +=
        (i ? ", " : "") + std::to_string(i) + (scene.cameras[i].name.empty() ? "" : " '" + scene.cameras[i].name + "'");
  throw std::invalid_argument(
      "--camera " + name + ": " +
      (list.empty() ? "the scene brings no cameras" : "not one of the scene's cameras (" + list + ")"));
}

FrameSettings frame_settings(const RenderOptions& o, const Scene& scene) {
  return frame_settings(o, scene, world_bounds(scene.meshes));
}

FrameSettings frame_settings(const RenderOptions& o, const Scene& scene, const Bounds& bounds) {
  if ((o.width && *o.width <= 0) || (o.height && *o.height <= 0))
    throw std::invalid_argument("--width/--height must be positive (got " + std::to_string(o.width.value_or(1)) +
                                " x " + std::to_string(o.height.value_or(1)) + ")");
  FrameSettings settings;
  settings.width = o.width.value_or(scene.width);
  settings.height = o.height.value_or(scene.height);
  settings.cull = o.cull.value_or(scene.cull);
  settings.background = scene.background;
  settings.shading = o.shading.value_or(scene.shading);
  settings.force_shading = o.shading.has_value();
  settings.exposure = std::exp2(o.exposure.value_or(scene.exposure));
  settings.tonemap = o.tonemap.value_or(scene.tonemap);
  settings.wireframe = o.wireframe.value_or(scene.wireframe);
  settings.shadows = scene.shadows;
  if (o.shadows) settings.shadows.enabled = *o.shadows;
  settings.line_color = o.line_color.value_or(scene.line_color);
  settings.line_width = o.line_width.value_or(scene.line_width);
  settings.camera = resolve_camera(o.camera_name.empty() ? scene.camera : named_camera(scene, o.camera_name), o.camera,
                                   bounds, double(settings.width) / double(settings.height));
  settings.materials.clear();
  for (auto& d : scene.materials) settings.materials.push_back(d.m);
  settings.lights = scene.headlight ? headlight(settings.camera) : scene.lights;
  settings.textures = scene.textures;
  settings.max_anisotropy = o.max_anisotropy.value_or(scene.max_anisotropy);
  return settings;
}

// Writes every embedded module, and its disassembly where spirv-dis is installed.
void dump_spirv(const std::string& folder) {
  if (!std::filesystem::is_directory(folder)) throw std::invalid_argument("--dump-spirv " + folder + ": not a folder");
  const bool dis = std::system("command -v spirv-dis > /dev/null 2>&1") == 0;
  for (auto& [name, words] : spirv::all()) {
    const std::string path = (std::filesystem::path(folder) / name).string();
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(words.data()), std::streamsize(words.size_bytes()));
    if (dis && std::system(("spirv-dis '" + path + "' -o '" + path + "asm'").c_str()) != 0)
      std::fprintf(stderr, "vkscan: warning: spirv-dis failed on %s\n", path.c_str());
  }
}

void use_runtime_shaders(const RenderOptions& o) {
  if (o.shaders.empty()) {
    if (!o.defines.empty()) throw std::invalid_argument("-D " + o.defines[0] + ": defines need --shaders DIR");
    return;
  }
  for (const std::string& d : o.defines)
    if (d.empty() || d[0] == '=' || d.find_first_of(" \t\n") != std::string::npos)
      throw std::invalid_argument("-D " + d + ": expected NAME or NAME=VALUE");
  if (o.backend == Backend::cpu)
    std::fprintf(stderr, "vkscan: warning: --shaders changes the GPU kernels; --backend cpu runs the reference\n");
  load_runtime_shaders(o.shaders, o.defines);
}

int run_render(const RenderOptions& o) {
  check_output("-o", o.output, {".png", ".exr"});
  if (!o.dump_spirv.empty()) dump_spirv(o.dump_spirv);
  for (auto& [name, path] : o.aovs) {
    check_aov_name(name, path);
    check_output("--aov " + name + "=", path, {".pfm", ".png", ".exr"});
  }

  const auto start = std::chrono::steady_clock::now();
  JobTimes job;
  Scene scene = load_scene(o.scene);
  for (const std::string& w : material_warnings(scene.materials))
    std::fprintf(stderr, "vkscan: warning: %s: %s\n", o.scene.c_str(), w.c_str());
  job.load_ms = ms_since(start);
  FrameSettings settings = frame_settings(o, scene);

  std::unique_ptr<Gpu> gpu;
  use_runtime_shaders(o);
  const auto device_start = std::chrono::steady_clock::now();
  if (o.backend == Backend::gpu) gpu = std::make_unique<Gpu>(GpuOptions{o.device, o.validation});
  job.device_ms = ms_since(device_start);
  check_size(settings, device_limit(gpu.get()));

  Frame frame = build_frame(scene.meshes, settings);
  check_textures(scene, frame, gpu.get());
  bool aovs = false, shadow_maps = false;
  for (auto& [name, path] : o.aovs) {
    aovs |= name == "normal" || name == "albedo";
    if (name.rfind("shadow", 0) == 0) shadow_light(name, path, frame), shadow_maps = true;
  }
  FrameImages images = gpu ? GpuRenderer(*gpu).render(frame, aovs, shadow_maps) : render_cpu(frame, aovs);

  write_image(o.output, images, frame.exposure);
  for (auto& [name, path] : o.aovs) write_aov(name, path, frame, images, scene.meshes);
  if (gpu) job.pipelines = gpu->pipeline_stats();
  job.wall_ms = ms_since(start);
  if (o.stats) print_stats(o, gpu ? gpu->device_name() : "cpu reference", settings, frame.stats, images, job);
  if (gpu && gpu->validation_messages() > 0) {
    std::fprintf(stderr, "vkscan: error: %llu validation message(s)\n", (unsigned long long)gpu->validation_messages());
    return 3;
  }
  return 0;
}

}  // namespace vks
