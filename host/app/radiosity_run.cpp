// `vkscan radiosity`: mesh the scene into patches, solve, and render the
// solution with Gouraud interpolation of vertex radiosities from the camera.
#include "app/radiosity_run.h"

#include <algorithm>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "app/radiosity_gltf.h"
#include "app/radiosity_view.h"
#include "app/view.h"
#include "reference/cpu_reference.h"
#include "util/image_io.h"
#include "radiosity/radiosity.h"
#include "util/clock.h"
#include "vk/gpu.h"

namespace vks {
namespace {

// The displayed radiosity as a mesh with vertex colors (unlit, interpolated).
Mesh display_mesh(const PatchScene& p, const std::vector<glm::dvec3>& B) {
  Mesh m;
  m.name = "radiosity";
  for (auto& v : p.vertices) m.positions.push_back(glm::vec3(v));
  for (auto& c : vertex_radiosity(p, B)) m.colors.push_back(glm::vec3(c));
  m.triangles = p.triangles;
  return m;
}

std::vector<glm::dvec3> displayed(const PatchScene& p, const ShootingState& s, bool ambient) {
  std::vector<glm::dvec3> B = s.B;
  if (!ambient) return B;
  glm::dvec3 a = ambient_term(p, s.dB);
  for (size_t i = 0; i < B.size(); ++i) B[i] += p.patches[i].reflectance * a;
  return B;
}

void render_to(const std::string& path, const Mesh& mesh, const RadiosityOptions& o, GpuRenderer* gpu) {
  FrameImages im = gpu ? gpu->render(build_frame({mesh}, o.frame)) : render_cpu(build_frame({mesh}, o.frame));
  write_png(path, im.width, im.height, im.rgba8);
}

void write_patches_csv(const std::string& path, const PatchScene& p, const std::vector<glm::dvec3>& B) {
  std::string temp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temp);
    out << "id,object,area,cx,cy,cz,nx,ny,nz,E_r,E_g,E_b,rho_r,rho_g,rho_b,B_r,B_g,B_b\n";
    out.precision(9);
    for (size_t i = 0; i < p.patches.size(); ++i) {
      const Patch& q = p.patches[i];
      out << i << ',' << q.object << ',' << q.area << ',' << q.centroid.x << ',' << q.centroid.y << ',' << q.centroid.z
          << ',' << q.normal.x << ',' << q.normal.y << ',' << q.normal.z << ',' << q.emission.r << ',' << q.emission.g
          << ',' << q.emission.b << ',' << q.reflectance.r << ',' << q.reflectance.g << ',' << q.reflectance.b << ','
          << B[i].r << ',' << B[i].g << ',' << B[i].b << '\n';
    }
    if (!out.flush()) throw std::runtime_error(path + ": cannot write file");
  }
  std::filesystem::rename(temp, path);
}

// The solution as a vkscan scene: the display mesh with its vertex radiosities
// and the camera, so that `vkscan render FILE.json` shows it from any viewpoint.
void save_solution(const std::string& path, const Mesh& m, const RadiosityOptions& o) {
  nlohmann::json j;
  const Camera& c = o.frame.camera;
  j["camera"] = {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
                 {"target", {c.target.x, c.target.y, c.target.z}},
                 {"up", {c.up.x, c.up.y, c.up.z}},
                 {"fovy", c.fovy},
                 {"near", c.near},
                 {"far", c.far}};
  j["image"] = {{"width", o.frame.width},
                {"height", o.frame.height},
                {"background", {o.frame.background.r, o.frame.background.g, o.frame.background.b}}};
  std::vector<float> pos, col;
  std::vector<unsigned> tri;
  for (auto& p : m.positions) pos.insert(pos.end(), {p.x, p.y, p.z});
  for (auto& p : m.colors) col.insert(col.end(), {p.x, p.y, p.z});
  for (auto& t : m.triangles) tri.insert(tri.end(), {t.x, t.y, t.z});
  j["objects"] = {{{"radiosity_mesh", {{"positions", pos}, {"colors", col}, {"triangles", tri}}}}};
  std::string temp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temp);
    out << j.dump() << "\n";
    if (!out.flush()) throw std::runtime_error(path + ": cannot write file");
  }
  std::filesystem::rename(temp, path);
}

// What a shot hands out, by --form-factors.
ShotRow shooting_rows(const RadiosityOptions& o, const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w,
                      GpuRenderer* gpu, RadiosityTimes* times) {
  if (o.form_factors == "hemicube") return reciprocal_shots(p, hemicube_rows(p, h, w, gpu, o.hemicube_points, times));
  return closed_form_shots(p, h, w, gpu, o.hemicube_points, times);
}

// One line of where the time went, per row of form factors (a shot's or a
// matrix row's). Read by bench/radiosity.py.
void print_times(const RadiosityTimes& t, uint64_t rows) {
  const double per = 1.0 / double(std::max<uint64_t>(rows, 1));
  const HemicubeTimes& h = t.hemicube;
  std::fprintf(stderr,
               "vkscan: per row: hemicube setup %.3f ms, GPU call %.3f ms (raster %.3f, sum %.3f), closed form "
               "%.3f ms, select %.3f ms, update %.3f ms\n",
               h.setup_ms * per, h.gpu_call_ms * per, h.raster_ms * per, h.sum_ms * per, t.closed_form_ms * per,
               t.select_ms * per, t.update_ms * per);
}

}  // namespace

static volatile std::sig_atomic_t interrupted = 0;
static void on_interrupt(int) { interrupted = 1; }

namespace {

// What both solvers take.
struct SolveInputs {
  const RadiosityOptions& o;
  const PatchScene& patches;
  const HemicubeScene& hs;
  const HemicubeWeights& w;
  GpuRenderer* gpu;
  RadiosityTimes* timed;  // null without --stage-times
  bool tty;
};

std::vector<glm::dvec3> solve_by_gauss_seidel(const SolveInputs& in) {
  const RadiosityOptions& o = in.o;
  const PatchScene& patches = in.patches;
  const bool tty = in.tty;
  RadiosityTimes* timed = in.timed;
  std::vector<glm::dvec3> B;
  auto progress = [&](size_t done) {
    if (tty) std::fprintf(stderr, "\rform factors %zu / %zu", done, patches.patches.size());
  };
  // The textbook's gathering rows, or the closed-form shots gathered.
  std::vector<double> F =
      o.form_factors == "hemicube"
          ? form_factor_matrix(patches, hemicube_rows(patches, in.hs, in.w, in.gpu, o.hemicube_points, timed), progress)
          : gathering_matrix(patches, shooting_rows(o, patches, in.hs, in.w, in.gpu, timed), progress);
  if (tty) std::fprintf(stderr, "\n");
  if (timed) print_times(*timed, patches.patches.size());
  const auto solve = Clock::now();
  int sweeps = solve_gauss_seidel(patches, F, o.tolerance, B);
  std::fprintf(stderr, "vkscan: gauss-seidel: %zu patches, %d sweeps in %.2f s\n", patches.patches.size(), sweeps,
               std::chrono::duration<double>(Clock::now() - solve).count());
  return B;
}

// Progressive refinement with its progress (bar or lines, the window,
// --progress images); false when interrupted: nothing is to be written.
bool solve_by_shooting(const SolveInputs& in, ProgressWindow* window, std::vector<glm::dvec3>& B) {
  const RadiosityOptions& o = in.o;
  const PatchScene& patches = in.patches;
  const bool tty = in.tty;
  RadiosityTimes* timed = in.timed;
  ShootingOptions so;
  so.times = timed;
  so.tolerance = o.tolerance;
  so.max_shots = o.max_shots;
  auto start = Clock::now();
  so.on_shot = [&](const ShootingState& s, uint32_t, const std::vector<double>&) {
    const double secs = std::chrono::duration<double>(Clock::now() - start).count();
    const double frac = s.unshot / s.emitted;
    if (tty) {
      int bar = int(30 * std::min(1.0, std::log(frac) / std::log(o.tolerance)));
      std::fprintf(stderr, "\r[%-30s] %llu shots, unshot %.3f%%, %.0f shots/s", std::string(bar, '=').c_str(),
                   (unsigned long long)s.shots, 100 * frac, s.shots / std::max(secs, 1e-9));
    } else if (s.shots % 500 == 0) {
      std::fprintf(stderr, "vkscan: %llu shots, unshot %.3f%%, %.0f shots/s\n", (unsigned long long)s.shots, 100 * frac,
                   s.shots / std::max(secs, 1e-9));
    }
    if (window && (s.shots == 1 || s.shots % uint64_t(o.progress_every) == 0)) {
      char status[96];
      std::snprintf(status, sizeof status, "%llu shots, unshot %.3f%%", (unsigned long long)s.shots, 100 * frac);
      const Mesh m = display_mesh(patches, displayed(patches, s, o.ambient));
      if (!window->show(in.gpu->render(build_frame({m}, o.frame)), status)) interrupted = 1;
    }
    if (!o.progress_dir.empty() && s.shots % uint64_t(o.progress_every) == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "shot_%06llu.png", (unsigned long long)s.shots);
      render_to((std::filesystem::path(o.progress_dir) / name).string(),
                display_mesh(patches, displayed(patches, s, o.ambient)), o, in.gpu);
    }
    return interrupted == 0;
  };
  // Ctrl-C stops after the shot in progress: nothing more is written, and
  // every progress image written so far is complete (written atomically).
  auto previous = std::signal(SIGINT, on_interrupt);
  ShootingState s = solve_shooting(patches, shooting_rows(o, patches, in.hs, in.w, in.gpu, timed), so);
  std::signal(SIGINT, previous);
  if (tty) std::fprintf(stderr, "\n");
  if (interrupted) {
    std::fprintf(stderr, "vkscan: interrupted after %llu shots (unshot %.3f%%); %s not written\n",
                 (unsigned long long)s.shots, 100 * s.unshot / s.emitted, o.output.c_str());
    return false;
  }
  B = displayed(patches, s, o.ambient);
  const uint64_t shots = s.shots;
  const double unshot_fraction = s.unshot / s.emitted;
  const double solve_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::fprintf(stderr,
               "vkscan: shooting: %zu patches, %llu shots, unshot %.4f%% of the emitted power, in %.2f s (%.0f "
               "shots/s)\n",
               patches.patches.size(), (unsigned long long)shots, 100 * unshot_fraction, solve_s,
               double(shots) / std::max(solve_s, 1e-9));
  if (timed) print_times(*timed, shots);
  return true;
}

}  // namespace

int run_radiosity(const RadiosityOptions& o, const Scene& scene) {
  auto t0 = Clock::now();
  PatchScene patches = make_patches(scene, o.max_patch_area);
  if (patches.skipped) std::fprintf(stderr, "vkscan: warning: %zu zero-area patches skipped\n", patches.skipped);
  if (patches.patches.empty()) throw std::invalid_argument(o.scene + ": no patches to solve");
  const HemicubeScene hs = hemicube_scene(patches);
  const HemicubeWeights w = hemicube_weights(o.hemicube);
  std::fprintf(stderr, "vkscan: %zu patches, hemicube N = %d, %d x %d per patch\n", patches.patches.size(), o.hemicube,
               o.hemicube_points, o.hemicube_points);

  std::unique_ptr<ProgressWindow> window;
  if (o.view) window = std::make_unique<ProgressWindow>(o.frame.width, o.frame.height, o.scene);
  std::unique_ptr<Gpu> gpu_device;
  std::unique_ptr<GpuRenderer> gpu;
  if (o.gpu) {
    GpuOptions go{o.device, o.validation};
    if (window) go.instance_extensions = window->instance_extensions(), go.swapchain = true;
    gpu_device = std::make_unique<Gpu>(go);
    gpu = std::make_unique<GpuRenderer>(*gpu_device);
    if (window) window->attach(*gpu_device);
  }
  struct Detach {  // the window's swapchain goes before the device
    ProgressWindow* w;
    ~Detach() {
      if (w) w->detach();
    }
  } detach{window.get()};
  // --stage-times: where the time goes (the GPU's timestamps serialize
  // lavapipe's work enough to slow it by a quarter, so only when asked).
  RadiosityTimes times;
  const SolveInputs in{o, patches, hs, w, gpu.get(), o.stage_times ? &times : nullptr, ::isatty(2) != 0};
  std::vector<glm::dvec3> B;
  if (o.solver == "gauss-seidel") {
    B = solve_by_gauss_seidel(in);
  } else if (!solve_by_shooting(in, window.get(), B)) {
    return 130;
  }
  const Mesh mesh = display_mesh(patches, B);
  render_to(o.output, mesh, o, gpu.get());
  if (!o.export_patches.empty()) write_patches_csv(o.export_patches, patches, B);
  if (!o.save.empty()) save_solution(o.save, mesh, o);
  if (!o.save_gltf.empty()) {
    // The displayed radiosity, after the exposure (save_gltf clamps it to glTF's [0, 1]).
    Mesh shown = mesh;
    for (glm::vec3& c : shown.colors) c *= o.frame.exposure;
    save_gltf(o.save_gltf, shown, o.frame.camera, double(o.frame.width) / double(o.frame.height));
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  std::fprintf(stderr, "vkscan: radiosity done in %.2f s\n", secs);
  if (gpu_device && gpu_device->validation_messages() > 0) {
    std::fprintf(stderr, "vkscan: error: %llu validation message(s)\n",
                 (unsigned long long)gpu_device->validation_messages());
    return 3;
  }
  if (!window) return 0;
  // The converged solution to orbit around: saved as a scene, opened by `vkscan view`.
  // (In a folder of its own, under the scene's name, which the title shows.)
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("vkscan_radiosity_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string solution = (folder / std::filesystem::path(o.scene).filename()).replace_extension(".json").string();
  save_solution(solution, mesh, o);
  window->detach();
  window.reset();
  detach.w = nullptr;
  gpu.reset();
  gpu_device.reset();
  RenderOptions view;
  view.scene = solution;
  view.width = o.frame.width, view.height = o.frame.height;
  view.device = o.device, view.validation = o.validation;
  int code = 0;
  try {
    code = run_view(view);
  } catch (...) {
    std::filesystem::remove_all(folder);
    throw;
  }
  std::filesystem::remove_all(folder);
  return code;
}

int run_radiosity_command(const Command& c) {
  RadiosityOptions o = c.radiosity;
  const RenderOptions& v = c.view;
  o.scene = v.scene, o.output = v.output;
  check_output("-o", o.output, {".png"});
  if (!o.export_patches.empty()) check_output("--export-patches", o.export_patches, {".csv"});
  if (!o.save.empty()) check_output("--save", o.save, {".json"});
  if (!o.save_gltf.empty()) check_output("--save-gltf", o.save_gltf, {".glb", ".gltf"});
  if (!o.progress_dir.empty() && !std::filesystem::is_directory(o.progress_dir))
    throw std::invalid_argument("--progress " + o.progress_dir + ": not a folder");
  Scene scene = load_scene(v.scene);
  auto given = [&](const char* name) {
    return std::find(c.radiosity_given.begin(), c.radiosity_given.end(), name) != c.radiosity_given.end();
  };
  if (!given("hemicube")) o.hemicube = scene.radiosity.hemicube;
  if (!given("hemicube_points")) o.hemicube_points = scene.radiosity.hemicube_points;
  if (!given("solver")) o.solver = scene.radiosity.solver;
  if (!given("form_factors")) o.form_factors = scene.radiosity.form_factors;
  if (!given("max_patch_area")) o.max_patch_area = scene.radiosity.max_patch_area;
  if (!given("tolerance")) o.tolerance = scene.radiosity.tolerance;
  if (!(o.tolerance > 0 && o.tolerance < 1)) throw std::invalid_argument("--tolerance must lie in (0, 1)");
  o.frame = frame_settings(v, scene);
  o.frame.lights.clear();  // the solution is displayed as it is: vertex radiosities, unlit
  o.frame.shadows.enabled = false;
  o.gpu = v.backend == Backend::gpu;
  o.device = v.device;
  o.validation = v.validation;
  if (o.view && !o.gpu) throw std::invalid_argument("--view: the window shows the GPU path (not --backend cpu)");
  use_runtime_shaders(v);
  return run_radiosity(o, scene);
}

}  // namespace vks
