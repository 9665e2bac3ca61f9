// The JSON scene format (SCENE_FORMAT.md) read with nlohmann-json. Every
// value is checked where it is read, and every object's unread keys are
// reported, each error naming the file and the JSON path of the value.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "prototypes.h"
#include "scene.h"

namespace vks {
namespace {

using json = nlohmann::json;

// A JSON object being read: which keys were read, so that the rest can be
// reported as unknown, and where it is, for messages.
struct Obj {
  const json& j;
  std::string path;
  const std::string& file;
  std::set<std::string> read;

  Obj(const json& value, std::string where, const std::string& f) : j(value), path(std::move(where)), file(f) {
    if (!j.is_object()) fail(path, "expected an object");
  }
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw std::runtime_error(file + ": " + (where.empty() ? "/" : where) + ": " + why);
  }
  bool has(const std::string& key) {
    read.insert(key);
    return j.contains(key);
  }
  const json& at(const std::string& key) {
    read.insert(key);
    if (!j.contains(key)) fail(path, "missing key '" + key + "'");
    return j.at(key);
  }
  std::string sub(const std::string& key) const { return path + "/" + key; }
  void done() const {
    for (auto& [key, value] : j.items())
      if (!read.count(key)) fail(sub(key), "unknown key");
  }

  double number(const std::string& key) {
    const json& v = at(key);
    if (!v.is_number()) fail(sub(key), "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(sub(key), "expected a finite number");
    return d;
  }
  // A number in [lo, hi] (or (lo, hi] when lo_open), or `fallback` when absent.
  float number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false) {
    if (!has(key)) return float(fallback);
    double d = number(key);
    if (d < lo || d > hi || (lo_open && d == lo)) {
      std::ostringstream range;
      range << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail(sub(key), std::to_string(d) + " is outside " + range.str());
    }
    return float(d);
  }
  int integer(const json& v, const std::string& where, int lo) const {
    if (!v.is_number_integer()) fail(where, "expected an integer");
    long long n = v.get<long long>();
    if (n < lo || n > 1 << 24) fail(where, std::to_string(n) + " must be at least " + std::to_string(lo));
    return int(n);
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    if (!at(key).is_boolean()) fail(sub(key), "expected true or false");
    return at(key).get<bool>();
  }
  std::string string(const std::string& key) {
    if (!at(key).is_string()) fail(sub(key), "expected a string");
    return at(key).get<std::string>();
  }
  // One of `names`, as its index.
  int choice(const std::string& key, std::initializer_list<const char*> names) {
    std::string s = string(key), list;
    int i = 0;
    for (const char* n : names) {
      if (s == n) return i;
      list += std::string(i++ ? ", " : "") + n;
    }
    fail(sub(key), "'" + s + "' is not one of " + list);
  }
  std::vector<double> numbers(const json& v, const std::string& where, size_t n) const {
    if (!v.is_array() || v.size() != n) fail(where, "expected an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        fail(where + "/" + std::to_string(i), "expected a finite number");
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  glm::vec3 vec3(const json& v, const std::string& where) const {
    auto d = numbers(v, where, 3);
    return glm::vec3(d[0], d[1], d[2]);
  }
  glm::vec3 vec3(const std::string& key) { return vec3(at(key), sub(key)); }
  glm::vec3 direction(const std::string& key) {
    glm::vec3 d = vec3(key);
    if (glm::length(d) == 0.0f) fail(sub(key), "a direction must not have zero length");
    return glm::normalize(d);
  }
  glm::vec2 vec2(const std::string& key) {
    auto d = numbers(at(key), sub(key), 2);
    return glm::vec2(d[0], d[1]);
  }
  // A linear RGB color: a single number means grey; no negative channels.
  glm::vec3 color(const std::string& key, glm::vec3 fallback) {
    if (!has(key)) return fallback;
    glm::vec3 c = at(key).is_number() ? glm::vec3(float(number(key))) : vec3(key);
    if (c.x < 0 || c.y < 0 || c.z < 0) fail(sub(key), "color channels must not be negative");
    return c;
  }
};

void read_camera(Obj o, CameraSpec& c) {
  if (o.has("eye")) c.eye = o.vec3("eye");
  if (o.has("target")) c.target = o.vec3("target");
  if (o.has("up")) c.up = o.direction("up");
  if (o.has("projection"))
    c.projection = o.choice("projection", {"perspective", "parallel"}) ? Projection::parallel : Projection::perspective;
  if (o.has("fovy")) c.fovy = o.number("fovy", 45, 0, 180, true);
  if (c.fovy && *c.fovy >= 180.0f) o.fail(o.sub("fovy"), "must be less than 180");
  if (o.has("window")) {
    c.window = o.vec2("window");
    if (c.window->x <= 0 || c.window->y <= 0) o.fail(o.sub("window"), "width and height must be positive");
  }
  if (o.has("near")) c.near = o.number("near", 0.1, 0, 1e30, true);
  if (o.has("far")) c.far = o.number("far", 100, 0, 1e30, true);
  if (c.near && c.far && !(*c.near < *c.far)) o.fail(o.sub("far"), "far must be greater than near");
  o.done();
}

void read_render(Obj o, Scene& s) {
  if (o.has("shading")) s.shading = Shading(o.choice("shading", {"flat", "gouraud", "phong"}));
  s.shadows.enabled = o.boolean("shadows", s.shadows.enabled);
  if (o.has("shadow_resolution")) {
    s.shadows.resolution = o.integer(o.at("shadow_resolution"), o.sub("shadow_resolution"), 16);
    if (s.shadows.resolution > 8192) o.fail(o.sub("shadow_resolution"), "at most 8192");
  }
  if (o.has("shadow_bias")) {
    glm::vec2 b = o.vec2("shadow_bias");
    if (b.x < 0 || b.y < 0) o.fail(o.sub("shadow_bias"), "[constant, slope] in texels, not negative");
    s.shadows.bias_constant = b.x, s.shadows.bias_slope = b.y;
  }
  if (o.has("shadow_pcf")) {
    s.shadows.pcf = o.integer(o.at("shadow_pcf"), o.sub("shadow_pcf"), 0);
    if (s.shadows.pcf > 8) o.fail(o.sub("shadow_pcf"), "at most 8");
  }
  if (o.has("wireframe")) s.wireframe = Wireframe(o.choice("wireframe", {"off", "lines", "hidden", "overlay"}));
  s.line_color = o.color("line_color", s.line_color);
  if (o.has("line_width")) s.line_width = o.integer(o.at("line_width"), o.sub("line_width"), 1);
  if (s.line_width > 64) o.fail(o.sub("line_width"), "at most 64 pixels");
  if (o.has("cull")) s.cull = o.choice("cull", {"back", "none"}) ? Cull::none : Cull::back;
  s.exposure = o.number("exposure", 0, -50, 50);
  if (o.has("tonemap")) s.tonemap = o.choice("tonemap", {"clamp", "reinhard"}) ? TONEMAP_REINHARD : TONEMAP_CLAMP;
  o.done();
}

MaterialDef read_material(Obj o, const std::string& name) {
  MaterialDef d;
  d.name = name;
  Material& m = d.m;
  m = FrameSettings::default_material();
  // Out of [0, 1] is physically odd, not impossible: material_warnings() says so.
  m.ka = o.number("ka", m.ka, -1e6, 1e6);
  m.kd = o.number("kd", m.kd, -1e6, 1e6);
  m.ks = o.number("ks", m.ks, -1e6, 1e6);
  glm::vec3 od = o.color("Od", {m.odr, m.odg, m.odb}), os = o.color("Os", {m.osr, m.osg, m.osb});
  m.odr = od.x, m.odg = od.y, m.odb = od.z;
  m.osr = os.x, m.osg = os.y, m.osb = os.z;
  m.oe = o.number("Oe", m.oe, 0, 1e6);
  m.two_sided = o.boolean("two_sided", false) ? 1u : 0u;
  d.emission = o.color("emission", d.emission);
  if (o.has("reflectance")) d.reflectance = o.color("reflectance", {});
  for (const char* later : {"texture", "bump", "procedural"})
    if (o.has(later)) o.fail(o.sub(later), "texture, bump and procedural maps are not supported yet");
  o.done();
  return d;
}

Light read_light(Obj o) {
  const int type = o.choice("type", {"ambient", "directional", "point", "spot"});
  Light l{};
  l.type = uint(type);
  glm::vec3 i = o.color("intensity", glm::vec3(1.0f));
  l.r = i.x, l.g = i.y, l.b = i.z;
  l.c1 = 1.0f;
  if (type == LIGHT_DIRECTIONAL || type == LIGHT_SPOT) {
    glm::vec3 d = o.direction("direction");
    l.dx = d.x, l.dy = d.y, l.dz = d.z;
  }
  if (type == LIGHT_POINT || type == LIGHT_SPOT) {
    glm::vec3 p = o.vec3("position");
    l.px = p.x, l.py = p.y, l.pz = p.z;
    if (o.has("attenuation")) {
      glm::vec2 a = o.vec2("attenuation");
      if (a.x < 1.0f || a.y < 0.0f) o.fail(o.sub("attenuation"), "needs C1 >= 1 and C2 >= 0 (seed 18.1.1)");
      l.c1 = a.x, l.c2 = a.y;
    }
  }
  l.shadow_maps = type != LIGHT_AMBIENT && o.boolean("shadows", true) ? 1u : 0u;  // asks for shadows
  if (type == LIGHT_SPOT) {
    if (!o.has("spread")) o.fail(o.path, "a spot light needs 'spread' (degrees, (0, 90])");
    l.cos_spread = std::cos(glm::radians(o.number("spread", 0, 0, 90, true)));
    l.concentration = o.number("concentration", 0, 0, 1e6);
  }
  o.done();  // a key the type does not use (a point light's "direction", say) is unknown
  return l;
}

glm::mat4 read_transform(Obj& parent) {
  glm::mat4 m(1.0f);
  const json& steps = parent.at("transform");
  const std::string where = parent.sub("transform");
  if (!steps.is_array()) parent.fail(where, "expected a list of steps");
  for (size_t i = 0; i < steps.size(); ++i) {
    Obj s(steps[i], where + "/" + std::to_string(i), parent.file);
    glm::mat4 step(1.0f);
    if (s.j.size() != 1) s.fail(s.path, "a step has exactly one of scale, rotate, translate, matrix");
    if (s.has("scale")) {
      glm::vec3 k = s.at("scale").is_number() ? glm::vec3(float(s.number("scale"))) : s.vec3("scale");
      if (k.x == 0 || k.y == 0 || k.z == 0) s.fail(s.sub("scale"), "a scale of 0 flattens the object");
      step = glm::scale(glm::mat4(1.0f), k);
    } else if (s.has("rotate")) {
      Obj r(s.at("rotate"), s.sub("rotate"), s.file);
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
    Obj s(steps[i], where + "/" + std::to_string(i), parent.file);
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
  p.kind = PrototypeKind(o.choice("prototype", {"cube", "sphere", "cylinder", "cone", "torus", "plane"}));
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
    if (p.kind == PrototypeKind::sphere && p.segments.y < 2) o.fail(o.sub("segments"), "a sphere needs 2 stacks or more");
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
  Obj o(parent.at("radiosity_mesh"), parent.sub("radiosity_mesh"), parent.file);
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
      m = load_obj(file.string(), s.materials, material.value_or(0), crease);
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
  if (o.has("shading")) m.shading = Shading(o.choice("shading", {"flat", "gouraud", "phong"}));
  m.cull = o.boolean("cull", true) && s.materials[m.material].m.two_sided == 0;
  if (o.has("name")) m.name = o.string("name");
  o.done();
  return m;
}

void read_radiosity(Obj o, RadiositySettings& r) {
  r.max_patch_area = o.number("max_patch_area", r.max_patch_area, 0, 1e30, true);
  if (o.has("hemicube")) {
    r.hemicube = o.integer(o.at("hemicube"), o.sub("hemicube"), 2);
    if (r.hemicube % 2) o.fail(o.sub("hemicube"), "the hemicube resolution must be even");
  }
  if (o.has("solver")) r.solver = o.choice("solver", {"shooting", "gauss-seidel"}) ? "gauss-seidel" : "shooting";
  r.tolerance = o.number("tolerance", r.tolerance, 0, 1, true);
  o.done();
}

// "FILE:LINE:COL: syntax error: ..." from nlohmann's byte offset.
[[noreturn]] void syntax_error(const std::string& file, const std::string& text, const json::parse_error& e) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) text[i] == '\n' ? (++line, col = 1) : ++col;
  std::string what = e.what();
  size_t cut = what.find(": ", what.find("parse error"));
  throw std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
                           (cut == std::string::npos ? what : what.substr(cut + 2)));
}

}  // namespace

Scene load_scene_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    syntax_error(path, text, e);
  }
  Scene s;
  s.path = path;
  Obj root(doc, "", path);
  if (root.has("camera")) read_camera(Obj(root.at("camera"), "/camera", path), s.camera);
  if (root.has("image")) {
    Obj im(root.at("image"), "/image", path);
    if (im.has("width")) s.width = im.integer(im.at("width"), "/image/width", 1);
    if (im.has("height")) s.height = im.integer(im.at("height"), "/image/height", 1);
    s.background = im.color("background", s.background);
    im.done();
  }
  if (root.has("render")) read_render(Obj(root.at("render"), "/render", path), s);
  if (root.has("materials")) {
    Obj mats(root.at("materials"), "/materials", path);
    for (auto& [name, value] : mats.j.items()) {
      mats.read.insert(name);
      if (name == "default") mats.fail(mats.sub(name), "'default' is the built-in material's name");
      s.materials.push_back(read_material(Obj(value, mats.sub(name), path), name));
    }
  }
  if (root.has("lights")) {
    const json& lights = root.at("lights");
    if (!lights.is_array()) root.fail("/lights", "expected a list of lights");
    for (size_t i = 0; i < lights.size(); ++i)
      s.lights.push_back(read_light(Obj(lights[i], "/lights/" + std::to_string(i), path)));
  }
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const json& objects = root.at("objects");
  if (!objects.is_array() || objects.empty()) root.fail("/objects", "expected a list of objects");
  for (size_t i = 0; i < objects.size(); ++i)
    s.meshes.push_back(read_object(Obj(objects[i], "/objects/" + std::to_string(i), path), s, folder));
  if (root.has("radiosity")) read_radiosity(Obj(root.at("radiosity"), "/radiosity", path), s.radiosity);
  root.done();
  return s;
}

}  // namespace vks
