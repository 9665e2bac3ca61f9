// The JSON scene format (docs/scene-format.md) read with nlohmann-json. Every
// value is checked where it is read, and every object's unread keys are
// reported, each error naming the file and the JSON path of the value.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "scene/json_reader.h"

namespace vks {
namespace {

void read_camera(Obj o, CameraSpec& c) {
  if (o.has("eye")) c.eye = o.vec3("eye");
  if (o.has("target")) c.target = o.vec3("target");
  if (o.has("up")) c.up = o.direction("up");
  if (o.has("projection")) c.projection = o.choice("projection", kProjectionNames);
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
  if (o.has("shading")) s.shading = o.choice("shading", kShadingNames);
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
  if (o.has("wireframe")) s.wireframe = o.choice("wireframe", kWireframeNames);
  s.line_color = o.color("line_color", s.line_color);
  if (o.has("line_width")) s.line_width = o.integer(o.at("line_width"), o.sub("line_width"), 1);
  if (s.line_width > 64) o.fail(o.sub("line_width"), "at most 64 pixels");
  if (o.has("point_size")) s.point_size = o.integer(o.at("point_size"), o.sub("point_size"), 1);
  if (s.point_size > 64) o.fail(o.sub("point_size"), "at most 64 pixels");
  if (o.has("point_shape")) s.point_shape = o.choice("point_shape", kPointShapeNames);
  if (o.has("cull")) s.cull = o.choice("cull", kCullNames);
  s.exposure = o.number("exposure", 0, -50, 50);
  if (o.has("texture_filter")) s.max_anisotropy = o.choice("texture_filter", kTextureFilterNames);
  if (o.has("tonemap")) s.tonemap = o.choice("tonemap", kTonemapNames);
  o.done();
}

// A map: "file.png" or {"map": "file.png", "address": "repeat" | "clamp", ...};
// returns 1 + its texture index.
uint32_t read_map(Obj& o, const std::string& key, TextureKind kind, Scene& s, const std::filesystem::path& folder,
                  float* scale) {
  const json& v = o.at(key);
  std::string file;
  uint address = TEX_ADDRESS_REPEAT;
  if (v.is_string()) {
    file = v.get<std::string>();
  } else {
    Obj m(v, o.sub(key), o.file, "map");
    file = m.string("map");
    if (m.has("address")) address = m.choice("address", kAddressNames);
    if (scale) *scale = m.number("scale", *scale, -1e6, 1e6);
    m.done();
  }
  std::filesystem::path path = file;
  if (path.is_relative()) path = folder / path;
  try {
    return add_texture(*s.textures, path.string(), kind, address);
  } catch (const std::runtime_error& e) {
    o.fail(o.sub(key), e.what());
  }
}

// {"type": "wood" | "marble" | "checker", "scale", "color", "turbulence"}: Od
// is the first color, `color` the second (rings, veins, the other squares).
void read_procedural(Obj o, Material& m) {
  m.procedural = o.choice("type", kProceduralNames);
  m.proc_scale = o.number("scale", 1, 0, 1e6, true);
  const glm::vec3 od(m.odr, m.odg, m.odb);
  const glm::vec3 second = m.procedural == PROC_WOOD     ? od * 0.45f
                           : m.procedural == PROC_MARBLE ? glm::vec3(0.15f, 0.15f, 0.2f)
                                                         : glm::vec3(0.1f);
  glm::vec3 c = o.color("color", second);
  m.od2r = c.x, m.od2g = c.y, m.od2b = c.z;
  m.turbulence =
      m.procedural == PROC_CHECKER ? 0.0f : o.number("turbulence", m.procedural == PROC_WOOD ? 0.15 : 1.0, 0, 100);
  o.done();
}

MaterialDef read_material(Obj o, const std::string& name, Scene& scene, const std::filesystem::path& folder) {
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
  if (o.has("texture") && o.has("procedural"))
    o.fail(o.sub("procedural"), "texture and procedural both replace Od: give one");
  if (o.has("texture")) m.texture = read_map(o, "texture", TextureKind::color, scene, folder, nullptr);
  if (o.has("bump")) m.bump = read_map(o, "bump", TextureKind::height, scene, folder, &m.bump_scale);
  if (o.has("procedural")) read_procedural(Obj(o.at("procedural"), o.sub("procedural"), o.file, "procedural"), m);
  if (o.has("uv_scale")) {
    glm::vec2 t = o.at("uv_scale").is_number() ? glm::vec2(float(o.number("uv_scale"))) : o.vec2("uv_scale");
    if (!(t.x > 0 && t.y > 0)) o.fail(o.sub("uv_scale"), "must be positive");
    m.uv_scale_s = t.x, m.uv_scale_t = t.y;
  }
  o.done();
  return d;
}

Light read_light(Obj o) {
  const uint type = o.choice("type", kLightNames);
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
      if (a.x < 1.0f || a.y < 0.0f) o.fail(o.sub("attenuation"), "needs C1 >= 1 and C2 >= 0 (textbook 18.1.1)");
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

void read_radiosity(Obj o, RadiositySettings& r) {
  r.max_patch_area = o.number("max_patch_area", r.max_patch_area, 0, 1e30, true);
  if (o.has("hemicube")) {
    r.hemicube = o.integer(o.at("hemicube"), o.sub("hemicube"), 2);
    if (r.hemicube % 2) o.fail(o.sub("hemicube"), "the hemicube resolution must be even");
  }
  if (o.has("hemicube_points")) {
    r.hemicube_points = o.integer(o.at("hemicube_points"), o.sub("hemicube_points"), 1);
    if (r.hemicube_points > 16) o.fail(o.sub("hemicube_points"), "at most 16 (16 x 16 hemicubes per patch)");
  }
  if (o.has("solver")) r.solver = o.choice("solver", kSolverNames);
  if (o.has("form_factors")) r.form_factors = o.choice("form_factors", kFormFactorNames);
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
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  Obj root(doc, "", path, "scene");
  if (root.has("camera")) read_camera(Obj(root.at("camera"), "/camera", path, "camera"), s.camera);
  if (root.has("image")) {
    Obj im(root.at("image"), "/image", path, "image");
    if (im.has("width")) s.width = im.integer(im.at("width"), "/image/width", 1);
    if (im.has("height")) s.height = im.integer(im.at("height"), "/image/height", 1);
    s.background = im.color("background", s.background);
    im.done();
  }
  if (root.has("render")) read_render(Obj(root.at("render"), "/render", path, "render"), s);
  if (root.has("materials")) {
    Obj mats(root.at("materials"), "/materials", path, nullptr);
    for (auto& [name, value] : mats.j.items()) {
      mats.read.insert(name);
      if (name == "default") mats.fail(mats.sub(name), "'default' is the built-in material's name");
      s.materials.push_back(read_material(Obj(value, mats.sub(name), path, "material"), name, s, folder));
    }
  }
  if (root.has("lights")) {
    const json& lights = root.at("lights");
    if (!lights.is_array()) root.fail("/lights", "expected a list of lights");
    for (size_t i = 0; i < lights.size(); ++i)
      s.lights.push_back(read_light(Obj(lights[i], "/lights/" + std::to_string(i), path, "light")));
  }
  const json& objects = root.at("objects");
  if (!objects.is_array() || objects.empty()) root.fail("/objects", "expected a list of objects");
  for (size_t i = 0; i < objects.size(); ++i)
    s.meshes.push_back(read_object(Obj(objects[i], "/objects/" + std::to_string(i), path, "object"), s, folder));
  if (root.has("animation"))
    s.animations.push_back(read_animation(Obj(root.at("animation"), "/animation", path, "animation"), s));
  if (root.has("radiosity")) read_radiosity(Obj(root.at("radiosity"), "/radiosity", path, "radiosity"), s.radiosity);
  root.done();
  return s;
}

namespace {
json parse_text(const std::string& text, const std::string& what) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    syntax_error(what, text, e);
  }
  return {};
}
}  // namespace

MaterialDef material_from_json(const std::string& text, const std::string& what, Scene& scene) {
  const json doc = parse_text(text, what);
  return read_material(Obj(doc, "", what, "material"), what, scene, std::filesystem::path());
}

Light light_from_json(const std::string& text, const std::string& what) {
  const json doc = parse_text(text, what);
  return read_light(Obj(doc, "", what, "light"));
}

}  // namespace vks
