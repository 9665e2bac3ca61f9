// The fuzz corpus (tests/fuzz/corpus/TARGET/: seeds, and every input that ever
// crashed a reader) replayed through the fuzz targets: each must load or be
// refused with an exception. Under the sanitizer leg this is a memory check too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz/targets.h"

namespace vks {
namespace {

TEST(FuzzCorpus, EveryInputLoadsOrIsRefused) {
  int inputs = 0;
  for (const char* target : {"obj", "scene", "gltf", "image", "assimp"}) {
    const std::filesystem::path dir = std::filesystem::path(VKSCAN_FUZZ_CORPUS) / target;
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
    for (auto& e : std::filesystem::directory_iterator(dir)) {
      SCOPED_TRACE(e.path().string());
      std::ifstream in(e.path(), std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(fuzz::by_name(target)(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
      ++inputs;
    }
  }
  EXPECT_GE(inputs, 12);
}

}  // namespace
}  // namespace vks
