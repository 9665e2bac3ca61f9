// vkscan: parse the command line, run the command, report errors in one line each.
#include <cstdio>
#include <stdexcept>

#include "cli.h"

int main(int argc, char** argv) {
  try {
    vks::Command command;
    int exit_code = 0;
    if (!vks::parse_command_line(argc, argv, command, exit_code)) return exit_code;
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
