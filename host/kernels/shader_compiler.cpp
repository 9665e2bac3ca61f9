#include "kernels/shader_compiler.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "vk/spirv.h"

namespace fs = std::filesystem;

namespace vks {
namespace {

// #include "x" looks beside the including file, then in DIR, then in vkscan's
// own shaders/ (so a copied kernel still finds shared/*.h).
class Includer : public glslang::TShader::Includer {
 public:
  explicit Includer(std::vector<fs::path> dirs) : dirs_(std::move(dirs)) {}
  IncludeResult* includeLocal(const char* name, const char* includer, size_t) override {
    std::vector<fs::path> where{fs::path(includer).parent_path()};
    where.insert(where.end(), dirs_.begin(), dirs_.end());
    for (const fs::path& d : where) {
      fs::path p = d / name;
      std::ifstream in(p, std::ios::binary);
      if (!in) continue;
      std::stringstream text;
      text << in.rdbuf();
      auto* body = new std::string(text.str());
      return new IncludeResult(p.string(), body->data(), body->size(), body);
    }
    return nullptr;
  }
  IncludeResult* includeSystem(const char* name, const char* includer, size_t depth) override {
    return includeLocal(name, includer, depth);
  }
  void releaseInclude(IncludeResult* r) override {
    if (!r) return;
    delete static_cast<std::string*>(r->userData);
    delete r;
  }

 private:
  std::vector<fs::path> dirs_;
};

// glslang's "ERROR: file:line: message" lines as "file:line: message".
std::string errors_of(const std::string& log) {
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("ERROR: ", 0) != 0) continue;
    line = line.substr(7);
    if (line.find(" compilation errors.") != std::string::npos ||
        line.find("compilation terminated") != std::string::npos || line.rfind("Linking", 0) == 0)
      continue;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += (out.empty() ? "" : "\n") + line;
  }
  return out.empty() ? log : out;
}

struct Process {
  Process() { glslang::InitializeProcess(); }
  ~Process() { glslang::FinalizeProcess(); }
};

}  // namespace

std::vector<uint32_t> compile_kernel(const std::string& path, const std::vector<std::string>& defines,
                                     const KernelSpec& spec) {
  static Process process;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string source = text.str();
  std::string preamble;
  for (const std::string& d : defines) {
    size_t eq = d.find('=');
    // A char, not a one-character string: GCC 12 warns there (-Wrestrict, its bug 105329).
    preamble += "#define " + d.substr(0, eq) + (eq == std::string::npos ? "" : ' ' + d.substr(eq + 1)) + "\n";
  }
  glslang::TShader shader(EShLangCompute);
  const char* src = source.c_str();
  const char* name = path.c_str();
  shader.setStringsWithLengthsAndNames(&src, nullptr, &name, 1);
  shader.setPreamble(preamble.c_str());
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);
  Includer includer({fs::path(path).parent_path(), fs::path(VKSCAN_SHADER_DIR)});
  const auto messages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 460, false, messages, includer))
    throw std::runtime_error(errors_of(shader.getInfoLog()));
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages) || !program.buildReflection(EShReflectionDefault | EShReflectionSeparateBuffers))
    throw std::runtime_error(path + ": " + errors_of(program.getInfoLog()));

  // The interface the host binds: no buffer beyond its bindings, each binding
  // of the kind the host binds (storage or texel buffer), the same
  // push-constant block, the same group size.
  const std::string file = fs::path(path).filename().string();
  auto check_binding = [&](const std::string& buffer, int binding, bool texel) {
    if (binding < 0 || uint32_t(binding) >= spec.bindings)
      throw std::runtime_error(path + ": buffer '" + buffer + "' at binding " + std::to_string(binding) +
                               " does not match the host, which binds " + std::to_string(spec.bindings) +
                               " buffers (0 to " + std::to_string(spec.bindings - 1) + ") to " + file);
    const bool host_texel = texel_words(spec.texel_bindings, uint32_t(binding)) != 0;
    if (texel != host_texel)
      throw std::runtime_error(path + ": '" + buffer + "' at binding " + std::to_string(binding) + " is a " +
                               (texel ? "texel" : "storage") + " buffer, the host binds a " +
                               (host_texel ? "texel buffer (usamplerBuffer)" : "storage buffer") + " there");
  };
  for (int i = 0; i < program.getNumBufferBlocks(); ++i)
    check_binding(program.getBufferBlock(i).name, program.getBufferBlock(i).getBinding(), false);
  for (int i = 0; i < program.getNumUniformVariables(); ++i) {
    const auto& u = program.getUniform(i);
    if (u.getType()->getBasicType() == glslang::EbtSampler) check_binding(u.name, u.getBinding(), true);
  }
  for (int i = 0; i < program.getNumUniformBlocks(); ++i) {
    const auto& u = program.getUniformBlock(i);
    if (!u.getType()->getQualifier().isPushConstant())
      throw std::runtime_error(path + ": uniform block '" + u.name +
                               "' does not match the host, which binds only storage buffers");
    if (uint32_t(u.size) != spec.push_size)
      throw std::runtime_error(path + ": push constants of " + std::to_string(u.size) +
                               " bytes do not match the host's " + std::to_string(spec.push_size) + " bytes for " +
                               file);
  }
  if (program.getLocalSize(0) != spec.group_size || program.getLocalSize(1) != 1 || program.getLocalSize(2) != 1)
    throw std::runtime_error(path + ": local_size " + std::to_string(program.getLocalSize(0)) + " x " +
                             std::to_string(program.getLocalSize(1)) + " x " + std::to_string(program.getLocalSize(2)) +
                             " does not match the host's groups of " + std::to_string(spec.group_size) + " x 1 x 1");
  std::vector<uint32_t> words;
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), words);
  return words;
}

std::vector<std::string> load_runtime_shaders(const std::string& dir, const std::vector<std::string>& defines) {
  if (!fs::is_directory(dir)) throw std::invalid_argument("--shaders " + dir + ": not a folder");
  std::vector<std::string> loaded;
  std::string names;
  for (const KernelSpec& k : kKernels) {
    names += std::string(names.empty() ? "" : ", ") + k.file;
    const fs::path p = fs::path(dir) / k.file;
    if (!fs::exists(p)) continue;
    spirv::use_runtime(k.file, compile_kernel(p.string(), defines, k));
    loaded.push_back(k.file);
  }
  if (loaded.empty()) throw std::invalid_argument("--shaders " + dir + ": holds none of the kernels (" + names + ")");
  return loaded;
}

}  // namespace vks
