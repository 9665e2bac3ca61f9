// vkscan: parse the command line, render, report errors in one line each.
#include <cstdio>
#include <stdexcept>

#include "cli.h"

int main(int argc, char** argv) {
  try {
    vks::RenderOptions options;
    int exit_code = 0;
    if (!vks::parse_command_line(argc, argv, options, exit_code)) return exit_code;
    return vks::run_render(options);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "vkscan: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkscan: error: %s\n", e.what());
    return 1;
  }
}
