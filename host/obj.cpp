// OBJ loading: tinyobjloader parses; a strict pass of our own runs first,
// because tinyobjloader reads malformed numbers as 0, silently drops faces
// with fewer than three vertices (shifting every later triangle id) and
// reports no line numbers.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <tiny_obj_loader.h>

#include "mesh.h"

namespace vks {
namespace {

struct ObjError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parse_real(std::string_view tok, double& v) {
  std::string s(tok);
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && !s.empty();
}

bool parse_index(std::string_view tok, long& v) {
  std::string s(tok);
  char* end = nullptr;
  errno = 0;
  v = std::strtol(s.c_str(), &end, 10);
  return end == s.c_str() + s.size() && !s.empty() && errno == 0;
}

// Resolves a 1-based (or negative, relative) OBJ index against `count` elements.
long resolve(long index, size_t count) { return index > 0 ? index - 1 : long(count) + index; }

// Checks every statement vkscan reads (v, vt, vn, f); others pass untouched.
void check_obj(const std::string& path, std::istream& in) {
  size_t counts[3] = {0, 0, 0};  // v, vt, vn
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    auto fail = [&](const std::string& why) {
      throw ObjError(path + ":" + std::to_string(number) + ": " + why);
    };
    auto tok = split(line);
    if (tok.empty() || tok[0][0] == '#') continue;
    if (tok[0] == "v" || tok[0] == "vt" || tok[0] == "vn") {
      size_t need = tok[0] == "vt" ? 1 : 3;
      if (tok.size() - 1 < need) fail("'" + std::string(tok[0]) + "' needs " + std::to_string(need) + " numbers");
      for (size_t i = 1; i < tok.size(); ++i) {
        double v;
        if (!parse_real(tok[i], v)) fail("'" + std::string(tok[i]) + "' is not a number");
        if (!std::isfinite(v)) fail("non-finite coordinate '" + std::string(tok[i]) + "'");
      }
      counts[tok[0] == "v" ? 0 : tok[0] == "vt" ? 1 : 2]++;
    } else if (tok[0] == "f") {
      if (tok.size() < 4)
        fail("a face needs at least 3 vertices, this one has " + std::to_string(tok.size() - 1));
      for (size_t i = 1; i < tok.size(); ++i) {
        std::string_view ref = tok[i];
        for (int k = 0; k < 3 && !ref.empty(); ++k) {
          size_t slash = ref.find('/');
          std::string_view part = ref.substr(0, slash);
          ref = slash == std::string_view::npos ? std::string_view() : ref.substr(slash + 1);
          if (part.empty() && k > 0) continue;  // "v//vn"
          long index;
          if (!parse_index(part, index) || index == 0)
            fail("bad vertex reference '" + std::string(tok[i]) + "'");
          long r = resolve(index, counts[k]);
          if (r < 0 || size_t(r) >= counts[k])
            fail("index " + std::to_string(index) + " in '" + std::string(tok[i]) +
                 "' is out of range (" + std::to_string(counts[k]) + " defined so far)");
        }
      }
    }
  }
}

}  // namespace

void fan(const std::vector<unsigned>& polygon, std::vector<glm::uvec3>& out) {
  for (size_t i = 1; i + 1 < polygon.size(); ++i)
    out.push_back({polygon[0], polygon[i], polygon[i + 1]});
}

Mesh load_obj(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open file");
  std::stringstream text;
  text << file.rdbuf();
  check_obj(path, text);
  text.clear();
  text.seekg(0);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  tinyobj::MaterialFileReader mtl(path.substr(0, path.find_last_of('/') + 1));
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &text, &mtl, false))
    throw std::runtime_error(path + ": " + (err.empty() ? "cannot parse" : err));

  Mesh mesh;
  mesh.name = path;
  for (size_t i = 0; i + 2 < attrib.vertices.size(); i += 3)
    mesh.positions.push_back({attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]});
  std::vector<unsigned> polygon;
  for (auto& shape : shapes) {
    size_t at = 0;
    for (unsigned n : shape.mesh.num_face_vertices) {
      polygon.clear();
      for (unsigned k = 0; k < n; ++k) polygon.push_back(unsigned(shape.mesh.indices[at + k].vertex_index));
      at += n;
      fan(polygon, mesh.triangles);
    }
  }
  if (mesh.triangles.empty()) throw std::runtime_error(path + ": no faces");
  return mesh;
}

}  // namespace vks
