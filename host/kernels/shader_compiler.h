// Runtime shaders (`--shaders DIR`): the kernels found in DIR compiled at
// start-up with the glslang library, #include resolved against the including
// file's folder, DIR and vkscan's own shaders/, `-D NAME=VALUE` defines
// prepended; each checked against the interface the host binds (kernels.h).
#pragma once
#include <string>
#include <vector>

#include "kernels/kernels.h"

namespace vks {

// GLSL source -> SPIR-V. Throws std::runtime_error with one "file:line: message"
// line per error, or with the interface mismatch it found.
std::vector<uint32_t> compile_kernel(const std::string& path, const std::vector<std::string>& defines,
                                     const KernelSpec& spec);

// Compiles every kernel file DIR holds and makes the renderer use it; returns
// their names. Throws if DIR holds none, or on the first kernel that fails.
std::vector<std::string> load_runtime_shaders(const std::string& dir, const std::vector<std::string>& defines);

}  // namespace vks
