// glTF accessors (the typed views of a file's binary buffers) read and checked:
// every element inside its view and buffer before anything is allocated for
// it, every message naming the file and the JSON path.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace vks {

struct GltfAccessors {
  const std::string& path;
  const tinygltf::Model& m;

  [[noreturn]] void fail(const std::string& where, const std::string& why) const;

  // Accessor `index` as floats, `n` components per element (normalized
  // integers mapped to [0, 1] or [-1, 1]), sparse substitutions applied;
  // a non-finite value fails.
  std::vector<float> floats(int index, int n, const std::string& where) const;

  // Accessor `index` as unsigned integers, read as integers (an index above
  // 2^24 has no float of its own): scalars of UNSIGNED_BYTE, UNSIGNED_SHORT or
  // UNSIGNED_INT, sparse substitutions applied.
  std::vector<uint32_t> indices(int index, const std::string& where) const;

 private:
  const tinygltf::Accessor& accessor(int index, int n, const std::string& where, std::string& at) const;
  size_t check(int view, size_t offset, int type, int n, size_t count, const std::string& at,
               size_t* stride = nullptr) const;
  void read(int view, size_t offset, int type, bool normalized, int n, size_t count, const std::string& at,
            float* out) const;
  void read_unsigned(int view, size_t offset, int type, size_t count, const std::string& at, uint32_t* out) const;
  std::vector<uint32_t> sparse_indices(const tinygltf::Accessor& a, const std::string& at) const;
};

}  // namespace vks
