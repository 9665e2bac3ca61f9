#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace vks {

void GltfAccessors::fail(const std::string& where, const std::string& why) const {
  throw std::runtime_error(path + ": " + where + ": " + why);
}

const tinygltf::Accessor& GltfAccessors::accessor(int index, int n, const std::string& where, std::string& at) const {
  if (index < 0 || size_t(index) >= m.accessors.size()) fail(where, "no accessor " + std::to_string(index));
  const tinygltf::Accessor& a = m.accessors[size_t(index)];
  at = "/accessors/" + std::to_string(index);
  if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != n)
    fail(at, "expected " + std::to_string(n) + " components per element");
  // A count the buffer cannot hold fails in check() before anything is allocated for it.
  if (a.bufferView < 0 && a.count > (size_t(1) << 26)) fail(at, "too many elements without a buffer view");
  if (a.bufferView >= 0) check(a.bufferView, a.byteOffset, a.componentType, n, a.count, at);
  if (a.sparse.isSparse && a.sparse.count < 0) fail(at + "/sparse", "negative count");
  return a;
}

// The sparse substitutions' element indices, each inside the accessor.
std::vector<uint32_t> GltfAccessors::sparse_indices(const tinygltf::Accessor& a, const std::string& at) const {
  const size_t count = size_t(a.sparse.count);
  check(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, a.sparse.indices.componentType, 1, count,
        at + "/sparse/indices");
  check(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType,
        tinygltf::GetNumComponentsInType(uint32_t(a.type)), count, at + "/sparse/values");
  std::vector<uint32_t> idx(count);
  read_unsigned(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, a.sparse.indices.componentType, count,
                at + "/sparse/indices", idx.data());
  for (uint32_t i : idx)
    if (i >= a.count) fail(at + "/sparse", "index out of range");
  return idx;
}

std::vector<float> GltfAccessors::floats(int index, int n, const std::string& where) const {
  std::string at;
  const tinygltf::Accessor& a = accessor(index, n, where, at);
  std::vector<float> out(a.count * size_t(n), 0.0f);
  if (a.bufferView >= 0) read(a.bufferView, a.byteOffset, a.componentType, a.normalized, n, a.count, at, out.data());
  if (a.sparse.isSparse) {
    const std::vector<uint32_t> idx = sparse_indices(a, at);
    std::vector<float> val(idx.size() * n);
    read(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType, a.normalized, n, idx.size(),
         at + "/sparse/values", val.data());
    for (size_t i = 0; i < idx.size(); ++i) std::memcpy(&out[size_t(idx[i]) * n], &val[i * n], sizeof(float) * n);
  }
  for (float v : out)
    if (!std::isfinite(v)) fail(at, "non-finite value");
  return out;
}

std::vector<uint32_t> GltfAccessors::indices(int index, const std::string& where) const {
  std::string at;
  const tinygltf::Accessor& a = accessor(index, 1, where, at);
  std::vector<uint32_t> out(a.count, 0);
  if (a.bufferView >= 0) read_unsigned(a.bufferView, a.byteOffset, a.componentType, a.count, at, out.data());
  if (a.sparse.isSparse) {
    const std::vector<uint32_t> idx = sparse_indices(a, at);
    std::vector<uint32_t> val(idx.size());
    read_unsigned(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType, idx.size(),
                  at + "/sparse/values", val.data());
    for (size_t i = 0; i < idx.size(); ++i) out[idx[i]] = val[i];
  }
  return out;
}

// Where `count` elements of `n` components start in their buffer, and their stride;
// fails unless all of them lie inside the view and the buffer.
size_t GltfAccessors::check(int view, size_t offset, int type, int n, size_t count, const std::string& at,
                            size_t* stride) const {
  if (view < 0 || size_t(view) >= m.bufferViews.size()) fail(at, "no buffer view " + std::to_string(view));
  const tinygltf::BufferView& v = m.bufferViews[size_t(view)];
  if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) fail(at, "no buffer " + std::to_string(v.buffer));
  const size_t have = m.buffers[size_t(v.buffer)].data.size();
  const int size = tinygltf::GetComponentSizeInBytes(uint32_t(type));
  if (size <= 0) fail(at, "unknown component type " + std::to_string(type));
  const size_t step = v.byteStride ? v.byteStride : size_t(size) * n;
  const size_t last = size_t(size) * n;
  if (count > have || (count && (count - 1) > (have - std::min(have, last)) / std::max<size_t>(step, 1)))
    fail(at, "reads past the end of its buffer (" + std::to_string(have) + " bytes)");
  const size_t bytes = count ? (count - 1) * step + last : 0, first = v.byteOffset + offset;
  if (offset > v.byteLength || first > have || bytes > have - first || bytes > v.byteLength - offset)
    fail(at, "reads past the end of its buffer (" + std::to_string(have) + " bytes)");
  if (stride) *stride = step;
  return first;
}

void GltfAccessors::read(int view, size_t offset, int type, bool normalized, int n, size_t count, const std::string& at,
                         float* out) const {
  size_t stride = 0;
  const size_t first = check(view, offset, type, n, count, at, &stride);
  const std::vector<unsigned char>& data = m.buffers[size_t(m.bufferViews[size_t(view)].buffer)].data;
  const int size = tinygltf::GetComponentSizeInBytes(uint32_t(type));
  for (size_t i = 0; i < count; ++i)
    for (int k = 0; k < n; ++k) {
      const unsigned char* p = &data[first + i * stride + size_t(k) * size];
      float f = 0;
      switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&f, p, 4); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: f = normalized ? *p / 255.0f : *p; break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: f = normalized ? std::max(int8_t(*p) / 127.0f, -1.0f) : int8_t(*p); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          f = normalized ? u / 65535.0f : u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          int16_t s;
          std::memcpy(&s, p, 2);
          f = normalized ? std::max(s / 32767.0f, -1.0f) : s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t u;
          std::memcpy(&u, p, 4);
          f = float(u);
          break;
        }
        default: fail(at, "component type " + std::to_string(type) + " cannot be read as numbers");
      }
      out[i * size_t(n) + k] = f;
    }
}

void GltfAccessors::read_unsigned(int view, size_t offset, int type, size_t count, const std::string& at,
                                  uint32_t* out) const {
  size_t stride = 0;
  const size_t first = check(view, offset, type, 1, count, at, &stride);
  const std::vector<unsigned char>& data = m.buffers[size_t(m.bufferViews[size_t(view)].buffer)].data;
  for (size_t i = 0; i < count; ++i) {
    const unsigned char* p = &data[first + i * stride];
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[i] = *p; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        out[i] = u;
        break;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&out[i], p, 4); break;
      default: fail(at, "component type " + std::to_string(type) + " is no unsigned integer type");
    }
  }
}

}  // namespace vks
