#include "app/render.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/aovs.h"
#include "app/frame_writer.h"
#include "app/sequence.h"
#include "scene/names.h"
#include "util/clock.h"
#include "util/image_io.h"
#include "vk/spirv.h"

namespace vks {
namespace {

// The job's times besides the frame's stages: loading the scene, creating
// the Vulkan device, the compute pipelines (and how many), the whole run.
struct JobTimes {
  double load_ms = 0, device_ms = 0, wall_ms = 0;
  vkscan::Renderer::PipelineStats pipelines;
};

void print_json(const RenderOptions& o, const std::string& device, const vkscan::Images& im, const JobTimes& job) {
  const vkscan::FrameReport& r = im.report;
  nlohmann::ordered_json j;
  j["scene"] = o.scene;
  j["width"] = im.width;
  j["height"] = im.height;
  j["backend"] = o.backend == Backend::gpu ? "gpu" : "cpu";
  j["device"] = device;
  j["triangles_in"] = r.triangles_in;
  j["culled_box"] = r.culled_box;
  j["culled_backface"] = r.culled_backface;
  j["culled_outside"] = r.culled_outside;
  j["clipped"] = r.clipped;
  j["pieces"] = r.pieces;
  j["rasterized"] = r.rasterized;
  j["raster_jobs"] = r.raster_jobs;
  j["tiles"] = r.tiles;
  j["tiles_shaded"] = r.tiles_shaded;
  j["tile_entries"] = r.tile_entries;
  j["tiles_preloaded"] = r.tiles_preloaded;
  j["edges"] = r.edges;
  j["line_segments"] = r.line_segments;
  j["points_in"] = r.points_in;
  j["points_drawn"] = r.points_drawn;
  j["pixels_covered"] = r.pixels_covered;
  j["shadow_maps"] = r.shadow_maps;
  j["shadow_maps_kept"] = r.shadow_maps_kept;
  j["pipelines"] = job.pipelines.created;
  j["pipelines_from_cache"] = job.pipelines.from_cache;
  j["ms"]["load"] = job.load_ms;
  j["ms"]["device"] = job.device_ms;
  j["ms"]["pipelines"] = job.pipelines.ms;
  j["ms"]["wall"] = job.wall_ms;
  for (auto& [name, ms] : r.host_ms) j["ms"][name] = ms;
  for (auto& [name, ms] : r.device_ms) j["ms"][name] = ms;
  std::printf("%s\n", j.dump().c_str());
}

void print_stats(const RenderOptions& o, const std::string& device, const vkscan::Images& im, const JobTimes& job) {
  if (o.json) return print_json(o, device, im, job);
  const vkscan::FrameReport& r = im.report;
  auto count = [](uint64_t n) { return (unsigned long long)n; };
  std::printf("device            %s\n", device.c_str());
  std::printf("triangles in      %llu\n", count(r.triangles_in));
  std::printf("culled by box     %llu\n", count(r.culled_box));
  std::printf("culled back faces %llu\n", count(r.culled_backface));
  std::printf("culled outside    %llu\n", count(r.culled_outside));
  std::printf("clipped           %llu (into %llu pieces)\n", count(r.clipped), count(r.pieces));
  std::printf("rasterized        %llu (%llu jobs)\n", count(r.rasterized), count(r.raster_jobs));
  if (r.tiles != 0)
    std::printf("tile path         %llu of %llu tiles shaded (%llu triangles listed, %llu tiles list at most %u)\n",
                count(r.tiles_shaded), count(r.tiles), count(r.tile_entries), count(r.tiles_preloaded),
                TILE_PRELOAD_MAX);
  if (r.lines)
    std::printf("edges drawn       %llu (%llu segments after clipping)\n", count(r.edges), count(r.line_segments));
  if (r.points_in != 0)
    std::printf("points            %llu (%llu inside the view)\n", count(r.points_in), count(r.points_drawn));
  std::printf("pixels covered    %llu\n", count(r.pixels_covered));
  if (r.shadow_maps != 0)
    std::printf("shadow maps       %llu (%s)\n", count(r.shadow_maps),
                r.shadow_maps_kept ? "kept from the frame before" : "rendered");
  std::printf("time load         %.3f ms\n", job.load_ms);
  std::printf("time device       %.3f ms\n", job.device_ms);
  std::printf("time pipelines    %.3f ms (%u created, %u of them specialized by an earlier run)\n", job.pipelines.ms,
              job.pipelines.created, job.pipelines.from_cache);
  for (auto& [name, ms] : r.host_ms) std::printf("time %-12s %.3f ms (host)\n", name.c_str(), ms);
  for (auto& [name, ms] : r.device_ms)
    std::printf("time %-12s %.3f ms (%s)\n", name.c_str(), ms, o.backend == Backend::gpu ? "gpu" : "cpu");
  std::printf("time wall         %.3f ms (the whole render, files written)\n", job.wall_ms);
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
  vkscan::use_shaders(o.shaders, o.defines);
}

// The command line's frame flags as the API's settings (names as the scene
// format spells them) and camera (the scene's, part by part replaced).
vkscan::Settings settings_of(const RenderOptions& o) {
  vkscan::Settings s;
  auto named = [](const auto& value, const auto& table) {
    return value ? std::optional<std::string>(name_of(table, *value)) : std::nullopt;
  };
  s.shading = named(o.shading, kShadingNames);
  s.cull = named(o.cull, kCullNames);
  s.wireframe = named(o.wireframe, kWireframeNames);
  s.tonemap = named(o.tonemap, kTonemapNames);
  s.texture_filter = named(o.max_anisotropy, kTextureFilterNames);
  if (o.exposure) s.exposure = *o.exposure;
  s.shadows = o.shadows;
  if (o.line_color) s.line_color = vkscan::Vec3{o.line_color->x, o.line_color->y, o.line_color->z};
  s.line_width = o.line_width;
  s.point_size = o.point_size;
  s.point_shape = named(o.point_shape, kPointShapeNames);
  return s;
}

vkscan::Camera camera_of(const RenderOptions& o) {
  auto vec = [](const std::optional<glm::vec3>& v) {
    return v ? std::optional<vkscan::Vec3>(vkscan::Vec3{v->x, v->y, v->z}) : std::nullopt;
  };
  auto num = [](const std::optional<float>& v) { return v ? std::optional<double>(*v) : std::nullopt; };
  const CameraSpec& c = o.camera;
  vkscan::Camera::Parts p;
  p.eye = vec(c.eye), p.target = vec(c.target), p.up = vec(c.up);
  p.fovy = num(c.fovy), p.near = num(c.near), p.far = num(c.far);
  if (c.projection) p.parallel = *c.projection == Projection::parallel;
  if (c.window) p.window = std::array<double, 2>{c.window->x, c.window->y};
  return vkscan::Camera::scene_default(o.camera_name, p);
}

// The renderer at the image's size; its size errors name the flags.
std::unique_ptr<vkscan::Renderer> make_renderer(const RenderOptions& o, int width, int height) {
  try {
    return std::make_unique<vkscan::Renderer>(
        width, height, vkscan::RendererOptions{o.device, o.backend == Backend::cpu, o.validation});
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what(), api = "width, height: ";
    if (what.rfind(api, 0) != 0) throw;
    throw std::invalid_argument("--width/--height " + what.substr(api.size()));
  }
}

// What makes the job's frames: a turntable, an animation, or neither (one
// frame); all of them, and the part --frames asks for.
struct Frames {
  int animation = -1;  // the scene's animation played, or -1
  double fps = 0;      // --fps, or 0: the animation's own
  std::array<int, 2> all{0, 1}, range{0, 1};
  // More than one frame written: their names need the frame's number (one
  // frame picked with --frames may be named plainly).
  bool sequence() const { return range[1] - range[0] > 1; }
};

// A scene file's animation plays unless --animation none; a glTF file's
// when --animation names it.
int animation_of(const RenderOptions& o, const vkscan::Scene& scene) {
  if (o.animation == "none") return -1;
  if (!o.animation.empty()) return scene.find_animation(o.animation, "--animation");
  return file_extension(o.scene) == ".json" && !scene.animations().empty() ? 0 : -1;
}

Frames frames_of(const RenderOptions& o, const vkscan::Scene& scene) {
  Frames f;
  f.animation = animation_of(o, scene);
  if (f.animation >= 0 && o.turntable)
    throw std::invalid_argument(
        "--turntable: the scene plays an animation, and a turntable turns a still scene "
        "(--animation none stops it)");
  if (o.fps && f.animation < 0)
    throw std::invalid_argument(
        "--fps: no animation plays (" +
        std::string(scene.animations().empty() ? "the scene has none" : "a glTF file's plays with --animation") + ")");
  if (f.animation >= 0) {
    f.fps = o.fps.value_or(0);
    f.all = scene.frame_range(f.animation, f.fps);
  } else if (o.turntable) {
    f.all = {0, o.turntable};
  }
  f.range = o.frames.value_or(f.all);
  if (f.range[0] < f.all[0] || f.range[1] > f.all[1]) {
    const std::string asked = "--frames " + std::to_string(f.range[0]) + ":" + std::to_string(f.range[1]);
    const std::string have = std::to_string(f.all[0]) + " to " + std::to_string(f.all[1] - 1);
    if (f.animation >= 0) throw std::invalid_argument(asked + ": outside the animation, whose frames are " + have);
    throw std::invalid_argument(asked + (o.turntable ? ": the turntable has frames " + have
                                                     : ": a single frame (0:1); a sequence needs --turntable N "
                                                       "or an animation"));
  }
  return f;
}

// Every output's name checked before any work: its type and folder (as
// frame `first` names it), and in a sequence its frame number.
unsigned check_outputs(const RenderOptions& o, bool sequence, int first) {
  auto check = [&](const std::string& flag, const std::string& pattern, std::initializer_list<const char*> types) {
    if (sequence && !names_frames(flag, pattern))
      throw std::invalid_argument(flag + " " + pattern +
                                  ": a sequence needs {frame} in the name (e.g. out_{frame:04}.png)");
    check_output(flag, frame_name(flag, pattern, first), types);
  };
  if (o.output == "-") {
    if (o.stats) throw std::invalid_argument("--stats: -o - writes the images to standard output");
  } else {
    check("-o", o.output, {".png", ".exr"});
  }
  unsigned aovs = vkscan::kColor | (file_extension(o.output) == ".exr" ? vkscan::kLinear : 0u);
  for (auto& [name, path] : o.aovs) {
    check_aov_name(name, path);
    if (name == "motion")  // numbers, not a picture
      check("--aov " + name + "=", path, {".pfm", ".exr"});
    else
      check("--aov " + name + "=", path, {".pfm", ".png", ".exr"});
    aovs |= aov_bit(name);
  }
  return aovs;
}

// Frame k's camera: the flags' (or the scene's), with a turntable's eye
// turned about the start camera's up axis through its target. An
// animation's frame poses the scene first, its camera tracks included.
vkscan::Camera frame_camera(const RenderOptions& o, const Frames& f, vkscan::Scene& scene, const vkscan::LookAt& start,
                            int k) {
  vkscan::Camera c = camera_of(o);
  if (f.animation >= 0) scene.pose(f.animation, scene.frame_time(f.animation, k, f.fps));
  if (o.turntable == 0) return c;
  vkscan::Camera::Parts p = c.parts;
  p.eye = turntable_eye(start.eye, start.target, start.up, k, o.turntable);
  p.target = start.target, p.up = start.up;
  return vkscan::Camera::scene_default(o.camera_name, p);
}

// The motion AOV's frame before k: frame k - 1 (the first frame's is
// itself), with every part of its camera explicit (an animation's camera
// moves) and each object's transform then.
vkscan::Previous previous_frame(const RenderOptions& o, const Frames& f, vkscan::Scene& scene,
                                const vkscan::LookAt& start, int k, int width, int height) {
  const int before = std::max(f.all[0], k - 1);
  vkscan::Previous previous{frame_camera(o, f, scene, start, before), {}};
  if (f.animation < 0) return previous;
  const vkscan::LookAt then = vkscan::resolve_camera(scene, previous.camera, width, height);
  vkscan::Camera::Parts p = previous.camera.parts;
  p.eye = then.eye, p.target = then.target, p.up = then.up, p.fovy = then.fovy;
  previous.camera = vkscan::Camera::scene_default(o.camera_name, p);
  for (int i = 0; i < scene.object_count(); ++i) previous.transforms.push_back(scene.transform(i));
  return previous;
}

// Writes frame k's files; returns its PNG for standard output with -o -.
std::vector<unsigned char> write_frame(const RenderOptions& o, const vkscan::Images& images, int k) {
  for (auto& [name, path] : o.aovs)  // every name checked before any file is written
    if (name.rfind("shadow", 0) == 0) shadow_light(name, path, images.shadow_maps);
  std::vector<unsigned char> stream;
  if (o.output == "-")
    stream = encode_png(images.width, images.height, images.color.data());
  else
    write_image(frame_name("-o", o.output, k), images);
  for (auto& [name, path] : o.aovs) write_aov(name, frame_name("--aov " + name + "=", path, k), images);
  return stream;
}

int run_render(const RenderOptions& o) {
  if (!o.dump_spirv.empty()) dump_spirv(o.dump_spirv);
  const auto start = Clock::now();
  JobTimes job;
  vkscan::Scene scene = vkscan::Scene::load(o.scene);
  job.load_ms = ms_since(start);
  const Frames frames = frames_of(o, scene);
  const unsigned aovs = check_outputs(o, frames.sequence(), frames.range[0]);
  for (const std::string& w : scene.warnings())
    std::fprintf(stderr, "vkscan: warning: %s: %s\n", o.scene.c_str(), w.c_str());
  check_size_flags(o);
  use_runtime_shaders(o);
  const auto device_start = Clock::now();
  const int width = o.width.value_or(scene.image_size()[0]), height = o.height.value_or(scene.image_size()[1]);
  const std::unique_ptr<vkscan::Renderer> renderer = make_renderer(o, width, height);
  job.device_ms = ms_since(device_start);

  // A turntable turns the start camera as a frame resolves it.
  const vkscan::LookAt first =
      o.turntable ? vkscan::resolve_camera(scene, camera_of(o), width, height) : vkscan::LookAt{};
  const vkscan::Settings settings = settings_of(o);
  const int count = frames.range[1] - frames.range[0];
  const bool progress = count > 1 && ::isatty(2);
  // Frame k's files are encoded and written while frame k + 1 renders.
  FrameWriter writer(std::max(2u, std::thread::hardware_concurrency()));
  for (int k = frames.range[0]; k < frames.range[1]; ++k) {
    const vkscan::Previous previous = (aovs & vkscan::kMotion)
                                          ? previous_frame(o, frames, scene, first, k, width, height)
                                          : vkscan::Previous{camera_of(o), {}};
    const vkscan::Camera camera = frame_camera(o, frames, scene, first, k);
    auto images = std::make_shared<const vkscan::Images>(renderer->render(scene, camera, aovs, settings, &previous));
    writer.add([&o, images, k] { return write_frame(o, *images, k); });
    if (o.stats) {  // the wall time with the frame's files written
      writer.finish();
      job.pipelines = renderer->pipeline_stats();
      job.wall_ms = ms_since(start);
      print_stats(o, renderer->device_name(), *images, job);
    }
    if (progress) std::fprintf(stderr, "\rvkscan: frame %d (%d of %d)", k, k - frames.range[0] + 1, count);
  }
  writer.finish();
  if (progress) std::fprintf(stderr, "\n");
  if (renderer->validation_messages() > 0) {
    std::fprintf(stderr, "vkscan: error: %llu validation message(s)\n",
                 (unsigned long long)renderer->validation_messages());
    return 3;
  }
  return 0;
}

}  // namespace vks
