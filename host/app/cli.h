// The command line (docs/rendering.md lists every flag), parsed by CLI11.
#pragma once
#include "app/radiosity_run.h"
#include "app/render.h"

namespace vks {

struct Command {
  enum class Kind { render, view, radiosity, bench, devices, diff } kind = Kind::render;
  RenderOptions view;                        // the scene, outputs, camera, size, backend
  RadiosityOptions radiosity;                // with `radiosity`: what was given on the command line
  std::vector<std::string> radiosity_given;  // which radiosity flags were given
  int bench_frames = 20;
  std::string bench_baseline = "graphics";  // graphics, cpu or none
  bool bench_json = false;
  std::string diff_a, diff_b, diff_heatmap;
  double diff_tolerance = 0;     // per value: 8-bit steps for PNG, linear units for PFM
  double diff_max_fraction = 0;  // of values allowed over the tolerance
};

// Parses argv; on --help or a parse error prints CLI11's message and returns
// false with its exit code in `exit_code`.
bool parse_command_line(int argc, char** argv, Command& command, int& exit_code);

// `vkscan radiosity`: the scene's radiosity settings, overridden by the flags given.
int run_radiosity_command(const Command& command);

// `vkscan bench`: the compute path against a baseline on the same frames.
int run_bench(const Command& command);

// `vkscan diff A B`: difference statistics; exit 1 above the tolerance.
int run_diff(const Command& command);

// `vkscan devices`: every Vulkan device and the one vkscan would pick.
int run_devices();

}  // namespace vks
