#include "kernels/variants.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

#include <spirv-tools/libspirv.h>
#include <spirv-tools/optimizer.hpp>
#include <unistd.h>

namespace fs = std::filesystem;

namespace vks {

std::vector<uint32_t> specialize_module(std::span<const uint32_t> module, std::span<const uint32_t> constants) {
  spvtools::Optimizer opt(SPV_ENV_VULKAN_1_2);
  std::string errors;
  opt.SetMessageConsumer([&](spv_message_level_t level, const char*, const spv_position_t&, const char* message) {
    if (level <= SPV_MSG_ERROR) errors += std::string(errors.empty() ? "" : "; ") + message;
  });
  std::unordered_map<uint32_t, std::vector<uint32_t>> values;
  for (uint32_t i = 0; i < constants.size(); ++i) values[i] = {constants[i]};
  opt.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(values))
      .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
      .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
      .RegisterPerformancePasses();
  std::vector<uint32_t> out;
  // The embedded modules were validated when glslang made them (and a
  // --shaders module when it was compiled): validating 33,000 words again
  // would cost a third of the optimisation.
  spvtools::OptimizerOptions options;
  options.set_run_validator(false);
  if (!opt.Run(module.data(), module.size(), &out, options))
    throw std::runtime_error("specializing a kernel: " +
                             (errors.empty() ? std::string("the optimizer failed") : errors));
  return out;
}

std::string kernel_cache_dir() {
  if (const char* d = std::getenv("VKSCAN_CACHE_DIR")) return std::string(d) == "off" ? "" : d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "vkscan").string();
  if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".cache" / "vkscan").string();
  return "";
}

namespace {

// FNV-1a over 32-bit words: the module, the constants and the optimizer's
// version name the variant (a new build of either makes new files).
uint64_t variant_key(std::span<const uint32_t> module, std::span<const uint32_t> constants) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint32_t w) {
    for (int b = 0; b < 4; ++b) h = (h ^ ((w >> (8 * b)) & 0xffu)) * 1099511628211ull;
  };
  for (const char* v = spvSoftwareVersionString(); *v; ++v) mix(uint8_t(*v));
  mix(uint32_t(module.size()));
  for (uint32_t w : module) mix(w);
  mix(uint32_t(constants.size()));
  for (uint32_t c : constants) mix(c);
  return h;
}

constexpr uint32_t kSpirvMagic = 0x07230203u;

std::vector<uint32_t> read_words(const fs::path& p) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff bytes = in.tellg();
  if (bytes < 20 || bytes % 4 != 0) return {};  // not even a SPIR-V header
  std::vector<uint32_t> words(size_t(bytes) / 4);
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(words.data()), bytes) || words[0] != kSpirvMagic) return {};
  return words;
}

void write_words(const fs::path& p, const std::vector<uint32_t>& words) {
  static std::atomic<uint32_t> serial{0};
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  const fs::path tmp = p.string() + ".tmp" + std::to_string(getpid()) + "." + std::to_string(serial++);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return;
    out.write(reinterpret_cast<const char*>(words.data()), std::streamsize(words.size() * 4));
    if (!out.flush()) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

Variant kernel_variant(const std::string& name, std::span<const uint32_t> module, std::span<const uint32_t> constants) {
  const std::string dir = kernel_cache_dir();
  fs::path file;
  if (!dir.empty()) {
    char key[17];
    std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(variant_key(module, constants)));
    file = fs::path(dir) / (name + "-" + key + ".spv");
    if (std::vector<uint32_t> words = read_words(file); !words.empty()) return {std::move(words), true};
  }
  Variant v{specialize_module(module, constants), false};
  if (!file.empty()) write_words(file, v.words);
  return v;
}

}  // namespace vks
