#include "scene/scene.h"

#include <filesystem>
#include <stdexcept>

namespace vks {

Scene load_scene(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") return load_scene_json(path);
  Scene s;
  s.path = path;
  if (ext == ".gltf" || ext == ".glb") {
    // The file's lights with a little ambient light (glTF has none), or the headlight.
    GltfImport g = load_gltf(path, s.materials, *s.textures, true);
    s.meshes = std::move(g.meshes);
    s.cameras = std::move(g.cameras);
    s.headlight = g.lights.empty();
    if (!s.headlight) s.lights.push_back(Light{LIGHT_AMBIENT, 0.1f, 0.1f, 0.1f});
    s.lights.insert(s.lights.end(), g.lights.begin(), g.lights.end());
    s.animations = std::move(g.animations);
    s.rig = std::move(g.rig);
    for (NodeRig::Attached& l : s.rig.lights) l.index += s.headlight ? 0 : 1;  // after the ambient light
    return s;
  }
  if (ext != ".obj" && assimp_reads(ext)) {
    GltfImport g = load_assimp(path, s.materials, *s.textures);
    s.meshes = std::move(g.meshes);
    s.cameras = std::move(g.cameras);
    s.headlight = g.lights.empty();
    if (!s.headlight) s.lights.push_back(Light{LIGHT_AMBIENT, 0.1f, 0.1f, 0.1f});
    s.lights.insert(s.lights.end(), g.lights.begin(), g.lights.end());
    return s;
  }
  if (ext != ".obj")
    throw std::invalid_argument(
        path +
        ": unsupported scene type (vkscan reads .json scenes, .obj meshes, "
        "glTF .gltf/.glb files and what Assimp reads: .ply, .stl, .off, .dae, .3ds, .fbx, ...)");
  s.meshes.push_back(load_obj(path, s.materials, 0, 40.0f, s.textures.get()));
  s.headlight = true;
  return s;
}

std::vector<Light> headlight(const Camera& c) {
  glm::vec3 d = glm::normalize(c.target - c.eye);
  Light ambient{LIGHT_AMBIENT, 0.1f, 0.1f, 0.1f};
  Light key{LIGHT_DIRECTIONAL, 1.0f, 1.0f, 1.0f, 0, 0, 0, d.x, d.y, d.z, 1.0f, 0.0f};
  return {ambient, key};
}

std::vector<std::string> material_warnings(const std::vector<MaterialDef>& materials) {
  std::vector<std::string> out;
  for (const MaterialDef& d : materials) {
    const Material& m = d.m;
    auto in01 = [](float x) { return x >= 0.0f && x <= 1.0f; };
    if (!in01(m.ka) || !in01(m.kd) || !in01(m.ks))
      out.push_back("material '" + d.name + "': ka, kd, ks outside [0, 1] (ka " + std::to_string(m.ka) + ", kd " +
                    std::to_string(m.kd) + ", ks " + std::to_string(m.ks) + ")");
    else if (m.kd + m.ks > 1.0f)
      out.push_back("material '" + d.name + "': kd + ks = " + std::to_string(m.kd + m.ks) +
                    " > 1 reflects more light than arrives");
  }
  return out;
}

}  // namespace vks
