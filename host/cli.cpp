#include "cli.h"

#include <cstdlib>
#include <cstring>
#include <map>

#include <CLI/CLI.hpp>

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

}  // namespace

bool parse_command_line(int argc, char** argv, RenderOptions& o, int& exit_code) {
  CLI::App app{"vkscan: the classic rendering pipeline as Vulkan compute kernels"};
  app.require_subcommand(1);
  CLI::App* render = app.add_subcommand("render", "render a mesh (.obj) to a PNG");
  std::vector<float> eye, target, up, window;
  float fovy = 0, near = 0, far = 0;
  std::string projection, cull = "back", backend = "gpu";
  std::vector<std::string> aovs;
  render->add_option("scene", o.scene, "the mesh (.obj) to render")->required();
  render->add_option("-o,--output", o.output, "output PNG (default out.png)");
  render->add_option("--width", o.width, "image width in pixels (default 800)");
  render->add_option("--height", o.height, "image height in pixels (default 600)");
  auto* eye_opt = render->add_option("--eye", eye, "camera position x,y,z")->delimiter(',');
  auto* target_opt = render->add_option("--target", target, "point looked at x,y,z")->delimiter(',');
  auto* up_opt = render->add_option("--up", up, "up vector x,y,z (default 0,1,0)")->delimiter(',');
  auto* fovy_opt = render->add_option("--fovy", fovy, "vertical field of view, degrees (default 45)");
  auto* near_opt = render->add_option("--near", near, "near plane distance");
  auto* far_opt = render->add_option("--far", far, "far plane distance");
  render->add_option("--projection", projection, "perspective (default) or parallel")
      ->check(CLI::IsMember({"perspective", "parallel"}));
  render->add_option("--window", window, "parallel view window w,h in world units")->delimiter(',');
  render->add_option("--cull", cull, "back (default) or none")->check(CLI::IsMember({"back", "none"}));
  render->add_option("--backend", backend, "gpu (default) or cpu (the scalar reference)")
      ->check(CLI::IsMember({"gpu", "cpu"}));
  render->add_option("--device", o.device, "Vulkan device index (default: the best one)")
      ->check(CLI::NonNegativeNumber);
  render->add_option("--aov", aovs, "extra output NAME=FILE (depth, ids, color; .pfm or .png)");
  render->add_flag("--stats", o.stats, "print per-stage counts and times");
  render->add_flag("--json", o.json, "with --stats: one JSON object");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e);
    return false;
  }
  to_glm<3>(eye, "--eye", o.eye);
  to_glm<3>(target, "--target", o.target);
  to_glm<3>(up, "--up", o.up);
  to_glm<2>(window, "--window", o.window);
  if (eye_opt->count() && eye.empty()) throw std::invalid_argument("--eye: expected x,y,z");
  if (target_opt->count() && target.empty()) throw std::invalid_argument("--target: expected x,y,z");
  if (up_opt->count() && up.empty()) throw std::invalid_argument("--up: expected x,y,z");
  if (fovy_opt->count()) o.fovy = fovy;
  if (near_opt->count()) o.near = near;
  if (far_opt->count()) o.far = far;
  if (!projection.empty())
    o.projection = projection == "parallel" ? Projection::parallel : Projection::perspective;
  o.cull = cull == "none" ? Cull::none : Cull::back;
  o.backend = backend == "cpu" ? Backend::cpu : Backend::gpu;
  for (const std::string& a : aovs) {
    size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw std::invalid_argument("--aov " + a + ": expected NAME=FILE");
    o.aovs.emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  const char* v = std::getenv("VKSCAN_VALIDATION");
  o.validation = v && std::strcmp(v, "0") != 0;
  return true;
}

}  // namespace vks
