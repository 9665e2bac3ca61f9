// OBJ loading: tinyobjloader parses; a strict pass of our own runs first,
// because tinyobjloader reads malformed numbers as 0, silently drops faces
// with fewer than three vertices (shifting every later triangle id) and
// reports no line numbers.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <map>
#include <tuple>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <tiny_obj_loader.h>

#include "scene/scene.h"
#include "scene/texture.h"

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

// Checks every statement vkscan reads (v, vt, vn, f, l, p); others pass
// untouched. Returns whether some vertex has a color (`v x y z r g b`).
bool check_obj(const std::string& path, std::istream& in) {
  size_t counts[3] = {0, 0, 0};  // v, vt, vn
  bool colors = false;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    auto fail = [&](const std::string& why) { throw ObjError(path + ":" + std::to_string(number) + ": " + why); };
    auto tok = split(line);
    if (tok.empty() || tok[0][0] == '#') continue;
    if (tok[0] == "v" || tok[0] == "vt" || tok[0] == "vn") {
      size_t need = tok[0] == "vt" ? 1 : 3;
      if (tok.size() - 1 < need) fail("'" + std::string(tok[0]) + "' needs " + std::to_string(need) + " numbers");
      for (size_t i = 1; i < tok.size(); ++i) {
        double v;
        // A char, not a one-character string: GCC 12 warns there (-Wrestrict, its bug 105329).
        if (!parse_real(tok[i], v)) fail('\'' + std::string(tok[i]) + "' is not a number");
        if (!std::isfinite(v)) fail("non-finite coordinate '" + std::string(tok[i]) + "'");
      }
      counts[tok[0] == "v" ? 0 : tok[0] == "vt" ? 1 : 2]++;
      colors |= tok[0] == "v" && tok.size() >= 7;
    } else if (tok[0] == "f" || tok[0] == "l" || tok[0] == "p") {
      const size_t need = tok[0] == "f" ? 3 : tok[0] == "l" ? 2 : 1;
      const char* what = tok[0] == "f" ? "a face" : tok[0] == "l" ? "a line" : "a point element";
      if (tok.size() < need + 1)
        fail(std::string(what) + " needs at least " + std::to_string(need) + " vertices, this one has " +
             std::to_string(tok.size() - 1));
      for (size_t i = 1; i < tok.size(); ++i) {
        std::string_view ref = tok[i];
        // tinyobj reads a reference ending in '/' on into the next one ("2/2/ 3" is normal 3).
        if (ref.back() == '/') fail("bad vertex reference '" + std::string(tok[i]) + "' (ends in '/')");
        for (int k = 0; k < 3 && !ref.empty(); ++k) {
          size_t slash = ref.find('/');
          std::string_view part = ref.substr(0, slash);
          ref = slash == std::string_view::npos ? std::string_view() : ref.substr(slash + 1);
          if (part.empty() && k > 0) continue;  // "v//vn"
          long index;
          if (!parse_index(part, index) || index == 0) fail("bad vertex reference '" + std::string(tok[i]) + "'");
          long r = resolve(index, counts[k]);
          if (r < 0 || size_t(r) >= counts[k])
            fail("index " + std::to_string(index) + " in '" + std::string(tok[i]) + "' is out of range (" +
                 std::to_string(counts[k]) + " defined so far)");
        }
      }
    }
  }
  return colors;
}

// The file as UTF-8: a UTF-16 file (by its byte order mark) converted, a
// UTF-8 byte order mark dropped.
std::string utf8_of(const std::string& bytes) {
  auto at = [&](size_t i) { return (unsigned char)bytes[i]; };
  if (bytes.size() >= 3 && at(0) == 0xEF && at(1) == 0xBB && at(2) == 0xBF) return bytes.substr(3);
  if (bytes.size() < 2 || !((at(0) == 0xFE && at(1) == 0xFF) || (at(0) == 0xFF && at(1) == 0xFE))) return bytes;
  const bool big = at(0) == 0xFE;
  std::string out;
  for (size_t i = 2; i + 1 < bytes.size(); i += 2) {
    uint32_t c = big ? (at(i) << 8 | at(i + 1)) : (at(i + 1) << 8 | at(i));
    if (c >= 0xD800 && c < 0xDC00 && i + 3 < bytes.size()) {  // a surrogate pair
      uint32_t lo = big ? (at(i + 2) << 8 | at(i + 3)) : (at(i + 3) << 8 | at(i + 2));
      c = 0x10000 + ((c - 0xD800) << 10) + (lo - 0xDC00), i += 2;
    }
    if (c < 0x80)
      out += char(c);
    else if (c < 0x800)
      out += char(0xC0 | c >> 6), out += char(0x80 | (c & 63));
    else if (c < 0x10000)
      out += char(0xE0 | c >> 12), out += char(0x80 | (c >> 6 & 63)), out += char(0x80 | (c & 63));
    else
      out += char(0xF0 | c >> 18), out += char(0x80 | (c >> 12 & 63)), out += char(0x80 | (c >> 6 & 63)),
          out += char(0x80 | (c & 63));
  }
  return out;
}

}  // namespace

namespace {

float max3(const float* v) { return std::max({v[0], v[1], v[2], 0.0f}); }

// A texture an MTL statement names; a file that is missing or cannot be decoded
// is a warning, not an error: models are often passed around without their maps.
uint32_t mtl_texture(const std::string& folder, std::string name, const char* statement, TextureKind kind,
                     TextureSet* textures) {
  if (name.empty() || !textures) return 0;
  std::replace(name.begin(), name.end(), '\\', '/');  // files written on Windows say .\\tex.jpg
  try {
    return add_texture(*textures, folder + name, kind, TEX_ADDRESS_REPEAT);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "vkscan: warning: %s %s: %s; drawn without it\n", statement, name.c_str(), e.what());
    return 0;
  }
}

MaterialDef from_mtl(const tinyobj::material_t& t, const std::string& folder, TextureSet* textures) {
  MaterialDef d;
  d.name = t.name;
  Material& m = d.m;
  m = FrameSettings::default_material();
  m.ka = std::min(max3(t.ambient), 1.0f);
  m.kd = max3(t.diffuse);
  m.ks = max3(t.specular);
  if (m.kd > 0) m.odr = t.diffuse[0] / m.kd, m.odg = t.diffuse[1] / m.kd, m.odb = t.diffuse[2] / m.kd;
  if (m.ks > 0) m.osr = t.specular[0] / m.ks, m.osg = t.specular[1] / m.ks, m.osb = t.specular[2] / m.ks;
  m.oe = std::max(t.shininess, 0.0f);
  d.emission = {t.emission[0], t.emission[1], t.emission[2]};
  // map_Kd replaces Od (Kd's strength stays in kd); map_bump / bump is a height map.
  m.texture = mtl_texture(folder, t.diffuse_texname, "map_Kd", TextureKind::color, textures);
  m.bump = mtl_texture(folder, t.bump_texname, "map_bump", TextureKind::height, textures);
  if (m.bump) m.bump_scale = t.bump_texopt.bump_multiplier * 0.01f;
  return d;
}

}  // namespace

Mesh load_obj(const std::string& path, std::vector<MaterialDef>& materials, uint32_t fallback, float crease_degrees,
              TextureSet* textures) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open file");
  std::stringstream raw;
  raw << file.rdbuf();
  std::stringstream text(utf8_of(raw.str()));
  const bool file_colors = check_obj(path, text);
  text.clear();
  text.seekg(0);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> mtl;
  std::string warn, err;
  const std::string folder = path.substr(0, path.find_last_of('/') + 1);
  tinyobj::MaterialFileReader reader(folder);
  if (!tinyobj::LoadObj(&attrib, &shapes, &mtl, &warn, &err, &text, &reader, false))
    throw std::runtime_error(path + ": " + (err.empty() ? "cannot parse" : err));

  const uint32_t first = uint32_t(materials.size());
  for (auto& t : mtl) materials.push_back(from_mtl(t, folder, textures));

  // One vertex per distinct (position, normal, texture coordinate) of the file;
  // if any corner lacks a normal, all are computed instead.
  bool file_normals = !attrib.normals.empty();
  const bool file_uvs = !attrib.texcoords.empty();
  for (auto& shape : shapes)
    for (auto& idx : shape.mesh.indices) file_normals &= idx.normal_index >= 0;

  Mesh mesh;
  mesh.name = path;
  std::map<std::tuple<int, int, int>, unsigned> vertex_of;
  std::vector<unsigned> polygon;
  auto vertex = [&](const tinyobj::index_t& idx) {
    const int normal = file_normals ? idx.normal_index : -1;
    const int uv = file_uvs ? idx.texcoord_index : -1;
    // A backstop behind check_obj: tinyobj's reading of a reference must land inside the arrays.
    auto outside = [](int i, size_t n, size_t per) { return i >= 0 && size_t(i) >= n / per; };
    if (idx.vertex_index < 0 || outside(idx.vertex_index, attrib.vertices.size(), 3) ||
        outside(normal, attrib.normals.size(), 3) || outside(uv, attrib.texcoords.size(), 2))
      throw std::runtime_error(path + ": a vertex reference is out of range");
    auto [it, fresh] = vertex_of.try_emplace({idx.vertex_index, normal, uv}, unsigned(mesh.positions.size()));
    if (fresh) {
      const float* v = &attrib.vertices[3 * size_t(idx.vertex_index)];
      mesh.positions.push_back({v[0], v[1], v[2]});
      if (file_colors) {  // display values, as a scan's bytes (tinyobj gives white where a vertex has none)
        const float* c = &attrib.colors[3 * size_t(idx.vertex_index)];
        mesh.vertex_od.push_back({srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2])});
      }
      if (file_normals) {
        glm::vec3 nn(0.0f);
        if (normal >= 0)
          nn = glm::vec3(attrib.normals[3 * size_t(normal)], attrib.normals[3 * size_t(normal) + 1],
                         attrib.normals[3 * size_t(normal) + 2]);
        float len = glm::length(nn);
        mesh.normals.push_back(len > 0 ? nn / len : nn);
      }
      if (file_uvs) {  // OBJ's v points up the image; vkscan's t points down
        const float* vt = uv >= 0 ? &attrib.texcoords[2 * size_t(uv)] : nullptr;
        mesh.uvs.push_back(vt ? glm::vec2(vt[0], 1.0f - vt[1]) : glm::vec2(0.0f));
      }
    }
    return it->second;
  };
  for (auto& shape : shapes) {
    // Line and point elements become the mesh's line and point primitives.
    size_t li = 0;
    for (int n : shape.lines.num_line_vertices) {
      for (int k = 0; k + 1 < n; ++k)
        mesh.lines.push_back({vertex(shape.lines.indices[li + k]), vertex(shape.lines.indices[li + k + 1])});
      li += size_t(n);
    }
    for (const tinyobj::index_t& idx : shape.points.indices) mesh.points.push_back(vertex(idx));
    size_t at = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const unsigned n = shape.mesh.num_face_vertices[f];
      polygon.clear();
      for (unsigned k = 0; k < n; ++k) polygon.push_back(vertex(shape.mesh.indices[at + k]));
      at += n;
      const int id = shape.mesh.material_ids.empty() ? -1 : shape.mesh.material_ids[f];
      const uint32_t material = id >= 0 ? first + uint32_t(id) : fallback;
      for (unsigned k = 2; k < n; ++k) mesh.tri_materials.push_back(material);
      add_polygon(mesh, polygon);
    }
  }
  if (mesh.triangles.empty() && mesh.lines.empty() && mesh.points.empty()) {  // a point cloud: every vertex a point
    for (size_t i = 0; i < attrib.vertices.size() / 3; ++i) mesh.points.push_back(vertex({int(i), -1, -1}));
  }
  if (mesh.points.empty() && mesh.triangles.empty() && mesh.lines.empty())
    throw std::runtime_error(path + ": nothing to draw (no vertices)");
  if (!file_normals && !mesh.triangles.empty()) compute_normals(mesh, crease_degrees);  // points need none
  return mesh;
}

}  // namespace vks
