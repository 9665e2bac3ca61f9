// The command line (DESIGN.md's contract), parsed by CLI11.
#pragma once
#include "render.h"

namespace vks {

// Parses argv; on --help or a parse error prints CLI11's message and returns
// its exit code in `exit_code` (and false).
bool parse_command_line(int argc, char** argv, RenderOptions& options, int& exit_code);

}  // namespace vks
