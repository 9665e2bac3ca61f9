// Kernel variants (kernels/variants.h): specialized modules the driver
// compiles faster, kept in a cache folder that a later process reads back
// whole or not at all; and a frame creating the pipelines it dispatches and
// no others.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "kernels/variants.h"
#include "support.h"
#include "vk/spirv.h"

namespace fs = std::filesystem;

namespace vks {
namespace {

// Sets VKSCAN_CACHE_DIR for one test (each test is a process of its own under ctest).
struct CacheDir {
  explicit CacheDir(const std::string& value)
      : old(std::getenv("VKSCAN_CACHE_DIR") ? std::getenv("VKSCAN_CACHE_DIR") : "") {
    setenv("VKSCAN_CACHE_DIR", value.c_str(), 1);
  }
  ~CacheDir() { old.empty() ? unsetenv("VKSCAN_CACHE_DIR") : setenv("VKSCAN_CACHE_DIR", old.c_str(), 1); }
  std::string old;
};

fs::path fresh_folder(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("vkscan_variants_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

std::vector<fs::path> files_in(const fs::path& d) {
  std::vector<fs::path> out;
  if (fs::exists(d))
    for (auto& e : fs::directory_iterator(d)) out.push_back(e.path());
  return out;
}

// tiles.comp for a Gouraud frame with one light of each kind, group 1.
const std::vector<uint32_t> kTileConstants{4, 22, 1, 2, 2, 2, 1, 0, 32, 1};

TEST(KernelVariants, SpecializedModuleIsSmallerThanTheWholeKernel) {
  const std::span<const uint32_t> whole = spirv::tiles();
  const std::vector<uint32_t> variant = specialize_module(whole, kTileConstants);
  ASSERT_GE(variant.size(), 5u);
  EXPECT_EQ(variant[0], 0x07230203u) << "a SPIR-V module";
  // What the driver is handed is what it compiles: the point of specializing.
  EXPECT_LT(variant.size(), whole.size() / 2) << "whole " << whole.size() << " words";
  EXPECT_EQ(specialize_module(whole, kTileConstants), variant) << "the same constants give the same module";
  const std::vector<uint32_t> group3{4, 22, 1, 2, 2, 2, 1, 0, 32, 3};
  EXPECT_NE(specialize_module(whole, group3), variant) << "other constants another";
}

TEST(KernelVariants, CacheIsWrittenThenReadBackAndABadFileIsReplaced) {
  const fs::path dir = fresh_folder("cache");
  CacheDir env(dir.string());
  EXPECT_EQ(kernel_cache_dir(), dir.string());
  const Variant made = kernel_variant("tiles", spirv::tiles(), kTileConstants);
  EXPECT_FALSE(made.from_cache);
  const std::vector<fs::path> files = files_in(dir);
  ASSERT_EQ(files.size(), 1u) << "one file, no temporary left";
  EXPECT_EQ(fs::file_size(files[0]), made.words.size() * 4);

  const Variant again = kernel_variant("tiles", spirv::tiles(), kTileConstants);
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(again.words, made.words);

  std::ofstream(files[0], std::ios::binary | std::ios::trunc) << "not SPIR-V at all";  // damaged
  const Variant repaired = kernel_variant("tiles", spirv::tiles(), kTileConstants);
  EXPECT_FALSE(repaired.from_cache);
  EXPECT_EQ(repaired.words, made.words);
  EXPECT_EQ(fs::file_size(files[0]), made.words.size() * 4) << "rewritten whole";
  fs::remove_all(dir);
}

TEST(KernelVariants, CacheOffWritesNothingAndAnUnwritableFolderCostsOnlyTime) {
  CacheDir off("off");
  EXPECT_EQ(kernel_cache_dir(), "");
  const Variant a = kernel_variant("tiles", spirv::tiles(), kTileConstants);
  EXPECT_FALSE(a.from_cache);
  const fs::path file = fresh_folder("file");
  std::ofstream(file) << "a file where the folder would be";
  CacheDir blocked((file / "sub").string());
  const Variant b = kernel_variant("tiles", spirv::tiles(), kTileConstants);
  EXPECT_FALSE(b.from_cache);
  EXPECT_EQ(b.words, a.words);
  fs::remove(file);
}

class KernelsGpu : public test::GpuTest {};

TEST_F(KernelsGpu, AFrameCreatesOnlyThePipelinesItDispatchesAndOnlyOnce) {
  const Frame f = build_frame({test::sphere(12, 24, 1.0f)}, test::settings(96, 64, {0, 0, 4}));
  ASSERT_FALSE(f.tiles.empty()) << "the tile path";
  ASSERT_TRUE(f.shadow_frames.empty() && f.segs.empty());
  uint32_t groups = 0;
  for (uint g = 0; g < TILE_GROUPS; ++g) groups += f.tiles_in_group[g] != 0;
  const uint32_t corners = f.needs_corners ? 1 : 0;
  GpuRenderer r(*gpu);
  const uint32_t before = gpu->pipeline_stats().created;
  const FrameImages first = r.render(f);
  // No raster, lines, classify or shade kernel: the tile path dispatches none.
  EXPECT_EQ(gpu->pipeline_stats().created - before, groups + corners);
  const FrameImages second = r.render(f);
  EXPECT_EQ(gpu->pipeline_stats().created - before, groups + corners) << "the second frame creates none";
  EXPECT_TRUE(first.rgba8 == second.rgba8);

  GpuRenderer raster(*gpu);
  raster.set_tile_path(false);
  const uint32_t mid = gpu->pipeline_stats().created;
  EXPECT_TRUE(raster.render(f).rgba8 == first.rgba8);
  EXPECT_EQ(gpu->pipeline_stats().created - mid, 3u + corners) << "raster, classify, shade";
}

}  // namespace
}  // namespace vks
