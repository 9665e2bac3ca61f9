// `vkscan render`: load -> frame -> backend -> outputs, as the command line asks.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "frame/frame.h"
#include "scene/scene.h"

namespace vks {

enum class Backend { gpu, cpu };

struct RenderOptions {
  std::string scene;
  std::string output = "out.png";
  std::optional<int> width, height;
  CameraSpec camera;
  std::string camera_name;  // --camera: one of the scene's named cameras (glTF)
  std::optional<Shading> shading;
  std::optional<Cull> cull;
  std::optional<float> exposure;
  std::optional<uint> tonemap;
  std::optional<Wireframe> wireframe;
  std::optional<bool> shadows;
  std::optional<int> max_anisotropy;  // --texture-filter
  std::optional<glm::vec3> line_color;
  std::optional<int> line_width;
  Backend backend = Backend::gpu;
  int device = -1;
  bool stats = false, json = false;
  bool watch = false;                                     // --watch
  bool validation = false;                                // VKSCAN_VALIDATION=1: fail on any validation message
  std::vector<std::pair<std::string, std::string>> aovs;  // name, file
  std::string dump_spirv;                                 // a folder for the kernels' SPIR-V (and disassembly)
  std::string shaders;                                    // --shaders: a folder of kernels compiled at start-up
  std::vector<std::string> defines;                       // -D NAME=VALUE for them
};

// --shaders and -D: compiles the folder's kernels for this process (see
// shader_compiler.h). Throws std::invalid_argument for -D without --shaders.
void use_runtime_shaders(const RenderOptions& o);

// The camera: a default that frames `bounds`, overridden part by part by the
// scene's camera and then by the command line's. Throws std::invalid_argument.
Camera resolve_camera(const CameraSpec& scene, const CameraSpec& flags, const Bounds& bounds, double aspect);

// The frame settings the options and the scene describe (flags win).
FrameSettings frame_settings(const RenderOptions& o, const Scene& scene);
// The same with the scene's world_bounds() already at hand (a render loop
// computes them once a frame: they transform every vertex).
FrameSettings frame_settings(const RenderOptions& o, const Scene& scene, const Bounds& bounds);

class Gpu;
// The largest image side: the device's, or the CPU reference's 16384.
int device_limit(const Gpu* gpu);
void check_size(const FrameSettings& s, int limit);

// Fails before any work if `path` could not be written as one of the allowed
// file types (a missing folder, a wrong extension).
void check_output(const std::string& what, const std::string& path, std::initializer_list<const char*> allowed);

// Renders and writes every requested file; returns the process exit code.
// Throws std::invalid_argument for bad options, std::runtime_error otherwise.
int run_render(const RenderOptions& o);

// run_render again whenever the scene or a --shaders file changes; never returns.
int watch_render(const RenderOptions& o);

}  // namespace vks
