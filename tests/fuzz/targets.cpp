#include "targets.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <stb/stb_image.h>

#include "frame/frame.h"
#include "util/image_io.h"
#include "scene/scene.h"
#include "scene/texture.h"

namespace vks::fuzz {
namespace {

// The readers take paths: the input goes to a file of this process's own. Its
// name has the same length in every run (the pid zero-padded): the path shows
// up in messages, and a length that varied would vary the loop counts libFuzzer
// sees, so that runs from one seed would not follow the same inputs.
std::string as_file(const uint8_t* data, size_t size, const std::string& ext) {
  char name[64];
  std::snprintf(name, sizeof name, "/tmp/vkscan_fuzz_%010d", int(::getpid()));
  const std::string path = name + ext;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

// A frame small enough for any input, through every host stage.
void build_small(const std::vector<Mesh>& meshes, const std::vector<MaterialDef>& materials) {
  FrameSettings s;
  s.width = s.height = 32;
  s.camera.eye = {0, 0, 5};
  s.shadows.enabled = false;
  s.materials.clear();
  for (auto& d : materials) s.materials.push_back(d.m);
  for (auto& m : s.materials) m.texture = m.bump = 0;  // no texture set in this frame
  build_frame(meshes, s);
}

// Every animation posed at its start, its middle and past its end, each pose built.
void pose_all(Scene& s) {
  const RestPose rest = rest_pose(s);
  for (const Animation& a : s.animations)
    for (double t : {a.start, 0.5 * (a.start + a.end), a.end + 1.0}) {
      pose_scene(s, rest, a, t);
      build_small(s.meshes, s.materials);
    }
}

template <class F>
int guarded(F&& f) {
  try {
    f();
  } catch (const std::exception&) {  // refused with a message: what bad input must get
  }
  return 0;
}

}  // namespace

int obj(const uint8_t* data, size_t size) {
  return guarded([&] {
    std::vector<MaterialDef> materials{{"default", FrameSettings::default_material()}};
    TextureSet textures;
    Mesh m = load_obj(as_file(data, size, ".obj"), materials, 0, 40.0f, &textures);
    build_small({m}, materials);
  });
}

int scene(const uint8_t* data, size_t size) {
  return guarded([&] {
    Scene s = load_scene_json(as_file(data, size, ".json"));
    build_small(s.meshes, s.materials);
    pose_all(s);
  });
}

int gltf(const uint8_t* data, size_t size) {
  return guarded([&] {
    const bool binary = size >= 4 && std::string(reinterpret_cast<const char*>(data), 4) == "glTF";
    std::vector<MaterialDef> materials{{"default", FrameSettings::default_material()}};
    TextureSet textures;
    GltfImport g = load_gltf(as_file(data, size, binary ? ".glb" : ".gltf"), materials, textures, true);
    build_small(g.meshes, materials);
    Scene s;  // a bare glTF file's scene, as load_scene makes it
    s.materials = materials, s.meshes = std::move(g.meshes), s.lights = std::move(g.lights);
    s.cameras = std::move(g.cameras), s.rig = std::move(g.rig), s.animations = std::move(g.animations);
    pose_all(s);
  });
}

// The formats vkscan reads through Assimp that scans and CAD parts come in
// (PLY, OFF, STL), the extension by the file's first bytes as Assimp's own
// detection reads them, then a frame of what loaded.
int assimp(const uint8_t* data, size_t size) {
  const std::string head(reinterpret_cast<const char*>(data), std::min<size_t>(size, 3));
  const char* ext = head == "ply" ? ".ply" : head == "OFF" ? ".off" : ".stl";
  return guarded([&] {
    std::vector<MaterialDef> materials{{"default", FrameSettings::default_material()}};
    TextureSet textures;
    GltfImport g = load_assimp(as_file(data, size, ext), materials, textures, 40.0f);
    build_small(g.meshes, materials);
  });
}

int image(const uint8_t* data, size_t size) {
  guarded([&] { read_pfm(as_file(data, size, ".pfm")); });
  guarded([&] { read_exr(as_file(data, size, ".exr")); });
  // A few bytes can claim a large image (RLE formats) that is decoded and
  // mipmapped correctly, only slowly under the sanitizers: the harness leaves
  // out what exceeds 256 Ki texels, so that the fuzzer's time goes to parsing.
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_memory(data, int(std::min<size_t>(size, 1 << 30)), &w, &h, &channels) &&
      int64_t(w) * h > (int64_t(1) << 18))
    return 0;
  return guarded([&] {
    TextureSet t;
    add_texture(t, as_file(data, size, ".png"), TextureKind::color, TEX_ADDRESS_REPEAT);
  });
}

Target by_name(const std::string& name) {
  if (name == "obj") return obj;
  if (name == "scene") return scene;
  if (name == "gltf") return gltf;
  if (name == "image") return image;
  if (name == "assimp") return assimp;
  throw std::invalid_argument("no fuzz target " + name);
}

}  // namespace vks::fuzz
