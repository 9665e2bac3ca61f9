// glTF 2.0 (.gltf, .glb) through Debian's tinygltf: the default scene's node
// tree flattened into one mesh in the file's coordinates, its materials mapped
// onto the textbook's Phong model, points and lines as the mesh's line
// primitives, KHR_lights_punctual lights and the cameras.
// Every message names the file and the glTF JSON path of what is wrong.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "scene/gltf_accessors.h"
#include "scene/gltf_animation.h"
#include "scene/scene.h"

namespace vks {
namespace {

glm::mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 d = glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
    return glm::mat4(d);
  }
  glm::mat4 t(1.0f), r(1.0f), s(1.0f);
  if (n.translation.size() == 3) t = glm::translate(t, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    r = glm::mat4_cast(
        glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
  if (n.scale.size() == 3) s = glm::scale(s, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
  return t * r * s;
}

// glTF's metallic-roughness material on the textbook's model (documented in docs/rendering.md).
MaterialDef phong_from_pbr(const tinygltf::Material& g, uint32_t texture) {
  MaterialDef d;
  d.name = g.name;
  Material& m = d.m;
  m = FrameSettings::default_material();
  const auto& pbr = g.pbrMetallicRoughness;
  const float metal = float(pbr.metallicFactor), rough = float(pbr.roughnessFactor);
  m.odr = float(pbr.baseColorFactor[0]), m.odg = float(pbr.baseColorFactor[1]), m.odb = float(pbr.baseColorFactor[2]);
  m.ks = (0.04f + 0.46f * metal) * (1.0f - rough);
  m.kd = 1.0f - m.ks;
  m.ka = m.kd;
  const float alpha = std::max(rough * rough, 1e-2f);
  m.oe = std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 1e4f);
  m.osr = 1 - metal + metal * m.odr, m.osg = 1 - metal + metal * m.odg, m.osb = 1 - metal + metal * m.odb;
  m.two_sided = g.doubleSided ? 1u : 0u;
  m.texture = texture;
  if (g.emissiveFactor.size() == 3)
    d.emission = {float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2])};
  return d;
}

uint32_t base_color_texture(const std::string& path, const tinygltf::Model& model, int index, TextureSet& set) {
  if (index < 0 || size_t(index) >= model.textures.size()) return 0;
  const tinygltf::Texture& t = model.textures[size_t(index)];
  if (t.source < 0 || size_t(t.source) >= model.images.size()) return 0;
  const tinygltf::Image& im = model.images[size_t(t.source)];
  uint address = TEX_ADDRESS_REPEAT;  // MIRRORED_REPEAT is drawn as REPEAT
  if (t.sampler >= 0 && size_t(t.sampler) < model.samplers.size() &&
      model.samplers[size_t(t.sampler)].wrapS == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE)
    address = TEX_ADDRESS_CLAMP;
  const std::string name = path + "#/images/" + std::to_string(t.source);
  if (uint32_t found = find_texture(set, name, TextureKind::color, address)) return found;
  if (im.image.empty() || im.width <= 0 || im.component <= 0) {
    std::fprintf(stderr, "vkscan: warning: %s: image %d could not be read; drawn without it\n", path.c_str(), t.source);
    return 0;
  }
  const float top = im.bits == 16 ? 65535.0f : 255.0f;
  std::vector<glm::vec4> linear(size_t(im.width) * im.height);
  for (size_t i = 0; i < linear.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      int c = std::min(k, im.component - 1);
      float v = k == 3 && im.component < 4 ? 1.0f
                : im.bits == 16 ? reinterpret_cast<const uint16_t*>(im.image.data())[i * im.component + c] / top
                                : im.image[i * im.component + c] / top;
      linear[i][k] = k < 3 ? srgb_to_linear(v) : v;
    }
  return add_texture(set, im.width, im.height, linear, TextureKind::color, address, name);
}

Light punctual_light(const GltfAccessors& r, const tinygltf::Light& l, const glm::mat4& world, const std::string& at) {
  Light out{};
  glm::vec3 c(1.0f);
  if (l.color.size() == 3) c = glm::vec3(l.color[0], l.color[1], l.color[2]);
  c *= float(l.intensity);
  out.r = c.x, out.g = c.y, out.b = c.z;
  glm::vec3 p(world * glm::vec4(0, 0, 0, 1)), d = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
  out.px = p.x, out.py = p.y, out.pz = p.z, out.dx = d.x, out.dy = d.y, out.dz = d.z;
  out.c1 = 1.0f, out.c2 = 1.0f;  // the textbook's 1 / (C1 + C2 r) for glTF's 1 / r^2
  out.shadow_maps = 1;
  if (l.type == "directional")
    out.type = LIGHT_DIRECTIONAL, out.c2 = 0.0f;
  else if (l.type == "point")
    out.type = LIGHT_POINT;
  else if (l.type == "spot") {
    out.type = LIGHT_SPOT;
    const double outer = std::min(l.spot.outerConeAngle, M_PI / 2), mid = 0.5 * (l.spot.innerConeAngle + outer);
    out.cos_spread = float(std::cos(outer));
    out.concentration = float(std::log(0.5) / std::log(std::cos(std::max(mid, 1e-3))));  // half intensity at mid
  } else
    r.fail(at, "unknown light type '" + l.type + "'");
  return out;
}

// The default scene's node tree, flattened into one mesh in the file's space,
// or (rigged) one mesh per node in the node's space, hung on the node tree.
class GltfLoader {
 public:
  GltfLoader(const std::string& path, const tinygltf::Model& model, std::vector<MaterialDef>& materials,
             TextureSet& textures, bool rigged);
  GltfImport load();

 private:
  void visit(int index, int parent_node, const glm::mat4& parent);
  void add_node(const tinygltf::Node& node, int parent_node);
  Mesh& mesh() { return out_.meshes.back(); }
  void add_camera(const tinygltf::Node& node, const glm::mat4& world);
  void add_light(const tinygltf::Node& node, const glm::mat4& world, const std::string& at);
  void add_primitive(int mesh_index, size_t primitive, const glm::mat4& world);
  void add_lines(int mode, const std::vector<glm::vec3>& placed, const std::vector<uint32_t>& idx, uint32_t material);
  void add_triangles(int mode, const std::vector<glm::vec3>& placed, const std::vector<uint32_t>& idx,
                     const std::vector<float>& normals, const std::vector<float>& uvs, const glm::mat4& world,
                     uint32_t material);
  std::vector<int> roots() const;

  const tinygltf::Model& model_;
  GltfAccessors r_;
  std::vector<MaterialDef>& materials_;
  uint32_t first_material_, fallback_;  // the file's materials, and glTF's default after them
  bool used_fallback_ = false;
  const bool rigged_;
  std::vector<bool> any_uv_;  // per mesh
  // Per mesh: whether every triangle is unlit (KHR_materials_unlit) with
  // COLOR_0, shown as given vertex colors (a baked solution: radiosity).
  std::vector<bool> all_unlit_colored_;
  std::vector<float> colors_;  // the primitive's unlit COLOR_0, RGB per vertex, or empty
  // Vertex colors: per mesh whether any primitive has them (or draws points),
  // and the primitive's Od per vertex (its lit COLOR_0 times the base color
  // factor), or empty: the vertices take `neutral_od_`, what leaves the
  // material's own color (white under a texture, else its Od).
  std::vector<bool> any_od_;
  std::vector<glm::vec3> od_;
  glm::vec3 neutral_od_{1.0f};
  glm::vec3 od_of(uint32_t i) const { return od_.empty() ? neutral_od_ : od_[i]; }
  std::vector<int> on_path_;   // the nodes from a root to the one visited
  std::vector<int> rig_node_;  // per file node: its index in out_.rig, or -1
  GltfImport out_;
};

GltfLoader::GltfLoader(const std::string& path, const tinygltf::Model& model, std::vector<MaterialDef>& materials,
                       TextureSet& textures, bool rigged)
    : model_(model),
      r_{path, model},
      materials_(materials),
      first_material_(uint32_t(materials.size())),
      rigged_(rigged),
      rig_node_(model.nodes.size(), -1) {
  for (const tinygltf::Material& g : model.materials)
    materials.push_back(
        phong_from_pbr(g, base_color_texture(path, model, g.pbrMetallicRoughness.baseColorTexture.index, textures)));
  fallback_ = uint32_t(materials.size());
  if (!rigged_)
    out_.meshes.emplace_back().name = path, any_uv_.push_back(false), all_unlit_colored_.push_back(true),
    any_od_.push_back(false);
}

GltfImport GltfLoader::load() {
  for (int n : roots()) visit(n, -1, glm::mat4(1.0f));
  if (used_fallback_) {
    MaterialDef white = phong_from_pbr(tinygltf::Material{}, 0);  // white, rough
    white.name = "glTF default";
    materials_.push_back(white);
  }
  for (size_t i = 0; i < out_.meshes.size(); ++i)
    if (!any_uv_[i]) out_.meshes[i].uvs.clear();
  for (size_t i = 0; i < out_.meshes.size(); ++i)
    if (!all_unlit_colored_[i] || out_.meshes[i].triangles.empty()) out_.meshes[i].colors.clear();
  for (size_t i = 0; i < out_.meshes.size(); ++i)
    if (!any_od_[i]) out_.meshes[i].vertex_od.clear();
  bool empty = true;
  for (const Mesh& m : out_.meshes) empty &= m.triangles.empty() && m.lines.empty() && m.points.empty();
  if (empty) throw std::runtime_error(r_.path + ": nothing to draw");
  if (rigged_) out_.animations = gltf_animations(r_, rig_node_);
  return std::move(out_);
}

// The default scene's nodes; without a scene, every node that is nobody's child.
std::vector<int> GltfLoader::roots() const {
  if (!model_.scenes.empty()) {
    const int s =
        model_.defaultScene >= 0 && size_t(model_.defaultScene) < model_.scenes.size() ? model_.defaultScene : 0;
    return model_.scenes[size_t(s)].nodes;
  }
  std::vector<bool> child(model_.nodes.size(), false);
  for (const tinygltf::Node& n : model_.nodes)
    for (int c : n.children)
      if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
  std::vector<int> roots;
  for (size_t i = 0; i < model_.nodes.size(); ++i)
    if (!child[i]) roots.push_back(int(i));
  return roots;
}

void GltfLoader::visit(int index, int parent_node, const glm::mat4& parent) {
  const std::string at = "/nodes/" + std::to_string(index);
  if (index < 0 || size_t(index) >= model_.nodes.size()) r_.fail(at, "no such node");
  if (std::find(on_path_.begin(), on_path_.end(), index) != on_path_.end())
    r_.fail(at, "the node hierarchy has a cycle");
  on_path_.push_back(index);
  const tinygltf::Node& node = model_.nodes[size_t(index)];
  const glm::mat4 world = parent * local_matrix(node);
  if (rigged_) {
    // A node drawn twice (two parents) is two rig nodes; its channels move the first.
    if (rig_node_[size_t(index)] < 0) rig_node_[size_t(index)] = int(out_.rig.nodes.size());
    add_node(node, parent_node);
  }
  const int here = int(out_.rig.nodes.size()) - 1;
  if (node.camera >= 0 && size_t(node.camera) < model_.cameras.size()) add_camera(node, world);
  add_light(node, world, at);
  if (node.mesh >= 0) {
    if (size_t(node.mesh) >= model_.meshes.size()) r_.fail(at, "no mesh " + std::to_string(node.mesh));
    if (rigged_) {
      out_.meshes.emplace_back().name = node.name.empty() ? r_.path + at : node.name;
      out_.meshes.back().model = world;
      any_uv_.push_back(false);
      all_unlit_colored_.push_back(true);
      any_od_.push_back(false);
      out_.rig.objects.push_back({here, out_.meshes.size() - 1});
    }
    for (size_t p = 0; p < model_.meshes[size_t(node.mesh)].primitives.size(); ++p) add_primitive(node.mesh, p, world);
  }
  for (int child : node.children) visit(child, rigged_ ? here : -1, world);
  on_path_.pop_back();
}

void GltfLoader::add_camera(const tinygltf::Node& node, const glm::mat4& placed) {
  const tinygltf::Camera& c = model_.cameras[size_t(node.camera)];
  const glm::mat4 world = rigged_ ? glm::mat4(1.0f) : placed;  // rigged: in the node's space
  CameraSpec s;
  s.eye = glm::vec3(world * glm::vec4(0, 0, 0, 1));
  s.target = *s.eye + glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
  s.up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
  const bool ortho = c.type == "orthographic";
  s.projection = ortho ? Projection::parallel : Projection::perspective;
  if (ortho)
    s.window = glm::vec2(2 * c.orthographic.xmag, 2 * c.orthographic.ymag);
  else
    s.fovy = float(glm::degrees(c.perspective.yfov));
  s.near = float(ortho ? c.orthographic.znear : c.perspective.znear);
  const double far = ortho ? c.orthographic.zfar : c.perspective.zfar;
  if (far > 0)
    s.far = float(far);
  else
    s.near.reset();  // an infinite far plane: near and far fitted to the scene instead
  if (rigged_) {
    out_.rig.cameras.push_back({int(out_.rig.nodes.size()) - 1, out_.cameras.size()});
    out_.rig.local_cameras.push_back(s);
  }
  out_.cameras.push_back({c.name.empty() ? node.name : c.name, s});
}

void GltfLoader::add_light(const tinygltf::Node& node, const glm::mat4& world, const std::string& at) {
  auto light = node.extensions.find("KHR_lights_punctual");
  if (light == node.extensions.end() || !light->second.Has("light")) return;
  const int li = light->second.Get("light").GetNumberAsInt();
  if (li < 0 || size_t(li) >= model_.lights.size()) r_.fail(at, "no light " + std::to_string(li));
  if (!rigged_) return out_.lights.push_back(punctual_light(r_, model_.lights[size_t(li)], world, at));
  out_.rig.lights.push_back({int(out_.rig.nodes.size()) - 1, out_.lights.size()});
  out_.rig.local_lights.push_back(punctual_light(r_, model_.lights[size_t(li)], glm::mat4(1.0f), at));
  out_.lights.push_back(punctual_light(r_, model_.lights[size_t(li)], world, at));
}

// The node's rest transform in the rig, after its parent.
void GltfLoader::add_node(const tinygltf::Node& n, int parent_node) {
  NodeRig::Node& node = out_.rig.nodes.emplace_back();
  node.parent = parent_node;
  if (n.matrix.size() == 16) node.matrix = local_matrix(n);
  if (n.translation.size() == 3) node.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
  if (n.rotation.size() == 4)
    node.rotation = glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
  if (n.scale.size() == 3) node.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
}

void GltfLoader::add_primitive(int mesh_index, size_t primitive, const glm::mat4& world) {
  const tinygltf::Primitive& p = model_.meshes[size_t(mesh_index)].primitives[primitive];
  const std::string at = "/meshes/" + std::to_string(mesh_index) + "/primitives/" + std::to_string(primitive);
  if (p.mode < TINYGLTF_MODE_POINTS || p.mode > TINYGLTF_MODE_TRIANGLE_FAN)
    r_.fail(at + "/mode", "unknown primitive mode " + std::to_string(p.mode));
  auto attribute = [&](const char* name, int n) {
    auto it = p.attributes.find(name);
    return it == p.attributes.end() ? std::vector<float>() : r_.floats(it->second, n, at + "/attributes/" + name);
  };
  if (!p.attributes.count("POSITION")) r_.fail(at, "no POSITION attribute");
  const std::vector<float> pos = attribute("POSITION", 3), nor = attribute("NORMAL", 3),
                           uv = attribute("TEXCOORD_0", 2);
  const size_t count = pos.size() / 3;
  // In the file's space, through the node's matrices (rigged: the node's space).
  const glm::mat4 to_placed = rigged_ ? glm::mat4(1.0f) : world;
  std::vector<glm::vec3> placed(count);
  for (size_t i = 0; i < count; ++i)
    placed[i] = glm::vec3(to_placed * glm::vec4(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1));
  if ((!nor.empty() && nor.size() != pos.size()) || (!uv.empty() && uv.size() / 2 != count))
    r_.fail(at, "attributes of different lengths");
  std::vector<uint32_t> idx;
  if (p.indices >= 0) {
    idx = r_.indices(p.indices, at + "/indices");
    for (uint32_t i : idx)
      if (i >= count)
        r_.fail(at + "/indices",
                "index " + std::to_string(i) + " out of range (" + std::to_string(count) + " vertices)");
  } else {
    for (size_t i = 0; i < count; ++i) idx.push_back(uint32_t(i));
  }
  const bool known = p.material >= 0 && size_t(p.material) < model_.materials.size();
  std::vector<float> color0;  // RGB per vertex (linear, as glTF's colors are), or empty
  if (p.attributes.count("COLOR_0")) {
    const int accessor = p.attributes.at("COLOR_0");
    const bool rgba = accessor >= 0 && size_t(accessor) < model_.accessors.size() &&
                      model_.accessors[size_t(accessor)].type == TINYGLTF_TYPE_VEC4;
    const std::vector<float> c = attribute("COLOR_0", rgba ? 4 : 3);
    if (c.size() / (rgba ? 4 : 3) != count) r_.fail(at, "attributes of different lengths");
    for (size_t i = 0; i < count; ++i)
      color0.insert(color0.end(), c.begin() + long(i * (rgba ? 4 : 3)), c.begin() + long(i * (rgba ? 4 : 3) + 3));
  }
  const bool unlit = known && model_.materials[size_t(p.material)].extensions.count("KHR_materials_unlit");
  colors_ = unlit ? color0 : std::vector<float>();
  const uint32_t material = known ? first_material_ + uint32_t(p.material) : fallback_;
  used_fallback_ |= !known;
  // glTF's base color is the factor times COLOR_0 (times the texture, which
  // the renderer multiplies in): the vertices' Od.
  const Material& m = known ? materials_[material].m : FrameSettings::default_material();
  const glm::vec3 factor = known ? glm::vec3(m.odr, m.odg, m.odb) : glm::vec3(1.0f);
  neutral_od_ = known && m.texture != 0 ? glm::vec3(1.0f) : factor;
  od_.clear();
  if (!unlit)
    for (size_t i = 0; i < color0.size() / 3; ++i)
      od_.push_back(factor * glm::vec3(color0[3 * i], color0[3 * i + 1], color0[3 * i + 2]));
  any_od_.back() = any_od_.back() || !od_.empty() || p.mode == TINYGLTF_MODE_POINTS;
  if (p.mode <= TINYGLTF_MODE_LINE_STRIP)
    add_lines(p.mode, placed, idx, material);
  else
    add_triangles(p.mode, placed, idx, nor, uv, world, material);
}

// Points, lines, line loops and strips: the mesh's point and line primitives.
void GltfLoader::add_lines(int mode, const std::vector<glm::vec3>& placed, const std::vector<uint32_t>& idx,
                           uint32_t material) {
  Mesh& mesh = this->mesh();
  const uint32_t base = uint32_t(mesh.positions.size());
  for (uint32_t i = 0; i < placed.size(); ++i) {
    mesh.positions.push_back(placed[i]);
    mesh.normals.push_back(glm::vec3(0.0f));
    mesh.uvs.push_back(glm::vec2(0.0f));
    mesh.colors.push_back(glm::vec3(0.0f));
    mesh.vertex_od.push_back(od_of(i));
  }
  auto line = [&](size_t a, size_t b) {
    mesh.lines.push_back(glm::uvec2(base + idx[a], base + idx[b]));
    mesh.line_materials.push_back(material);
  };
  const size_t n = idx.size();
  if (mode == TINYGLTF_MODE_POINTS)
    for (size_t k = 0; k < n; ++k) mesh.points.push_back(base + idx[k]);
  if (mode == TINYGLTF_MODE_LINE)
    for (size_t k = 0; k + 1 < n; k += 2) line(k, k + 1);
  if (mode == TINYGLTF_MODE_LINE_STRIP || mode == TINYGLTF_MODE_LINE_LOOP)
    for (size_t k = 0; k + 1 < n; ++k) line(k, k + 1);
  if (mode == TINYGLTF_MODE_LINE_LOOP && n > 2) line(n - 1, 0);
}

// Triangles, strips and fans. Without normals glTF asks for flat shading:
// each triangle gets its own corners with the face normal.
void GltfLoader::add_triangles(int mode, const std::vector<glm::vec3>& placed, const std::vector<uint32_t>& idx,
                               const std::vector<float>& nor, const std::vector<float>& uv, const glm::mat4& world,
                               uint32_t material) {
  Mesh& mesh = this->mesh();
  std::vector<glm::uvec3> tris;
  for (size_t k = 0; k + 2 < idx.size(); k += mode == TINYGLTF_MODE_TRIANGLES ? 3 : 1) {
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
      tris.push_back({idx[0], idx[k + 1], idx[k + 2]});
    else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP && k % 2)
      tris.push_back({idx[k + 1], idx[k], idx[k + 2]});
    else
      tris.push_back({idx[k], idx[k + 1], idx[k + 2]});
  }
  any_uv_.back() = any_uv_.back() || !uv.empty();
  all_unlit_colored_.back() = all_unlit_colored_.back() && !colors_.empty();
  // Rigged, the frame applies the model's normal matrix.
  const glm::mat3 normal_matrix = rigged_ ? glm::mat3(1.0f) : glm::inverse(glm::transpose(glm::mat3(world)));
  const bool flip = glm::determinant(glm::mat3(world)) < 0;  // mirrored: keep the front faces counter-clockwise
  const bool flat = nor.empty();
  const uint32_t base = uint32_t(mesh.positions.size());
  auto vertex = [&](uint32_t i, glm::vec3 face) {
    mesh.positions.push_back(placed[i]);
    glm::vec3 n = flat ? face : glm::normalize(normal_matrix * glm::vec3(nor[3 * i], nor[3 * i + 1], nor[3 * i + 2]));
    mesh.normals.push_back(std::isfinite(n.x) ? n : glm::vec3(0.0f));
    mesh.uvs.push_back(uv.empty() ? glm::vec2(0.0f) : glm::vec2(uv[2 * i], uv[2 * i + 1]));
    mesh.colors.push_back(colors_.empty() ? glm::vec3(0.0f)
                                          : glm::vec3(colors_[3 * i], colors_[3 * i + 1], colors_[3 * i + 2]));
    mesh.vertex_od.push_back(od_of(i));
  };
  if (!flat)
    for (uint32_t i = 0; i < placed.size(); ++i) vertex(i, {});
  for (glm::uvec3 t : tris) {
    // The face's normal as the file winds it: placed through a mirror (not
    // rigged) it points the other way; rigged, the model's normal matrix turns it.
    glm::vec3 n = glm::cross(placed[t.y] - placed[t.x], placed[t.z] - placed[t.x]);
    n = glm::length(n) > 0 ? glm::normalize(n) * (flip && !rigged_ ? -1.0f : 1.0f) : glm::vec3(0.0f);
    if (flip) std::swap(t.y, t.z);
    if (flat) {
      const uint32_t v0 = uint32_t(mesh.positions.size());
      vertex(t.x, n), vertex(t.y, n), vertex(t.z, n);
      t = {v0, v0 + 1, v0 + 2};
    } else {
      t += glm::uvec3(base);
    }
    mesh.triangles.push_back(t);
    mesh.tri_faces.push_back(mesh.face_count++);
    mesh.tri_materials.push_back(material);
  }
}

}  // namespace

GltfImport load_gltf(const std::string& path, std::vector<MaterialDef>& materials, TextureSet& textures,
                     bool animated) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (!probe) throw std::runtime_error(path + ": cannot open file");
  std::fclose(probe);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  while (!err.empty() && std::isspace((unsigned char)err.back())) err.pop_back();
  if (!ok) throw std::runtime_error(path + ": " + (err.empty() ? "cannot parse glTF" : err));
  return GltfLoader(path, model, materials, textures, animated && !model.animations.empty()).load();
}

}  // namespace vks
