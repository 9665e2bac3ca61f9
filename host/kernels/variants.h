// A kernel's module specialized before the driver sees it: the frame's
// specialization constants frozen into it and folded, and the code they rule
// out removed by SPIRV-Tools' optimizer. lavapipe translates and optimises the
// whole module a pipeline names, dead code included, before it specializes:
// tiles.comp's 33,000 words took 220 ms a pipeline, its variants 7,500 words
// and 26 ms. Optimising costs a few hundred ms itself, so each variant is kept
// on disk and found there by the next process.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vks {

// `module` with spec constant i set to constants[i] (the others keep their
// defaults), frozen, folded and optimised. Throws std::runtime_error if the
// optimizer refuses the module.
std::vector<uint32_t> specialize_module(std::span<const uint32_t> module, std::span<const uint32_t> constants);

// The folder variants are kept in: $VKSCAN_CACHE_DIR, else
// $XDG_CACHE_HOME/vkscan, else $HOME/.cache/vkscan; "" when VKSCAN_CACHE_DIR
// is "off" (or no folder can be named): then every process optimises afresh.
std::string kernel_cache_dir();

struct Variant {
  std::vector<uint32_t> words;
  bool from_cache = false;  // read from kernel_cache_dir(), not optimised now
};

// specialize_module(module, constants), read from the cache folder when an
// earlier process made it, else made and written there (atomically: a file
// is renamed into place whole, so concurrent processes never read half of
// one). A cache that cannot be read or written costs time, never the result.
// Safe to call from several threads.
Variant kernel_variant(const std::string& name, std::span<const uint32_t> module, std::span<const uint32_t> constants);

}  // namespace vks
