#include "app/cli.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include <CLI/CLI.hpp>

#include "app/sequence.h"
#include "scene/names.h"
#include "vk/gpu.h"

namespace vks {
namespace {

// "x,y,z" lists arrive as vectors; check their length and turn them into GLM.
template <int N>
void to_glm(const std::vector<float>& v, const char* flag, std::optional<glm::vec<N, float>>& out) {
  if (v.empty()) return;
  if (v.size() != size_t(N))
    throw std::invalid_argument(std::string(flag) + ": expected " + std::to_string(N) +
                                " comma-separated numbers, got " + std::to_string(v.size()));
  glm::vec<N, float> g;
  for (int i = 0; i < N; ++i) g[i] = v[i];
  out = g;
}

// A choice flag whose names come from a table (scene/names.h); the value
// is set only where the flag is given.
template <class T, size_t N>
CLI::Option* add_choice(CLI::App* app, const char* flag, std::string& into, const Named<T> (&table)[N],
                        const std::string& help) {
  return app->add_option(flag, into, help)->check(CLI::IsMember(names_of(table)));
}
template <class T, size_t N, class U>
void apply_choice(const std::string& given, const Named<T> (&table)[N], U& out) {
  if (!given.empty()) out = *find_name(table, given);
}

}  // namespace

// The scene, output, camera, size and device flags both commands take.
struct ViewFlags {
  std::vector<float> eye, target, up, window;
  float fovy = 0, near = 0, far = 0;
  int width = 0, height = 0;
  std::string projection, backend = "gpu";
  CLI::Option *eye_opt, *target_opt, *up_opt, *fovy_opt, *near_opt, *far_opt, *width_opt, *height_opt;

  void add(CLI::App* app, RenderOptions& o) {
    app->add_option("scene", o.scene, "the scene (.json), a mesh (.obj) or a glTF file (.gltf, .glb)")->required();
    app->add_option("--camera", o.camera_name, "a camera of a glTF file, by name or index");
    app->add_option("-o,--output", o.output,
                    "output PNG or EXR (default out.png); - writes PNGs to standard output; "
                    "{frame} or {frame:04} in the name numbers a sequence's frames");
    width_opt = app->add_option("--width", width, "image width in pixels (default: the scene's, or 800)");
    height_opt = app->add_option("--height", height, "image height in pixels (default: the scene's, or 600)");
    eye_opt = app->add_option("--eye", eye, "camera position x,y,z")->delimiter(',');
    target_opt = app->add_option("--target", target, "point looked at x,y,z")->delimiter(',');
    up_opt = app->add_option("--up", up, "up vector x,y,z (default 0,1,0)")->delimiter(',');
    fovy_opt = app->add_option("--fovy", fovy, "vertical field of view, degrees (default 45)");
    near_opt = app->add_option("--near", near, "near plane distance");
    far_opt = app->add_option("--far", far, "far plane distance");
    add_choice(app, "--projection", projection, kProjectionNames, "perspective (default) or parallel");
    app->add_option("--window", window, "parallel view window w,h in world units")->delimiter(',');
    app->add_option("--backend", backend, "gpu (default) or cpu (the scalar reference)")
        ->check(CLI::IsMember({"gpu", "cpu"}));
    app->add_option("--device", o.device, "Vulkan device index (default: the best one)")->check(CLI::NonNegativeNumber);
    app->add_option("--shaders", o.shaders,
                    "compile the kernels found in DIR (raster.comp, shade.comp, ...) at start-up");
    app->add_option("-D,--define", o.defines, "a define NAME=VALUE for the --shaders kernels");
  }

  void apply(RenderOptions& o) const {
    CameraSpec& c = o.camera;
    to_glm<3>(eye, "--eye", c.eye);
    to_glm<3>(target, "--target", c.target);
    to_glm<3>(up, "--up", c.up);
    to_glm<2>(window, "--window", c.window);
    if (eye_opt->count() && eye.empty()) throw std::invalid_argument("--eye: expected x,y,z");
    if (target_opt->count() && target.empty()) throw std::invalid_argument("--target: expected x,y,z");
    if (up_opt->count() && up.empty()) throw std::invalid_argument("--up: expected x,y,z");
    if (fovy_opt->count()) c.fovy = fovy;
    if (near_opt->count()) c.near = near;
    if (far_opt->count()) c.far = far;
    apply_choice(projection, kProjectionNames, c.projection);
    if (width_opt->count()) o.width = width;
    if (height_opt->count()) o.height = height;
    o.backend = backend == "cpu" ? Backend::cpu : Backend::gpu;
    const char* v = std::getenv("VKSCAN_VALIDATION");
    o.validation = v && std::strcmp(v, "0") != 0;
  }
};

// How point primitives are drawn: `render`'s, `view`'s and `bench`'s.
struct PointFlags {
  int size = 1;
  std::string shape;
  CLI::Option* size_opt = nullptr;

  void add(CLI::App* app) {
    size_opt =
        app->add_option("--point-size", size, "point primitives' size in pixels (default 1)")->check(CLI::Range(1, 64));
    add_choice(app, "--point-shape", shape, kPointShapeNames, "square (default) or disc");
  }
  void apply(RenderOptions& o) const {
    if (size_opt->count()) o.point_size = size;
    apply_choice(shape, kPointShapeNames, o.point_shape);
  }
};

// `render`'s own flags.
struct RenderFlags {
  float exposure = 0;
  std::string cull, shading, tonemap, wireframe, shadows, texture_filter;
  std::vector<float> line_color;
  int line_width = 1;
  PointFlags points;
  std::vector<std::string> aovs;
  std::string frames;
  double fps = 0;
  CLI::Option *exposure_opt, *width_opt;

  void add(CLI::App* app, RenderOptions& o) {
    add_choice(app, "--cull", cull, kCullNames, "back (default) or none");
    add_choice(app, "--shading", shading, kShadingNames, name_list(kShadingNames) + ", for every object");
    exposure_opt = app->add_option("--exposure", exposure, "exposure in EV: color x 2^EV before the tone map");
    add_choice(app, "--tonemap", tonemap, kTonemapNames, "clamp (default) or reinhard: c / (1 + c)");
    add_choice(app, "--texture-filter", texture_filter, kTextureFilterNames,
               "trilinear (default) or anisotropic (up to 8 probes)");
    add_choice(app, "--shadows", shadows, kSwitchNames,
               "on (default) or off: shadow maps for the lights that cast them");
    add_choice(app, "--wireframe", wireframe, kWireframeNames, "off (default), lines, hidden or overlay");
    app->add_option("--line-color", line_color, "line color r,g,b (linear; default 1,1,1)")->delimiter(',');
    width_opt =
        app->add_option("--line-width", line_width, "line width in pixels (default 1)")->check(CLI::Range(1, 64));
    points.add(app);
    app->add_option(
        "--aov", aovs,
        "extra output NAME=FILE (depth, ids, object, color, normal, albedo, motion, shadow or shadow:LIGHT; .pfm, "
        ".exr or .png)");
    app->add_option("--turntable", o.turntable,
                    "N frames, the eye turned about the up axis through the target by 360/N degrees each")
        ->check(CLI::Range(1, 1000000));
    app->add_option("--frames", frames, "A:B: frames A to B - 1 of the sequence (default: all)");
    app->add_option("--animation", o.animation,
                    "NAME|INDEX: play the file's animation (a glTF file's; a scene file's plays unless none)");
    app->add_option("--fps", fps, "frames per second the animation is played at (default: the scene's, or 24)")
        ->check(CLI::Range(1e-3, 1e6));
    app->add_flag("--stats", o.stats, "print per-stage counts and times");
    app->add_flag("--watch", o.watch, "render again whenever the scene or a --shaders file changes");
    app->add_option("--dump-spirv", o.dump_spirv, "write the kernels' SPIR-V (and spirv-dis text) into DIR");
    app->add_flag("--json", o.json, "with --stats: one JSON object");
  }

  void apply(RenderOptions& o) const {
    apply_choice(cull, kCullNames, o.cull);
    apply_choice(shading, kShadingNames, o.shading);
    if (exposure_opt->count()) {
      if (!std::isfinite(exposure)) throw std::invalid_argument("--exposure must be a finite number");
      o.exposure = exposure;
    }
    apply_choice(tonemap, kTonemapNames, o.tonemap);
    apply_choice(shadows, kSwitchNames, o.shadows);
    apply_choice(texture_filter, kTextureFilterNames, o.max_anisotropy);
    apply_choice(wireframe, kWireframeNames, o.wireframe);
    std::optional<glm::vec3> lc;
    to_glm<3>(line_color, "--line-color", lc);
    if (lc && (!(lc->x >= 0 && lc->y >= 0 && lc->z >= 0) || !std::isfinite(lc->x + lc->y + lc->z)))
      throw std::invalid_argument("--line-color: channels must be finite and not negative");
    o.line_color = lc;
    if (width_opt->count()) o.line_width = line_width;
    points.apply(o);
    if (!frames.empty()) o.frames = frame_range(frames);
    if (fps > 0) o.fps = fps;
    for (const std::string& a : aovs) {
      const size_t eq = a.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
        throw std::invalid_argument("--aov " + a + ": expected NAME=FILE");
      o.aovs.emplace_back(a.substr(0, eq), a.substr(eq + 1));
    }
  }
};

// `radiosity`'s flags; those given are listed, as they override the scene's.
struct RadiosityFlags {
  std::string ambient = "on";

  void add(CLI::App* app, Command& cmd) {
    RadiosityOptions& r = cmd.radiosity;
    auto given = [&cmd](CLI::Option* opt, const char* name) {
      opt->each([&cmd, name](const std::string&) { cmd.radiosity_given.push_back(name); });
    };
    given(app->add_option("--hemicube", r.hemicube, "hemicube resolution N (even; default: the scene's, or 256)"),
          "hemicube");
    given(app->add_option("--hemicube-points", r.hemicube_points,
                          "K: average K x K hemicubes (Gauss points) over each patch for area form factors "
                          "(default: the scene's, or 1, one at the centroid)")
              ->check(CLI::Range(1, 16)),
          "hemicube_points");
    given(add_choice(app, "--solver", r.solver, kSolverNames, "shooting (default) or gauss-seidel"), "solver");
    given(add_choice(app, "--form-factors", r.form_factors, kFormFactorNames,
                     "closed-form (default: Lambert's formula where the hemicube sees a patch) or hemicube "
                     "(the hemicube's own values)"),
          "form_factors");
    given(app->add_option("--max-patch-area", r.max_patch_area, "largest patch area (default: the scene's, or 0.05)"),
          "max_patch_area");
    given(app->add_option("--tolerance", r.tolerance, "stop at this unshot fraction or residual (default 0.01)"),
          "tolerance");
    app->add_option("--max-shots", r.max_shots, "stop shooting after this many shots (default 100 x patches)");
    app->add_flag("--stage-times", r.stage_times,
                  "print the time per row of form factors in each stage (GPU timestamps: slower)");
    add_choice(app, "--ambient", ambient, kSwitchNames,
               "on (default) or off: Cohen et al. 1988's ambient term in the image");
    app->add_option("--progress", r.progress_dir, "write an image every --progress-every shots into this folder");
    app->add_option("--progress-every", r.progress_every, "shots between progress images (default 10)")
        ->check(CLI::PositiveNumber);
    app->add_option("--export-patches", r.export_patches, "write one CSV row per patch");
    app->add_option("--save", r.save, "write the solution as a scene file (.json) to render again");
    app->add_option("--save-gltf", r.save_gltf,
                    "write the solution as glTF (.glb or .gltf): vertex radiosities as COLOR_0, unlit");
    app->add_flag("--view", r.view, "show the refinement live in a window, then the solution to orbit around");
  }
};

// `bench`'s flags beyond the view.
struct BenchFlags {
  std::string shading, cull;
  PointFlags points;

  void add(CLI::App* app, Command& cmd) {
    add_choice(app, "--shading", shading, kShadingNames, name_list(kShadingNames) + ", for every object");
    add_choice(app, "--cull", cull, kCullNames, "back (default) or none");
    points.add(app);
    app->add_option("--frames", cmd.bench_frames, "timed frames after the warm-up (default 20)")
        ->check(CLI::Range(1, 100000));
    app->add_option("--baseline", cmd.bench_baseline, "graphics (default), cpu or none")
        ->check(CLI::IsMember({"graphics", "cpu", "none"}));
    app->add_flag("--json", cmd.bench_json, "one JSON object");
  }
};

void add_diff(CLI::App* diff, Command& cmd) {
  diff->add_option("a", cmd.diff_a, "the first image")->required();
  diff->add_option("b", cmd.diff_b, "the second image")->required();
  diff->add_option("--tolerance", cmd.diff_tolerance, "largest difference per value that passes (PNG: 8-bit steps)")
      ->check(CLI::NonNegativeNumber);
  diff->add_option("--max-fraction", cmd.diff_max_fraction, "fraction of values allowed over it (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  diff->add_option("--heatmap", cmd.diff_heatmap, "write the differences as a PNG");
}

bool parse_command_line(int argc, char** argv, Command& cmd, int& exit_code) {
  CLI::App app{"vkscan: the classic rendering pipeline as Vulkan compute kernels"};
  app.require_subcommand(1);
  RenderOptions& o = cmd.view;
  CLI::App* render = app.add_subcommand("render", "render a scene (.json) or a mesh (.obj) to a PNG");
  CLI::App* viewer = app.add_subcommand("view", "show a scene in a window, with an orbit camera and live edits");
  CLI::App* rad = app.add_subcommand("radiosity", "solve a scene's radiosity and render it to a PNG");
  CLI::App* bench = app.add_subcommand("bench", "time the compute path against Vulkan's graphics pipeline");
  CLI::App* devices = app.add_subcommand("devices", "list the Vulkan devices and the one vkscan picks");
  CLI::App* diff = app.add_subcommand("diff", "compare two images (.png or .pfm) for golden-image checks");
  ViewFlags view, rview, bview, wview;
  RenderFlags render_flags, window_flags;
  RadiosityFlags rad_flags;
  BenchFlags bench_flags;
  view.add(render, o);
  render_flags.add(render, o);
  wview.add(viewer, o);
  window_flags.add(viewer, o);
  rview.add(rad, o);
  rad_flags.add(rad, cmd);
  bview.add(bench, o);
  bench_flags.add(bench, cmd);
  add_diff(diff, cmd);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e);
    return false;
  }
  if (diff->parsed()) {
    cmd.kind = Command::Kind::diff;
    if (!cmd.diff_heatmap.empty()) check_output("--heatmap", cmd.diff_heatmap, {".png"});
  } else if (devices->parsed()) {
    cmd.kind = Command::Kind::devices;
  } else if (bench->parsed()) {
    cmd.kind = Command::Kind::bench;
    bview.apply(o);
    apply_choice(bench_flags.cull, kCullNames, o.cull);
    apply_choice(bench_flags.shading, kShadingNames, o.shading);
    bench_flags.points.apply(o);
  } else if (viewer->parsed()) {
    cmd.kind = Command::Kind::view;
    wview.apply(o);
    window_flags.apply(o);
  } else if (rad->parsed()) {
    cmd.kind = Command::Kind::radiosity;
    rview.apply(o);
    cmd.radiosity.ambient = *find_name(kSwitchNames, rad_flags.ambient);
  } else {
    view.apply(o);
    render_flags.apply(o);
  }
  return true;
}

int run_devices() {
  std::vector<DeviceInfo> all = list_devices();
  if (all.empty()) std::printf("no Vulkan device found\n");
  for (const DeviceInfo& d : all) {
    std::printf("%s %d: %s (%s)\n", d.chosen ? "*" : " ", d.index, d.name.c_str(), d.type.c_str());
    std::printf("    driver %s, Vulkan %s\n", d.driver.c_str(), d.api.c_str());
    std::printf("    subgroup size %u, 64-bit buffer atomics %s, max workgroups per dimension %u\n", d.subgroup_size,
                d.int64_atomics ? "yes" : "no", d.max_groups_x);
    std::printf("    max image %u, storage buffer binding %.0f MiB, device-local memory %.1f GiB\n", d.max_image,
                double(d.max_storage_buffer) / (1 << 20), double(d.device_local_bytes) / (1 << 30));
    if (!d.missing.empty()) std::printf("    cannot run vkscan: lacks %s\n", d.missing.c_str());
  }
  for (const DeviceInfo& d : all)
    if (d.chosen) std::printf("vkscan picks device %d (--device N picks another)\n", d.index);
  return 0;
}

}  // namespace vks
