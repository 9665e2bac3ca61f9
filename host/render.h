// `vkscan render`: load -> frame -> backend -> outputs, as the command line asks.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "frame.h"

namespace vks {

enum class Backend { gpu, cpu };

struct RenderOptions {
  std::string scene;
  std::string output = "out.png";
  int width = 800, height = 600;
  std::optional<glm::vec3> eye, target, up;
  std::optional<float> fovy, near, far;
  std::optional<Projection> projection;
  std::optional<glm::vec2> window;
  Cull cull = Cull::back;
  Backend backend = Backend::gpu;
  int device = -1;
  bool stats = false, json = false;
  bool validation = false;  // VKSCAN_VALIDATION=1: fail on any validation message
  std::vector<std::pair<std::string, std::string>> aovs;  // name, file
};

// The camera the options describe: a default that frames `bounds`, with every
// given flag overriding its part. Throws std::invalid_argument on bad values.
Camera resolve_camera(const RenderOptions& o, const Bounds& bounds);

// Renders and writes every requested file; returns the process exit code.
// Throws std::invalid_argument for bad options, std::runtime_error otherwise.
int run_render(const RenderOptions& o);

}  // namespace vks
