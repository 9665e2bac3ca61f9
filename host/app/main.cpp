// vkscan: parse the command line, run the command, report errors in one line each.
#include <malloc.h>
#include <cstdio>
#include <stdexcept>

#include "app/cli.h"
#include "app/view.h"

int main(int argc, char** argv) {
  // A frame allocates and frees the same large host buffers again and again
  // (bench, --watch): keep freed memory for the next frame instead of handing
  // it back to the kernel, whose page faults on fresh memory otherwise cost
  // more than the host stages' arithmetic (a million triangles' frame 3.5x slower).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  try {
    vks::Command command;
    int exit_code = 0;
    if (!vks::parse_command_line(argc, argv, command, exit_code)) return exit_code;
    if (command.kind == vks::Command::Kind::view) return vks::run_view(command.view);
    if (command.kind == vks::Command::Kind::radiosity) return vks::run_radiosity_command(command);
    if (command.kind == vks::Command::Kind::bench) return vks::run_bench(command);
    if (command.kind == vks::Command::Kind::devices) return vks::run_devices();
    if (command.kind == vks::Command::Kind::diff) return vks::run_diff(command);
    return command.view.watch ? vks::watch_render(command.view) : vks::run_render(command.view);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "vkscan: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkscan: error: %s\n", e.what());
    return 1;
  }
}
