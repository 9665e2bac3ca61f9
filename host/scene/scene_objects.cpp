// The scene format's objects (docs/scene-format.md): meshes, prototypes, polygons
// and saved radiosity solutions, with materials, deformations and transforms.
#include <glm/gtc/matrix_transform.hpp>

#include "scene/json_reader.h"
#include "scene/prototypes.h"

namespace vks {
namespace {

glm::mat4 read_transform(Obj& parent) {
  glm::mat4 m(1.0f);
  const json& steps = parent.at("transform");
  const std::string where = parent.sub("transform");
  if (!steps.is_array()) parent.fail(where, "expected a list of steps");
  for (size_t i = 0; i < steps.size(); ++i) {
    Obj s(steps[i], where + "/" + std::to_string(i), parent.file, "transform");
    glm::mat4 step(1.0f);
    if (s.j.size() != 1) s.fail(s.path, "a step has exactly one of scale, rotate, translate, matrix");
    if (s.has("scale")) {
      glm::vec3 k = s.at("scale").is_number() ? glm::vec3(float(s.number("scale"))) : s.vec3("scale");
      if (k.x == 0 || k.y == 0 || k.z == 0) s.fail(s.sub("scale"), "a scale of 0 flattens the object");
      step = glm::scale(glm::mat4(1.0f), k);
    } else if (s.has("rotate")) {
      Obj r(s.at("rotate"), s.sub("rotate"), s.file, "rotate");
      glm::vec3 axis = r.direction("axis");
      step = glm::rotate(glm::mat4(1.0f), glm::radians(float(r.number("degrees"))), axis);
      r.done();
    } else if (s.has("translate")) {
      step = glm::translate(glm::mat4(1.0f), s.vec3("translate"));
    } else if (s.has("matrix")) {
      auto v = s.numbers(s.at("matrix"), s.sub("matrix"), 16);  // row-major, as written
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) step[c][r] = float(v[size_t(r * 4 + c)]);
      if (std::abs(glm::determinant(step)) < 1e-12f) s.fail(s.sub("matrix"), "the matrix is singular");
    }
    s.done();
    m = step * m;  // steps apply in order: the first one first
  }
  return m;
}

std::vector<Deformation> read_deform(Obj& parent) {
  std::vector<Deformation> out;
  const json& steps = parent.at("deform");
  const std::string where = parent.sub("deform");
  if (!steps.is_array()) parent.fail(where, "expected a list of deformations");
  for (size_t i = 0; i < steps.size(); ++i) {
    Obj s(steps[i], where + "/" + std::to_string(i), parent.file, "deform");
    if (s.j.size() != 1) s.fail(s.path, "a deformation has exactly one of twist, taper, bend");
    for (auto [name, kind] : {std::pair{"twist", DeformKind::twist}, std::pair{"taper", DeformKind::taper},
                              std::pair{"bend", DeformKind::bend}})
      if (s.has(name)) out.push_back({kind, float(s.number(name))});
    s.done();
  }
  return out;
}

Mesh read_prototype(Obj& o) {
  Prototype p;
  p.kind = o.choice("prototype", kPrototypeNames);
  p.radius = o.number("radius", p.radius, 0, 1e30, true);
  p.height = o.number("height", p.height, 0, 1e30, true);
  if (o.has("radii")) {
    p.radii = o.vec2("radii");
    if (!(p.radii.x > 0 && p.radii.y > 0)) o.fail(o.sub("radii"), "radii must be positive");
  }
  if (o.has("size")) {
    p.size = o.at("size").is_number() ? glm::vec2(float(o.number("size"))) : o.vec2("size");
    if (!(p.size.x > 0 && p.size.y > 0)) o.fail(o.sub("size"), "sizes must be positive");
  }
  p.segments = default_segments(p.kind);
  const int min_around = p.kind == PrototypeKind::cube || p.kind == PrototypeKind::plane ? 1 : 3;
  const int min_along = p.kind == PrototypeKind::sphere || p.kind == PrototypeKind::torus ? 2 : 1;
  if (o.has("segments")) {
    const json& s = o.at("segments");
    if (s.is_array()) {
      if (s.size() != 2) o.fail(o.sub("segments"), "expected a number or two numbers");
      p.segments = {o.integer(s[0], o.sub("segments") + "/0", min_around),
                    o.integer(s[1], o.sub("segments") + "/1", std::min(min_along, min_around))};
    } else {
      p.segments.x = o.integer(s, o.sub("segments"), min_around);
    }
    if (p.kind == PrototypeKind::sphere && p.segments.y < 2)
      o.fail(o.sub("segments"), "a sphere needs 2 stacks or more");
    // A cube has six grids of segments^2 cells; everything else one grid.
    const double cells = p.kind == PrototypeKind::cube ? 6.0 * p.segments.x * p.segments.x
                                                       : double(p.segments.x) * std::max(p.segments.y, 1);
    if (cells > 16e6) o.fail(o.sub("segments"), "at most 16,000,000 cells (" + std::to_string(cells) + " asked for)");
  }
  p.caps = o.boolean("caps", true);
  return make_prototype(p);
}

Mesh read_polygons(Obj& o) {
  Mesh m;
  const json& polys = o.at("polygons");
  if (!polys.is_array() || polys.empty()) o.fail(o.sub("polygons"), "expected a list of polygons");
  for (size_t i = 0; i < polys.size(); ++i) {
    const std::string where = o.sub("polygons") + "/" + std::to_string(i);
    if (!polys[i].is_array() || polys[i].size() < 3) o.fail(where, "a polygon needs at least 3 vertices");
    std::vector<unsigned> poly;
    for (size_t k = 0; k < polys[i].size(); ++k) {
      poly.push_back(unsigned(m.positions.size()));
      m.positions.push_back(o.vec3(polys[i][k], where + "/" + std::to_string(k)));
    }
    add_polygon(m, poly);
  }
  return m;
}

// A solved radiosity mesh (`vkscan radiosity --save`): flat arrays of
// positions, vertex colors (displayed unlit, interpolated) and triangles.
Mesh read_radiosity_mesh(Obj& parent) {
  Obj o(parent.at("radiosity_mesh"), parent.sub("radiosity_mesh"), parent.file, "radiosity_mesh");
  auto floats = [&](const char* key) {
    const json& a = o.at(key);
    if (!a.is_array() || a.size() % 3) o.fail(o.sub(key), "expected a list of numbers, three per vertex");
    std::vector<float> v;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number()) o.fail(o.sub(key) + "/" + std::to_string(i), "expected a number");
      v.push_back(a[i].get<float>());
    }
    return v;
  };
  std::vector<float> pos = floats("positions"), col = floats("colors");
  if (pos.size() != col.size()) o.fail(o.sub("colors"), "one color per position");
  Mesh m;
  for (size_t i = 0; i < pos.size(); i += 3) {
    m.positions.push_back({pos[i], pos[i + 1], pos[i + 2]});
    m.colors.push_back({col[i], col[i + 1], col[i + 2]});
  }
  const json& t = o.at("triangles");
  if (!t.is_array() || t.size() % 3) o.fail(o.sub("triangles"), "expected vertex indices, three per triangle");
  for (size_t i = 0; i < t.size(); i += 3) {
    glm::uvec3 tri;
    for (int k = 0; k < 3; ++k) {
      const std::string where = o.sub("triangles") + "/" + std::to_string(i + k);
      tri[k] = unsigned(o.integer(t[i + k], where, 0));
      if (tri[k] >= m.positions.size()) o.fail(where, "vertex index out of range");
    }
    m.triangles.push_back(tri);
  }
  o.done();
  return m;
}

uint32_t material_index(Obj& o, const std::string& key, const std::vector<MaterialDef>& materials) {
  std::string name = o.string(key);
  for (size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return uint32_t(i);
  o.fail(o.sub(key), "unknown material '" + name + "'");
}

}  // namespace

Mesh read_object(Obj o, Scene& s, const std::filesystem::path& folder) {
  int kinds = int(o.has("mesh")) + int(o.has("prototype")) + int(o.has("polygons")) + int(o.has("radiosity_mesh"));
  if (kinds != 1) o.fail(o.path, "an object has exactly one of mesh, prototype, polygons, radiosity_mesh");
  std::optional<uint32_t> material;
  if (o.has("material")) material = material_index(o, "material", s.materials);
  Mesh m;
  if (o.has("mesh")) {
    std::filesystem::path file = o.string("mesh");
    if (file.is_relative()) file = folder / file;
    float crease = o.number("crease_angle", 40, 0, 180);
    try {
      if (file.extension() == ".gltf" || file.extension() == ".glb")  // geometry and materials only
        m = std::move(load_gltf(file.string(), s.materials, *s.textures).meshes.front());
      else if (file.extension() != ".obj" && assimp_reads(file.extension().string()))
        m = std::move(load_assimp(file.string(), s.materials, *s.textures, crease).meshes.front());
      else
        m = load_obj(file.string(), s.materials, material.value_or(0), crease, s.textures.get());
    } catch (const std::exception& e) {
      o.fail(o.sub("mesh"), e.what());
    }
  } else if (o.has("prototype")) {
    m = read_prototype(o);
  } else if (o.has("radiosity_mesh")) {
    m = read_radiosity_mesh(o);
  } else {
    m = read_polygons(o);
  }
  if (material) m.material = *material, m.tri_materials.clear();  // overrides the MTL's
  if (o.has("deform")) deform(m, read_deform(o));
  if (o.has("transform")) m.model = read_transform(o);
  if (o.has("shading")) m.shading = o.choice("shading", kShadingNames);
  m.cull = o.boolean("cull", true) && s.materials[m.material].m.two_sided == 0;
  if (o.has("name")) m.name = o.string("name");
  o.done();
  return m;
}

}  // namespace vks
