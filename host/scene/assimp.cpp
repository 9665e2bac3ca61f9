// Every mesh format OBJ and glTF's own loaders do not read (PLY, STL, OFF,
// Collada, 3DS, FBX, ...), through Debian's Assimp: the node tree flattened
// into one mesh in the file's space (node transforms applied, mirrored nodes'
// winding flipped), Assimp's meshes in node order and each mesh's faces in
// the file's order, so that triangle ids follow the file. Polygons become the
// textbook's fans (Assimp's triangulation fans them in place); points and
// lines become the mesh's point and line primitives (a file of vertices alone
// is a point cloud). Materials map onto the Phong model as MTL's do; vertex
// colors (PLY's bytes, most often) are display values, taken from sRGB to
// linear as an 8-bit image's are; lights and cameras where the format has them.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "scene/assimp_checks.h"
#include "scene/scene.h"
#include "scene/texture.h"

namespace vks {
namespace {

glm::mat4 to_glm(const aiMatrix4x4& m) {
  glm::mat4 g;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = m[r][c];  // Assimp is row-major
  return g;
}

glm::vec3 color(const aiMaterial& m, const char* key, unsigned type, unsigned index, glm::vec3 fallback) {
  aiColor3D c;
  return m.Get(key, type, index, c) == AI_SUCCESS ? glm::vec3(c.r, c.g, c.b) : fallback;
}

// An Assimp material on the textbook's model, as an MTL one maps (docs/rendering.md).
MaterialDef phong_of(const aiMaterial& a, const std::filesystem::path& folder, TextureSet& textures) {
  MaterialDef d;
  d.name = a.GetName().C_Str();
  Material& m = d.m;
  m = FrameSettings::default_material();
  const glm::vec3 kd = color(a, AI_MATKEY_COLOR_DIFFUSE, glm::vec3(0.8f)), ks = color(a, AI_MATKEY_COLOR_SPECULAR, {});
  const glm::vec3 ka = color(a, AI_MATKEY_COLOR_AMBIENT, {});
  auto split = [](glm::vec3 c, float& k, float& r, float& g, float& b) {
    k = std::max({c.x, c.y, c.z});
    const glm::vec3 o = k > 0 ? c / k : glm::vec3(1.0f);
    r = o.x, g = o.y, b = o.z;
  };
  split(kd, m.kd, m.odr, m.odg, m.odb);
  split(ks, m.ks, m.osr, m.osg, m.osb);
  m.ka = std::min(1.0f, std::max({ka.x, ka.y, ka.z}));
  float shininess = 0;
  if (a.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && shininess > 0) m.oe = shininess;
  d.emission = color(a, AI_MATKEY_COLOR_EMISSIVE, {});
  aiString file;
  if (a.GetTexture(aiTextureType_DIFFUSE, 0, &file) == AI_SUCCESS && file.length > 0 && file.C_Str()[0] != '*') {
    std::filesystem::path p = file.C_Str();
    if (p.is_relative()) p = folder / p;
    try {
      m.texture = add_texture(textures, p.string(), TextureKind::color, TEX_ADDRESS_REPEAT);
    } catch (const std::runtime_error& e) {  // models travel without their maps, as OBJ's
      std::fprintf(stderr, "vkscan: warning: %s; the material is drawn without it\n", e.what());
    }
  }
  return d;
}

class AssimpLoader {
 public:
  AssimpLoader(const aiScene& s, std::vector<uint32_t> materials, const std::vector<MaterialDef>& defs)
      : scene_(s), materials_(std::move(materials)), defs_(defs) {}
  void visit(const aiNode& node, const glm::mat4& parent) {
    const glm::mat4 world = parent * to_glm(node.mTransformation);
    for (unsigned i = 0; i < node.mNumMeshes; ++i) add(*scene_.mMeshes[node.mMeshes[i]], world);
    for (unsigned i = 0; i < node.mNumChildren; ++i) visit(*node.mChildren[i], world);
  }
  Mesh out;
  bool any_normals = false, all_normals = true, any_uv = false, any_colors = false;

 private:
  void add(const aiMesh& a, const glm::mat4& world) {
    const uint32_t base = uint32_t(out.positions.size());
    const uint32_t material = a.mMaterialIndex < materials_.size() ? materials_[a.mMaterialIndex] : 0;
    const glm::mat3 normal_matrix = glm::inverse(glm::transpose(glm::mat3(world)));
    const bool flip = glm::determinant(glm::mat3(world)) < 0;  // mirrored: keep the front faces counter-clockwise
    for (unsigned v = 0; v < a.mNumVertices; ++v) {
      const aiVector3D& p = a.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::runtime_error("vertex " + std::to_string(v) + " of mesh '" + a.mName.C_Str() + "' is not finite");
      out.positions.push_back(glm::vec3(world * glm::vec4(p.x, p.y, p.z, 1)));
      glm::vec3 n(0.0f);
      if (a.mNormals) n = normal_matrix * glm::vec3(a.mNormals[v].x, a.mNormals[v].y, a.mNormals[v].z);
      out.normals.push_back(glm::length(n) > 0 && std::isfinite(n.x + n.y + n.z) ? glm::normalize(n) : glm::vec3(0));
      // Texture coordinates: t = 1 - v, as for OBJ.
      out.uvs.push_back(a.mTextureCoords[0] ? glm::vec2(a.mTextureCoords[0][v].x, 1 - a.mTextureCoords[0][v].y)
                                            : glm::vec2(0.0f));
      out.vertex_od.push_back(a.mColors[0] ? vertex_color(a.mColors[0][v]) : neutral_od(material));
    }
    any_colors |= a.mColors[0] != nullptr;
    any_normals |= a.mNormals != nullptr && a.mNumFaces > 0;
    all_normals &= a.mNormals != nullptr || a.mNumFaces == 0;
    any_uv |= a.mTextureCoords[0] != nullptr;
    if (a.mNumFaces == 0)  // a point cloud: every vertex a point
      for (unsigned v = 0; v < a.mNumVertices; ++v) out.points.push_back(base + v);
    for (unsigned f = 0; f < a.mNumFaces; ++f) {
      const aiFace& face = a.mFaces[f];
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= a.mNumVertices) throw std::runtime_error("a face names a vertex past the mesh's");
      if (face.mNumIndices == 1) out.points.push_back(base + face.mIndices[0]);
      if (face.mNumIndices == 2) add_line(base + face.mIndices[0], base + face.mIndices[1], material);
      if (face.mNumIndices < 3) continue;
      std::vector<unsigned> polygon;
      for (unsigned k = 0; k < face.mNumIndices; ++k) polygon.push_back(base + face.mIndices[k]);
      if (flip) std::reverse(polygon.begin(), polygon.end());
      add_polygon(out, polygon);
      out.tri_materials.resize(out.triangles.size(), material);
    }
  }
  void add_line(uint32_t a, uint32_t b, uint32_t material) {
    out.lines.push_back({a, b});
    out.line_materials.push_back(material);
  }
  static glm::vec3 vertex_color(const aiColor4D& c) {
    if (!std::isfinite(c.r + c.g + c.b)) throw std::runtime_error("a vertex color is not finite");
    auto linear = [](float v) { return srgb_to_linear(std::clamp(v, 0.0f, 1.0f)); };
    return {linear(c.r), linear(c.g), linear(c.b)};
  }
  // What a vertex without a color takes in a mesh with some: its material's
  // own color (white under a texture, which multiplies it).
  glm::vec3 neutral_od(uint32_t material) const {
    const Material& m = defs_[material].m;
    return m.texture != 0 ? glm::vec3(1.0f) : glm::vec3(m.odr, m.odg, m.odb);
  }
  const aiScene& scene_;
  std::vector<uint32_t> materials_;  // per Assimp material, the scene's
  const std::vector<MaterialDef>& defs_;
};

Light light_of(const aiLight& l, const glm::mat4& world) {
  Light out{};
  out.r = l.mColorDiffuse.r, out.g = l.mColorDiffuse.g, out.b = l.mColorDiffuse.b;
  const glm::vec3 p(world * glm::vec4(l.mPosition.x, l.mPosition.y, l.mPosition.z, 1));
  glm::vec3 d(world * glm::vec4(l.mDirection.x, l.mDirection.y, l.mDirection.z, 0));
  d = glm::length(d) > 0 ? glm::normalize(d) : glm::vec3(0, -1, 0);
  out.px = p.x, out.py = p.y, out.pz = p.z, out.dx = d.x, out.dy = d.y, out.dz = d.z;
  out.c1 = std::max(1.0f, l.mAttenuationConstant), out.c2 = std::max(0.0f, l.mAttenuationLinear);
  out.shadow_maps = 1;
  out.type = l.mType == aiLightSource_DIRECTIONAL ? LIGHT_DIRECTIONAL
             : l.mType == aiLightSource_SPOT      ? LIGHT_SPOT
                                                  : LIGHT_POINT;
  if (out.type == LIGHT_SPOT) {
    out.cos_spread = std::cos(std::min(l.mAngleOuterCone, float(M_PI / 2)));
    const float mid = 0.5f * (l.mAngleInnerCone + std::min(l.mAngleOuterCone, float(M_PI / 2)));
    out.concentration = float(std::log(0.5) / std::log(std::cos(std::max(mid, 1e-3f))));
  }
  return out;
}

// A node's world matrix, by name (lights and cameras name the node that places them).
bool node_world(const aiNode& node, const glm::mat4& parent, const aiString& name, glm::mat4& out) {
  const glm::mat4 world = parent * to_glm(node.mTransformation);
  if (node.mName == name) return out = world, true;
  for (unsigned i = 0; i < node.mNumChildren; ++i)
    if (node_world(*node.mChildren[i], world, name, out)) return true;
  return false;
}

}  // namespace

bool assimp_reads(const std::string& extension) {
  return !extension.empty() && Assimp::Importer().IsExtensionSupported(extension);
}

GltfImport load_assimp(const std::string& path, std::vector<MaterialDef>& materials, TextureSet& textures,
                       float crease_degrees) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": cannot open file");
  check_before_assimp(path);
  Assimp::Importer importer;
  // Lines and points stay (no SortByPType); no vertex is merged or reordered.
  // Polygons are fanned (or ear-clipped) by vkscan, as an OBJ file's, so that ids and wireframes agree;
  // the indices are checked here (Assimp's own validation refuses point clouds).
  const aiScene* s = nullptr;
  try {
    s = importer.ReadFile(path, 0);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(path + ": claims more data than memory holds");
  }
  if (!s || !s->mRootNode || (s->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw std::runtime_error(
        path + ": " + (importer.GetErrorString()[0] ? importer.GetErrorString() : "Assimp cannot read this file"));
  if (s->mNumMeshes == 0) throw std::runtime_error(path + ": nothing to draw");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  // Assimp's stand-in for a file without materials (and every material of
  // PLY, STL and OFF, which have none) is vkscan's default material (0), as for OBJ.
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool none = ext == ".ply" || ext == ".stl" || ext == ".off";
  std::vector<uint32_t> index_of;
  for (unsigned i = 0; i < s->mNumMaterials; ++i) {
    if (none || std::string(s->mMaterials[i]->GetName().C_Str()) == AI_DEFAULT_MATERIAL_NAME) {
      index_of.push_back(0);
      continue;
    }
    index_of.push_back(uint32_t(materials.size()));
    materials.push_back(phong_of(*s->mMaterials[i], folder, textures));
  }
  AssimpLoader loader(*s, index_of, materials);
  try {
    loader.visit(*s->mRootNode, glm::mat4(1.0f));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  GltfImport g;
  Mesh& m = loader.out;
  m.name = path;
  if (m.triangles.empty() && m.lines.empty() && m.points.empty()) throw std::runtime_error(path + ": nothing to draw");
  if (!loader.any_uv) m.uvs.clear();
  if (!loader.any_colors) m.vertex_od.clear();
  if (!loader.all_normals) {  // a mesh without them: every normal computed, as an OBJ's without them
    m.normals.clear();
    if (!m.triangles.empty()) compute_normals(m, crease_degrees);
  }
  if (m.triangles.empty()) m.normals.assign(m.positions.size(), glm::vec3(0.0f));
  for (unsigned i = 0; i < s->mNumLights; ++i) {
    glm::mat4 world(1.0f);
    node_world(*s->mRootNode, glm::mat4(1.0f), s->mLights[i]->mName, world);
    g.lights.push_back(light_of(*s->mLights[i], world));
  }
  for (unsigned i = 0; i < s->mNumCameras; ++i) {
    const aiCamera& c = *s->mCameras[i];
    glm::mat4 world(1.0f);
    node_world(*s->mRootNode, glm::mat4(1.0f), c.mName, world);
    CameraSpec spec;
    spec.eye = glm::vec3(world * glm::vec4(c.mPosition.x, c.mPosition.y, c.mPosition.z, 1));
    spec.target = *spec.eye + glm::normalize(glm::vec3(world * glm::vec4(c.mLookAt.x, c.mLookAt.y, c.mLookAt.z, 0)));
    spec.up = glm::normalize(glm::vec3(world * glm::vec4(c.mUp.x, c.mUp.y, c.mUp.z, 0)));
    // Assimp's horizontal field of view, made vertical by the file's aspect (1 where it has none).
    const float aspect = c.mAspect > 0 ? c.mAspect : 1.0f;
    spec.fovy = float(glm::degrees(2 * std::atan(std::tan(c.mHorizontalFOV / 2) / aspect)));
    if (!(*spec.fovy > 0 && *spec.fovy < 180)) spec.fovy.reset();
    g.cameras.push_back({c.mName.length ? c.mName.C_Str() : std::to_string(i), spec});
  }
  g.meshes.push_back(std::move(m));
  return g;
}

}  // namespace vks
