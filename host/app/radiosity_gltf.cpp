#include "app/radiosity_gltf.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

namespace vks {
namespace {

using json = nlohmann::ordered_json;

template <class T>
void append(std::vector<unsigned char>& bin, const std::vector<T>& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(v.data());
  bin.insert(bin.end(), p, p + v.size() * sizeof(T));
  while (bin.size() % 4) bin.push_back(0);  // the next view starts 4-byte aligned
}

std::string base64(const std::vector<unsigned char>& data) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    const uint32_t n = (uint32_t(data[i]) << 16) | (i + 1 < data.size() ? uint32_t(data[i + 1]) << 8 : 0u) |
                       (i + 2 < data.size() ? uint32_t(data[i + 2]) : 0u);
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < data.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < data.size() ? digits[n & 63] : '=';
  }
  return out;
}

// The camera as a glTF node: at the eye, its -z towards the target, +y up.
json camera_node(const Camera& c) {
  const glm::vec3 z = glm::normalize(c.eye - c.target), x = glm::normalize(glm::cross(c.up, z)), y = glm::cross(z, x);
  const glm::quat q = glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
  return {{"name", "camera"},
          {"camera", 0},
          {"translation", {c.eye.x, c.eye.y, c.eye.z}},
          {"rotation", {q.x, q.y, q.z, q.w}}};
}

json camera_of(const Camera& c, double aspect) {
  if (c.projection == Projection::parallel)
    return {{"type", "orthographic"},
            {"orthographic", {{"xmag", c.window.x / 2}, {"ymag", c.window.y / 2}, {"znear", c.near}, {"zfar", c.far}}}};
  return {{"type", "perspective"},
          {"perspective",
           {{"yfov", glm::radians(double(c.fovy))}, {"aspectRatio", aspect}, {"znear", c.near}, {"zfar", c.far}}}};
}

struct Corner {
  glm::vec3 p, c;
};

// The parts of `poly` where channel k is <= 1 and >= 1 (Sutherland-Hodgman
// against the plane c_k = 1; positions and colors both linear along an edge).
std::vector<std::vector<Corner>> split(const std::vector<Corner>& poly, int k) {
  std::vector<Corner> below, above;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Corner& a = poly[i];
    const Corner& b = poly[(i + 1) % poly.size()];
    const float fa = a.c[k] - 1, fb = b.c[k] - 1;
    if (fa <= 0) below.push_back(a);
    if (fa >= 0) above.push_back(a);
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
      const float t = fa / (fa - fb);
      Corner x{a.p + (b.p - a.p) * t, a.c + (b.c - a.c) * t};
      x.c[k] = 1;
      below.push_back(x), above.push_back(x);
    }
  }
  std::vector<std::vector<Corner>> out;
  for (auto* part : {&below, &above})
    if (part->size() >= 3) out.push_back(std::move(*part));
  return out;
}

}  // namespace

Mesh clamped_colors(const Mesh& m) {
  Mesh out;
  out.name = m.name;
  for (const glm::uvec3& t : m.triangles) {
    std::vector<std::vector<Corner>> pieces{
        {{m.positions[t.x], m.colors[t.x]}, {m.positions[t.y], m.colors[t.y]}, {m.positions[t.z], m.colors[t.z]}}};
    for (int k = 0; k < 3; ++k) {
      std::vector<std::vector<Corner>> next;
      for (const auto& piece : pieces)
        for (auto& part : split(piece, k)) next.push_back(std::move(part));
      pieces = std::move(next);
    }
    for (const auto& piece : pieces)
      for (size_t i = 1; i + 1 < piece.size(); ++i) {
        const uint32_t base = uint32_t(out.positions.size());
        for (size_t v : {size_t(0), i, i + 1}) {
          out.positions.push_back(piece[v].p);
          out.colors.push_back(glm::clamp(piece[v].c, 0.0f, 1.0f));
        }
        out.triangles.push_back({base, base + 1, base + 2});
      }
  }
  return out;
}

void save_gltf(const std::string& path, const Mesh& shown, const Camera& camera, double aspect) {
  const Mesh m = clamped_colors(shown);
  std::vector<float> pos, col;
  std::vector<uint32_t> idx;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : m.positions)
    pos.insert(pos.end(), {p.x, p.y, p.z}), lo = glm::min(lo, p), hi = glm::max(hi, p);
  for (const glm::vec3& c : m.colors) col.insert(col.end(), {c.x, c.y, c.z});
  for (const glm::uvec3& t : m.triangles) idx.insert(idx.end(), {t.x, t.y, t.z});
  std::vector<unsigned char> bin;
  append(bin, pos);
  const size_t col_at = bin.size();
  append(bin, col);
  const size_t idx_at = bin.size();
  append(bin, idx);
  const size_t vertices = m.positions.size();
  json j;
  j["asset"] = {{"version", "2.0"}, {"generator", "vkscan radiosity"}};
  j["extensionsUsed"] = {"KHR_materials_unlit"};
  j["scene"] = 0;
  j["scenes"] = {{{"nodes", {0, 1}}}};
  j["nodes"] = {{{"name", "radiosity"}, {"mesh", 0}}, camera_node(camera)};
  j["cameras"] = {camera_of(camera, aspect)};
  j["materials"] = {{{"name", "radiosity (unlit)"},
                     {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0}}},
                     {"extensions", {{"KHR_materials_unlit", json::object()}}}}};
  j["meshes"] = {
      {{"name", "radiosity"},
       {"primitives", {{{"attributes", {{"POSITION", 0}, {"COLOR_0", 1}}}, {"indices", 2}, {"material", 0}}}}}};
  j["accessors"] = {{{"bufferView", 0},
                     {"componentType", 5126},
                     {"count", vertices},
                     {"type", "VEC3"},
                     {"min", {lo.x, lo.y, lo.z}},
                     {"max", {hi.x, hi.y, hi.z}}},
                    {{"bufferView", 1}, {"componentType", 5126}, {"count", vertices}, {"type", "VEC3"}},
                    {{"bufferView", 2}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", pos.size() * 4}, {"target", 34962}},
                      {{"buffer", 0}, {"byteOffset", col_at}, {"byteLength", col.size() * 4}, {"target", 34962}},
                      {{"buffer", 0}, {"byteOffset", idx_at}, {"byteLength", idx.size() * 4}, {"target", 34963}}};
  const bool glb = std::filesystem::path(path).extension() == ".glb";
  j["buffers"] = {
      glb ? json{{"byteLength", bin.size()}}
          : json{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
  std::string text = j.dump();
  std::string out;
  if (glb) {
    while (text.size() % 4) text += ' ';  // the JSON chunk is padded with spaces
    auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67), u32(2), u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));  // "glTF", version, length
    u32(uint32_t(text.size())), u32(0x4E4F534A), out += text;                       // "JSON"
    u32(uint32_t(bin.size())), u32(0x004E4942);                                     // "BIN\0"
    out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
  } else {
    out = text + "\n";
  }
  const std::string temp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(temp, std::ios::binary);
    f.write(out.data(), std::streamsize(out.size()));
    if (!f.flush()) {
      std::remove(temp.c_str());
      throw std::runtime_error(path + ": cannot write file");
    }
  }
  std::filesystem::rename(temp, path);
}

}  // namespace vks
