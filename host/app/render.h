// `vkscan render`: load -> frame -> backend -> outputs, as the command line asks.
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "api/frame_settings.h"
#include "vkscan/vkscan.h"

namespace vks {

enum class Backend { gpu, cpu };

// The frame's flags (--width, --camera, --shading, ...) are the overrides.
struct RenderOptions : FrameOverrides {
  std::string scene;
  std::string output = "out.png";            // "-": PNGs to standard output; {frame} names a sequence's frames
  int turntable = 0;                         // --turntable N: N frames around the up axis (0: one frame)
  std::optional<std::array<int, 2>> frames;  // --frames A:B of them (or of the animation's)
  std::string animation;                     // --animation NAME|INDEX|none (a scene file's plays unless none)
  std::optional<double> fps;                 // --fps: the animation played at these frames per second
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

// Fails before any work if `path` could not be written as one of the allowed
// file types (a missing folder, a wrong extension).
void check_output(const std::string& what, const std::string& path, std::initializer_list<const char*> allowed);

// The flags as the API's frame settings and camera (the scene's, part by part replaced).
vkscan::Settings settings_of(const RenderOptions& o);
vkscan::Camera camera_of(const RenderOptions& o);

// Renders and writes every requested file; returns the process exit code.
// Throws std::invalid_argument for bad options, std::runtime_error otherwise.
int run_render(const RenderOptions& o);

// The modification times of the scene file and of every file under the
// --shaders folder: what --watch and the window poll.
std::map<std::string, std::filesystem::file_time_type> file_stamps(const std::string& scene,
                                                                   const std::string& shaders);

// run_render again whenever the scene or a --shaders file changes; never returns.
int watch_render(const RenderOptions& o);

}  // namespace vks
