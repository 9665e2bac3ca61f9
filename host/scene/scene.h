// A scene as both backends see it: meshes, materials, lights, camera parts and
// render settings, loaded from a vkscan scene file (.json, docs/scene-format.md) or
// a bare mesh (.obj) lit by a headlight. This is the only place where the
// scene's strings become enums.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frame/camera.h"
#include "frame/frame.h"
#include "scene/animation.h"
#include "scene/mesh.h"

namespace vks {

struct MaterialDef {
  std::string name;
  Material m;
  glm::vec3 emission{0.0f};              // radiosity: E
  std::optional<glm::vec3> reflectance;  // radiosity: rho (default kd Od)
};

struct RadiositySettings {
  float max_patch_area = 0.05f;
  int hemicube = 256;
  int hemicube_points = 1;  // k x k hemicubes per patch (1: one at the centroid)
  std::string solver = "shooting";
  std::string form_factors = "closed-form";  // or "hemicube": the hemicube's own values
  float tolerance = 0.01f;
};

// A camera a file brings (glTF), by name, as camera settings in the scene's space.
struct NamedCamera {
  std::string name;
  CameraSpec spec;
};

struct Scene {
  std::string path;
  CameraSpec camera;
  int width = 800, height = 600;
  glm::vec3 background{0.1f, 0.1f, 0.12f};
  Shading shading = Shading::phong;
  ShadowSettings shadows;
  Cull cull = Cull::back;
  float exposure = 0.0f;  // EV: the linear color is scaled by 2^exposure
  Wireframe wireframe = Wireframe::off;
  glm::vec3 line_color{1.0f};
  int line_width = 1;
  int point_size = 1;  // point primitives' pixels across
  uint point_shape = POINT_SQUARE;
  uint tonemap = TONEMAP_CLAMP;
  std::vector<MaterialDef> materials{{"default", FrameSettings::default_material()}};
  std::vector<Light> lights;
  bool headlight = false;             // a bare mesh: lit from the camera once it is known
  std::vector<NamedCamera> cameras;   // a bare glTF file's, for --camera NAME|INDEX
  std::vector<Animation> animations;  // the scene file's `animation`, or a bare glTF file's
  NodeRig rig;                        // a bare glTF file's nodes, where it has animations
  // What the default camera frames, where not the objects' box: an animated
  // scene's box at its first pose, so that the default camera stands still.
  std::optional<Bounds> framing;
  std::vector<Mesh> meshes;
  std::shared_ptr<TextureSet> textures = std::make_shared<TextureSet>();
  int max_anisotropy = 1;  // render.texture_filter: "trilinear" (1) or "anisotropic" (8)
  RadiositySettings radiosity;
};

// Throws std::runtime_error with "FILE: /json/path: message" or "FILE:LINE: message".
// Warnings (materials outside the physically sensible range) go to stderr.
Scene load_scene(const std::string& path);
Scene load_scene_json(const std::string& path);

// The OBJ's materials (from its MTL files) mapped onto the textbook's model:
// kd = max(Kd), Od = Kd / kd; ks = max(Ks), Os = Ks / ks; ka = max(Ka); Oe = Ns;
// Ke -> emission. Appends them to `materials` and points the mesh's triangles
// at them (triangles without a material get `fallback`).
// map_Kd and map_bump / bump (its -bm multiplier in hundredths of a scene
// unit) load into `textures` where given.
Mesh load_obj(const std::string& path, std::vector<MaterialDef>& materials, uint32_t fallback,
              float crease_degrees = 40.0f, TextureSet* textures = nullptr);

// glTF 2.0 (.gltf, .glb): the default scene's nodes flattened into one mesh
// (node transforms applied, mirrored nodes' winding flipped, missing normals
// made flat as the specification asks), its materials appended to
// `materials` (metallic-roughness mapped onto Phong, docs/rendering.md), its base color
// textures added to `textures`, KHR_lights_punctual lights and the cameras.
// With `animated` and a file that has animations: one mesh per node instead,
// in the node's space with its world matrix as the model, the node tree in
// `rig` (lights and cameras hung on their nodes) and the animations.
struct GltfImport {
  std::vector<Mesh> meshes;
  std::vector<Light> lights;
  std::vector<NamedCamera> cameras;
  NodeRig rig;
  std::vector<Animation> animations;
};
GltfImport load_gltf(const std::string& path, std::vector<MaterialDef>& materials, TextureSet& textures,
                     bool animated = false);

// Any other mesh format Debian's Assimp reads (PLY, STL, OFF, Collada, 3DS,
// FBX, ...): the node tree flattened into one mesh (meshes, lights and
// cameras), faces in the file's order and polygons fanned as OBJ's are;
// normals the file's, else computed with `crease_degrees` (docs/rendering.md).
GltfImport load_assimp(const std::string& path, std::vector<MaterialDef>& materials, TextureSet& textures,
                       float crease_degrees = 40.0f);
// Whether Assimp reads files with this extension (".ply").
bool assimp_reads(const std::string& extension);

// One material or light as the scene format writes it (docs/scene-format.md),
// from JSON text; errors name `what` and the JSON path. A material's texture
// files are read relative to the working folder, into scene.textures.
MaterialDef material_from_json(const std::string& text, const std::string& what, Scene& scene);
Light light_from_json(const std::string& text, const std::string& what);

// The headlight of a bare mesh: ambient 0.1 and a directional light along the view.
std::vector<Light> headlight(const Camera& camera);

// Materials outside 0 <= ka, kd, ks <= 1 or with kd + ks > 1, one line each.
std::vector<std::string> material_warnings(const std::vector<MaterialDef>& materials);

}  // namespace vks
