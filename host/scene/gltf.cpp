// glTF 2.0 (.gltf, .glb) through Debian's tinygltf: the default scene's node
// tree flattened into one mesh in the file's coordinates, its materials mapped
// onto the seed's Phong model, points and lines as the mesh's line
// primitives, KHR_lights_punctual lights and the cameras.
// Every message names the file and the glTF JSON path of what is wrong.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "scene/scene.h"

namespace vks {
namespace {

struct Reader {
  const std::string& path;
  const tinygltf::Model& m;
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw std::runtime_error(path + ": " + where + ": " + why);
  }

  // The accessor's elements as floats, `n` components each (normalized
  // integers mapped to [0, 1] or [-1, 1]), sparse substitutions applied.
  std::vector<float> floats(int index, int n, const std::string& where) const {
    if (index < 0 || size_t(index) >= m.accessors.size()) fail(where, "no accessor " + std::to_string(index));
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    const std::string at = "/accessors/" + std::to_string(index);
    if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != n)
      fail(at, "expected " + std::to_string(n) + " components per element");
    // A count the buffer cannot hold fails in read() before anything is allocated for it.
    if (a.bufferView < 0 && a.count > (size_t(1) << 26)) fail(at, "too many elements without a buffer view");
    std::vector<float> out;
    if (a.bufferView >= 0) check(a.bufferView, a.byteOffset, a.componentType, n, a.count, at);
    out.assign(a.count * size_t(n), 0.0f);
    if (a.bufferView >= 0) read(a.bufferView, a.byteOffset, a.componentType, a.normalized, n, a.count, at, out.data());
    if (a.sparse.isSparse) {
      if (a.sparse.count < 0) fail(at + "/sparse", "negative count");
      check(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, a.sparse.indices.componentType, 1,
            size_t(a.sparse.count), at + "/sparse/indices");
      check(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType, n, size_t(a.sparse.count),
            at + "/sparse/values");
      std::vector<float> idx(size_t(a.sparse.count)), val(size_t(a.sparse.count) * n);
      read(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, a.sparse.indices.componentType, false, 1,
           size_t(a.sparse.count), at + "/sparse/indices", idx.data());
      read(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType, a.normalized, n,
           size_t(a.sparse.count), at + "/sparse/values", val.data());
      for (size_t i = 0; i < idx.size(); ++i) {
        if (!(idx[i] >= 0 && double(idx[i]) < double(a.count))) fail(at + "/sparse", "index out of range");
        std::memcpy(&out[size_t(idx[i]) * n], &val[i * n], sizeof(float) * n);
      }
    }
    for (float v : out)
      if (!std::isfinite(v)) fail(at, "non-finite value");
    return out;
  }

  // Where `count` elements of `n` components start in their buffer, and their stride;
  // fails unless all of them lie inside the view and the buffer.
  size_t check(int view, size_t offset, int type, int n, size_t count, const std::string& at, size_t* stride = nullptr) const {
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

  void read(int view, size_t offset, int type, bool normalized, int n, size_t count, const std::string& at,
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
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t u; std::memcpy(&u, p, 2); f = normalized ? u / 65535.0f : u; break; }
          case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t s; std::memcpy(&s, p, 2); f = normalized ? std::max(s / 32767.0f, -1.0f) : s; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t u; std::memcpy(&u, p, 4); f = float(u); break; }
          default: fail(at, "component type " + std::to_string(type) + " cannot be read as numbers");
        }
        out[i * size_t(n) + k] = f;
      }
  }
};

glm::mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 d = glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
    return glm::mat4(d);
  }
  glm::mat4 t(1.0f), r(1.0f), s(1.0f);
  if (n.translation.size() == 3) t = glm::translate(t, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    r = glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
  if (n.scale.size() == 3) s = glm::scale(s, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
  return t * r * s;
}

// glTF's metallic-roughness material on the seed's model (documented in the README).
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

Light punctual_light(const Reader& r, const tinygltf::Light& l, const glm::mat4& world, const std::string& at) {
  Light out{};
  glm::vec3 c(1.0f);
  if (l.color.size() == 3) c = glm::vec3(l.color[0], l.color[1], l.color[2]);
  c *= float(l.intensity);
  out.r = c.x, out.g = c.y, out.b = c.z;
  glm::vec3 p(world * glm::vec4(0, 0, 0, 1)), d = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
  out.px = p.x, out.py = p.y, out.pz = p.z, out.dx = d.x, out.dy = d.y, out.dz = d.z;
  out.c1 = 1.0f, out.c2 = 1.0f;  // the seed's 1 / (C1 + C2 r) for glTF's 1 / r^2
  out.shadow_maps = 1;
  if (l.type == "directional") out.type = LIGHT_DIRECTIONAL, out.c2 = 0.0f;
  else if (l.type == "point") out.type = LIGHT_POINT;
  else if (l.type == "spot") {
    out.type = LIGHT_SPOT;
    const double outer = std::min(l.spot.outerConeAngle, M_PI / 2), mid = 0.5 * (l.spot.innerConeAngle + outer);
    out.cos_spread = float(std::cos(outer));
    out.concentration = float(std::log(0.5) / std::log(std::cos(std::max(mid, 1e-3))));  // half intensity at mid
  } else r.fail(at, "unknown light type '" + l.type + "'");
  return out;
}

}  // namespace

GltfImport load_gltf(const std::string& path, std::vector<MaterialDef>& materials, TextureSet& textures) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (!probe) throw std::runtime_error(path + ": cannot open file");
  std::fclose(probe);
  bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                   : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  while (!err.empty() && std::isspace((unsigned char)err.back())) err.pop_back();
  if (!ok) throw std::runtime_error(path + ": " + (err.empty() ? "cannot parse glTF" : err));
  Reader r{path, model};

  const uint32_t first = uint32_t(materials.size());
  for (const tinygltf::Material& g : model.materials)
    materials.push_back(phong_from_pbr(g, base_color_texture(path, model, g.pbrMetallicRoughness.baseColorTexture.index, textures)));
  uint32_t fallback = uint32_t(materials.size());  // glTF's default material: white, rough
  MaterialDef white = phong_from_pbr(tinygltf::Material{}, 0);
  white.name = "glTF default";

  GltfImport out;
  Mesh& mesh = out.mesh;
  mesh.name = path;
  bool any_uv = false, used_white = false;
  std::vector<int> on_path;
  std::function<void(int, const glm::mat4&)> visit = [&](int index, const glm::mat4& parent) {
    const std::string at = "/nodes/" + std::to_string(index);
    if (index < 0 || size_t(index) >= model.nodes.size()) r.fail(at, "no such node");
    for (int n : on_path)
      if (n == index) r.fail(at, "the node hierarchy has a cycle");
    on_path.push_back(index);
    const tinygltf::Node& node = model.nodes[size_t(index)];
    const glm::mat4 world = parent * local_matrix(node);
    if (node.camera >= 0 && size_t(node.camera) < model.cameras.size()) {
      const tinygltf::Camera& c = model.cameras[size_t(node.camera)];
      CameraSpec s;
      s.eye = glm::vec3(world * glm::vec4(0, 0, 0, 1));
      s.target = *s.eye + glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
      s.up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
      const bool ortho = c.type == "orthographic";
      s.projection = ortho ? Projection::parallel : Projection::perspective;
      if (ortho) s.window = glm::vec2(2 * c.orthographic.xmag, 2 * c.orthographic.ymag);
      else s.fovy = float(glm::degrees(c.perspective.yfov));
      s.near = float(ortho ? c.orthographic.znear : c.perspective.znear);
      double far = ortho ? c.orthographic.zfar : c.perspective.zfar;
      if (far > 0) s.far = float(far);  // 0: infinite, fitted to the scene instead
      else s.near.reset();
      out.cameras.push_back({c.name.empty() ? node.name : c.name, s});
    }
    auto light = node.extensions.find("KHR_lights_punctual");
    if (light != node.extensions.end() && light->second.Has("light")) {
      int li = light->second.Get("light").GetNumberAsInt();
      if (li < 0 || size_t(li) >= model.lights.size()) r.fail(at, "no light " + std::to_string(li));
      out.lights.push_back(punctual_light(r, model.lights[size_t(li)], world, at));
    }
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model.meshes.size()) r.fail(at, "no mesh " + std::to_string(node.mesh));
      const glm::mat3 normal_matrix = glm::inverse(glm::transpose(glm::mat3(world)));
      const bool flip = glm::determinant(glm::mat3(world)) < 0;  // mirrored: keep the front faces counter-clockwise
      const auto& prims = model.meshes[size_t(node.mesh)].primitives;
      for (size_t pi = 0; pi < prims.size(); ++pi) {
        const tinygltf::Primitive& p = prims[pi];
        const std::string pat = "/meshes/" + std::to_string(node.mesh) + "/primitives/" + std::to_string(pi);
        if (p.mode < TINYGLTF_MODE_POINTS || p.mode > TINYGLTF_MODE_TRIANGLE_FAN)
          r.fail(pat + "/mode", "unknown primitive mode " + std::to_string(p.mode));
        auto attr = [&](const char* name) { auto it = p.attributes.find(name); return it == p.attributes.end() ? -1 : it->second; };
        if (attr("POSITION") < 0) r.fail(pat, "no POSITION attribute");
        std::vector<float> pos = r.floats(attr("POSITION"), 3, pat + "/attributes/POSITION");
        std::vector<float> nor = attr("NORMAL") >= 0 ? r.floats(attr("NORMAL"), 3, pat + "/attributes/NORMAL") : std::vector<float>();
        std::vector<float> uv = attr("TEXCOORD_0") >= 0 ? r.floats(attr("TEXCOORD_0"), 2, pat + "/attributes/TEXCOORD_0") : std::vector<float>();
        const size_t count = pos.size() / 3;
        std::vector<glm::vec3> placed(count);  // in the file's space, through the node's matrices
        for (size_t i = 0; i < count; ++i) placed[i] = glm::vec3(world * glm::vec4(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1));
        if ((!nor.empty() && nor.size() != pos.size()) || (!uv.empty() && uv.size() / 2 != count))
          r.fail(pat, "attributes of different lengths");
        std::vector<float> idx;
        if (p.indices >= 0) idx = r.floats(p.indices, 1, pat + "/indices");
        else for (size_t i = 0; i < count; ++i) idx.push_back(float(i));
        std::vector<glm::uvec3> tris;
        auto at_i = [&](size_t k) {
          if (!(idx[k] >= 0 && double(idx[k]) < double(count)))
            r.fail(pat + "/indices", "index " + std::to_string(uint64_t(std::clamp(double(idx[k]), 0.0, 1e19))) +
                                         " out of range (" + std::to_string(count) + " vertices)");
          return unsigned(idx[k]);
        };
        uint32_t material = p.material >= 0 && size_t(p.material) < model.materials.size() ? first + uint32_t(p.material) : fallback;
        used_white |= material == fallback;
        if (p.mode <= TINYGLTF_MODE_LINE_STRIP) {  // points, lines, line loops and strips: lines of the mesh
          const unsigned base = unsigned(mesh.positions.size());
          for (size_t i = 0; i < count; ++i) {
            mesh.positions.push_back(placed[i]);
            mesh.normals.push_back(glm::vec3(0.0f));
            mesh.uvs.push_back(glm::vec2(0.0f));
          }
          auto line = [&](size_t a, size_t b) {
            mesh.lines.push_back(glm::uvec2(base + at_i(a), base + at_i(b)));
            mesh.line_materials.push_back(material);
          };
          const size_t n = idx.size();
          if (p.mode == TINYGLTF_MODE_POINTS) for (size_t k = 0; k < n; ++k) line(k, k);
          if (p.mode == TINYGLTF_MODE_LINE) for (size_t k = 0; k + 1 < n; k += 2) line(k, k + 1);
          if (p.mode == TINYGLTF_MODE_LINE_STRIP || p.mode == TINYGLTF_MODE_LINE_LOOP)
            for (size_t k = 0; k + 1 < n; ++k) line(k, k + 1);
          if (p.mode == TINYGLTF_MODE_LINE_LOOP && n > 2) line(n - 1, 0);
          continue;
        }
        for (size_t k = 0; k + 2 < idx.size(); k += p.mode == TINYGLTF_MODE_TRIANGLES ? 3 : 1) {
          if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN) tris.push_back({at_i(0), at_i(k + 1), at_i(k + 2)});
          else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP && k % 2) tris.push_back({at_i(k + 1), at_i(k), at_i(k + 2)});
          else tris.push_back({at_i(k), at_i(k + 1), at_i(k + 2)});
        }
        any_uv |= !uv.empty();
        // Without normals glTF asks for flat shading: each triangle its own corners.
        const bool flat = nor.empty();
        const unsigned base = unsigned(mesh.positions.size());
        auto vertex = [&](unsigned i, glm::vec3 face) {
          mesh.positions.push_back(placed[i]);
          glm::vec3 n = flat ? face : glm::normalize(normal_matrix * glm::vec3(nor[3 * i], nor[3 * i + 1], nor[3 * i + 2]));
          mesh.normals.push_back(std::isfinite(n.x) ? n : glm::vec3(0.0f));
          mesh.uvs.push_back(uv.empty() ? glm::vec2(0.0f) : glm::vec2(uv[2 * i], uv[2 * i + 1]));
        };
        if (!flat)
          for (unsigned i = 0; i < count; ++i) vertex(i, {});
        for (glm::uvec3 t : tris) {
          if (flip) std::swap(t.y, t.z);
          if (flat) {
            glm::vec3 n = glm::cross(placed[t.y] - placed[t.x], placed[t.z] - placed[t.x]);
            n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0.0f);
            const unsigned v0 = unsigned(mesh.positions.size());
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
    }
    for (int child : node.children) visit(child, world);
    on_path.pop_back();
  };

  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size() ? model.defaultScene : 0;
    roots = model.scenes[size_t(s)].nodes;
  } else {  // no scene: every node that is nobody's child
    std::vector<bool> child(model.nodes.size(), false);
    for (auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  for (int n : roots) visit(n, glm::mat4(1.0f));
  if (used_white) materials.push_back(white);
  if (!any_uv) mesh.uvs.clear();
  if (mesh.triangles.empty() && mesh.lines.empty()) throw std::runtime_error(path + ": nothing to draw");
  return out;
}

}  // namespace vks
