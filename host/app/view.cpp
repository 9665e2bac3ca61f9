// `vkscan view`: a window onto the same frames `vkscan render` writes. GLFW
// makes the window and delivers the input; each frame is rendered through
// the API as `render` renders it and its 8-bit image shown by a swapchain
// (vk/present.h). It renders only when something changed: the camera, a
// mode, the size, or the scene or --shaders files on disk (polled as
// --watch polls them).
#include "app/view.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include <GLFW/glfw3.h>

#include "api/renderer_access.h"
#include "app/sequence.h"
#include "scene/names.h"
#include "util/clock.h"
#include "util/image_io.h"
#include "vk/present.h"

namespace fs = std::filesystem;

namespace vks {
namespace {

constexpr int kTurnSteps = 24;  // the arrows turn by 360 / 24 = 15 degrees, as --turntable 24 does per frame

const char* const kKeys =
    "vkscan view keys:\n"
    "  left drag        orbit about the target\n"
    "  shift + left drag, middle drag   pan\n"
    "  wheel            dolly\n"
    "  right / left     turn the eye 15 degrees about the up axis (as --turntable 24 per frame)\n"
    "  up / down        raise / lower the eye by 15 degrees\n"
    "  r                reset the camera\n"
    "  1, 2, 3          flat, Gouraud, Phong shading\n"
    "  w                wireframe: off, lines, hidden, overlay\n"
    "  s                shadows on / off\n"
    "  p, F12           screenshot to vkscan_NNNN.png in the current folder\n"
    "  h                this list\n"
    "  q, Esc           quit\n";

using Vec3 = vkscan::Vec3;
Vec3 sub(Vec3 a, Vec3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(Vec3 a, Vec3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(Vec3 a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(Vec3 a, Vec3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(Vec3 a, Vec3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
Vec3 unit(Vec3 a) { return scale(a, 1.0 / std::sqrt(dot(a, a))); }

// `point` turned by `degrees` about the axis through `center` (Rodrigues).
Vec3 turned(Vec3 point, Vec3 center, Vec3 axis, double degrees) {
  const Vec3 u = unit(axis), v = sub(point, center);
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  return add(center, add(add(scale(v, c), scale(cross(u, v), s)), scale(u, dot(u, v) * (1 - c))));
}

struct Viewer {
  RenderOptions o;
  std::string scene_path;
  std::unique_ptr<vkscan::Scene> scene;
  std::unique_ptr<vkscan::Renderer> renderer;
  std::unique_ptr<Presenter> presenter;
  GLFWwindow* window = nullptr;
  int width = 0, height = 0;
  vkscan::LookAt start, base;  // the scene's camera, and the one the mouse moved
  bool moved = false;          // base is not start
  int turns = 0, tilts = 0;    // arrow presses
  bool dirty = true;
  double ms = 0;
  std::string error;
  vkscan::Images last;  // the picture shown, for screenshots
  std::map<std::string, fs::file_time_type> stamps;
  double drag_x = 0, drag_y = 0;
  int drag_button = -1;
  bool drag_pan = false;
};

std::map<std::string, fs::file_time_type> file_stamps(const Viewer& v) {
  return vks::file_stamps(v.scene_path, v.o.shaders);
}

// The frame's camera: the scene's (and the flags') until something moved
// it; then as --turntable turns a start camera, the start being the moved one.
vkscan::Camera camera_of_view(const Viewer& v) {
  const vkscan::Camera flags = camera_of(v.o);
  if (!v.moved && v.turns == 0 && v.tilts == 0) return flags;
  const Vec3 forward = sub(v.base.target, v.base.eye);
  const Vec3 left = cross(v.base.up, forward);  // raising the eye turns it about this axis
  const Vec3 raised = turned(v.base.eye, v.base.target, left, -15.0 * v.tilts);
  vkscan::Camera::Parts p = flags.parts;
  p.eye = turntable_eye(raised, v.base.target, v.base.up, v.turns, kTurnSteps);
  p.target = v.base.target, p.up = v.base.up;
  return vkscan::Camera::scene_default(v.o.camera_name, p);
}

void set_title(Viewer& v) {
  char ms[32];
  std::snprintf(ms, sizeof ms, "%.1f ms", v.ms);
  std::string title = "vkscan - " + fs::path(v.scene_path).filename().string() + " - " + std::to_string(v.width) + "x" +
                      std::to_string(v.height) + " - " + ms;
  if (!v.error.empty()) title += " - error: " + v.error;
  glfwSetWindowTitle(v.window, title.c_str());
}

// Loads the scene (and compiles --shaders, which a new device takes); on
// failure keeps what was there and says why.
bool load(Viewer& v, bool new_device) {
  try {
    auto scene = std::make_unique<vkscan::Scene>(vkscan::Scene::load(v.scene_path));
    if (new_device || !v.renderer) {
      use_runtime_shaders(v.o);
      v.presenter.reset();
      v.renderer.reset();  // one device at a time
      vkscan::RendererOptions ro{v.o.device, false, v.o.validation, window_instance_extensions(), true};
      v.renderer = std::make_unique<vkscan::Renderer>(v.width, v.height, ro);
      v.presenter = std::make_unique<Presenter>(*vkscan::gpu_of(*v.renderer), v.window);
    }
    v.scene = std::move(scene);
    // The scene's camera as this file has it (its box may have changed); a camera the mouse moved stays.
    v.start = vkscan::resolve_camera(*v.scene, camera_of(v.o), v.width, v.height);
    if (!v.moved) v.base = v.start;
    v.error.clear();
  } catch (const std::exception& e) {
    v.error = e.what();
    std::fprintf(stderr, "vkscan: error: %s\n", e.what());
    if (!v.presenter) throw;  // nothing to show yet
  }
  v.dirty = true;
  return v.error.empty();
}

void draw(Viewer& v) {
  v.dirty = false;
  try {
    const auto t0 = Clock::now();
    vkscan::Images im = v.renderer->render(*v.scene, camera_of_view(v), vkscan::kColor, settings_of(v.o));
    v.ms = ms_since(t0);
    v.presenter->show(im.color.data(), im.width, im.height);
    v.last = std::move(im);
  } catch (const std::exception& e) {
    v.error = e.what();
    std::fprintf(stderr, "vkscan: error: %s\n", e.what());
  }
  set_title(v);
}

void screenshot(Viewer& v) {
  if (v.last.color.empty()) return;
  for (int n = 1; n < 100000; ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "vkscan_%04d.png", n);
    if (fs::exists(name)) continue;
    write_png(name, v.last.width, v.last.height, v.last.color.data());
    std::printf("%s\n", name);
    std::fflush(stdout);
    return;
  }
}

template <class T, size_t N>
void cycle(std::optional<T>& value, T fallback, const Named<T> (&table)[N]) {
  size_t i = 0;
  while (i < N && table[i].value != value.value_or(fallback)) ++i;
  value = table[(i + 1) % N].value;
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  v.dirty = true;
  switch (key) {
    case GLFW_KEY_RIGHT: ++v.turns; break;
    case GLFW_KEY_LEFT: --v.turns; break;
    case GLFW_KEY_UP: v.tilts = std::min(v.tilts + 1, 5); break;
    case GLFW_KEY_DOWN: v.tilts = std::max(v.tilts - 1, -5); break;
    case GLFW_KEY_R: v.turns = v.tilts = 0, v.base = v.start, v.moved = false; break;
    case GLFW_KEY_1: v.o.shading = Shading::flat; break;
    case GLFW_KEY_2: v.o.shading = Shading::gouraud; break;
    case GLFW_KEY_3: v.o.shading = Shading::phong; break;
    case GLFW_KEY_W: cycle(v.o.wireframe, Wireframe::off, kWireframeNames); break;
    case GLFW_KEY_S: v.o.shadows = !v.o.shadows.value_or(true); break;
    case GLFW_KEY_P:
    case GLFW_KEY_F12: screenshot(v), v.dirty = false; break;
    case GLFW_KEY_H: std::printf("%s", kKeys), std::fflush(stdout), v.dirty = false; break;
    case GLFW_KEY_Q:
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    default: v.dirty = false;
  }
}

void on_button(GLFWwindow* w, int button, int action, int mods) {
  Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (action == GLFW_RELEASE) return void(v.drag_button = -1);
  glfwGetCursorPos(w, &v.drag_x, &v.drag_y);
  v.drag_button = button;
  v.drag_pan = button == GLFW_MOUSE_BUTTON_MIDDLE || (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_SHIFT));
}

// Left drag orbits (0.4 degrees a pixel), a pan moves eye and target in the view plane.
void on_cursor(GLFWwindow* w, double x, double y) {
  Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (v.drag_button < 0) return;
  const double dx = x - v.drag_x, dy = y - v.drag_y;
  v.drag_x = x, v.drag_y = y;
  vkscan::LookAt& c = v.base;
  const Vec3 forward = sub(c.target, c.eye), right = unit(cross(forward, c.up)), up = unit(cross(right, forward));
  if (v.drag_pan) {
    const double per_pixel = 2 * std::sqrt(dot(forward, forward)) * std::tan(c.fovy * M_PI / 360) / v.height;
    const Vec3 shift = add(scale(right, -dx * per_pixel), scale(up, dy * per_pixel));
    c.eye = add(c.eye, shift), c.target = add(c.target, shift);
  } else if (v.drag_button == GLFW_MOUSE_BUTTON_LEFT) {
    c.eye = turned(c.eye, c.target, c.up, -0.4 * dx);
    const Vec3 raised = turned(c.eye, c.target, right, -0.4 * dy);
    if (std::abs(dot(unit(sub(raised, c.target)), unit(c.up))) < 0.99) c.eye = raised;  // not over the pole
  }
  v.moved = v.dirty = true;
}

void on_scroll(GLFWwindow* w, double, double steps) {
  Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  v.base.eye = add(v.base.target, scale(sub(v.base.eye, v.base.target), std::pow(0.9, steps)));
  v.moved = v.dirty = true;
}

void on_resize(GLFWwindow* w, int width, int height) {
  Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (width < 1 || height < 1) return;  // minimized
  v.width = width, v.height = height;
  v.renderer->resize(width, height);
  // The scene's camera frames its box at the new aspect, as `render --width --height` would.
  v.start = vkscan::resolve_camera(*v.scene, camera_of(v.o), width, height);
  if (!v.moved) v.base = v.start;
  v.dirty = true;
}

void on_drop(GLFWwindow* w, int count, const char** paths) {
  Viewer& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (count < 1) return;
  const std::string before = v.scene_path;
  v.scene_path = paths[0];
  v.moved = false, v.turns = v.tilts = 0;  // a new file: its own camera
  if (!load(v, false)) v.scene_path = before;
}

// Refuses what only a file-writing render does.
void check_view_flags(const RenderOptions& o) {
  auto refuse = [](bool given, const char* flag) {
    if (given) throw std::invalid_argument(std::string(flag) + ": not for vkscan view (vkscan render writes files)");
  };
  refuse(o.output != "out.png", "-o");
  refuse(!o.aovs.empty(), "--aov");
  refuse(o.turntable != 0, "--turntable");
  refuse(o.frames.has_value(), "--frames");
  refuse(o.stats, "--stats");
  refuse(o.watch, "--watch (vkscan view always watches)");
  refuse(!o.dump_spirv.empty(), "--dump-spirv");
  refuse(o.backend == Backend::cpu, "--backend cpu (the window shows the GPU path's image)");
}

}  // namespace

int run_view(const RenderOptions& options) {
  check_view_flags(options);
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    std::fprintf(stderr,
                 "vkscan: error: vkscan view needs a display (DISPLAY and WAYLAND_DISPLAY are unset); "
                 "vkscan render writes images without one\n");
    return 2;
  }
  if (!glfwInit() || !glfwVulkanSupported()) {
    const char* why = nullptr;
    glfwGetError(&why);
    std::fprintf(stderr, "vkscan: error: vkscan view cannot open a window: %s\n", why ? why : "no Vulkan loader");
    glfwTerminate();
    return 2;
  }
  Viewer v;
  v.o = options;
  v.scene_path = options.scene;
  int code = 0;
  try {
    const vkscan::Scene probe = vkscan::Scene::load(v.scene_path);
    v.width = options.width.value_or(probe.image_size()[0]), v.height = options.height.value_or(probe.image_size()[1]);
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    v.window = glfwCreateWindow(v.width, v.height, "vkscan", nullptr, nullptr);
    if (!v.window) throw std::runtime_error("cannot open a window");
    glfwSetWindowUserPointer(v.window, &v);
    try {
      load(v, true);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vkscan: error: vkscan view cannot show frames: %s\n", e.what());
      code = 2;
    }
    glfwSetKeyCallback(v.window, on_key);
    glfwSetMouseButtonCallback(v.window, on_button);
    glfwSetCursorPosCallback(v.window, on_cursor);
    glfwSetScrollCallback(v.window, on_scroll);
    glfwSetFramebufferSizeCallback(v.window, on_resize);
    glfwSetDropCallback(v.window, on_drop);
    v.stamps = file_stamps(v);
    while (code == 0 && !glfwWindowShouldClose(v.window)) {
      if (v.dirty) draw(v);
      glfwWaitEventsTimeout(0.25);  // no busy loop: input wakes it, the files are polled
      if (auto now = file_stamps(v); now != v.stamps) {
        // A --shaders file changed (or came or went): new kernels, on a new device.
        auto others = [&](std::map<std::string, fs::file_time_type> m) {
          m.erase(v.scene_path);
          return m;
        };
        const bool shaders = others(now) != others(v.stamps);
        v.stamps = now;
        load(v, shaders);
        set_title(v);
      }
    }
  } catch (...) {
    v.presenter.reset();
    v.renderer.reset();
    if (v.window) glfwDestroyWindow(v.window);
    glfwTerminate();
    throw;
  }
  v.last = {};
  v.presenter.reset();
  v.renderer.reset();
  glfwDestroyWindow(v.window);
  glfwTerminate();
  return code;
}

}  // namespace vks
