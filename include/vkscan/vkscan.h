// vkscan as a library: a Renderer that keeps its Vulkan device, kernels and
// buffers across frames, Scenes loaded from any file `vkscan render` reads or
// built from arrays, Cameras by look-at or by intrinsics, and every AOV as an
// image buffer (rows top to bottom). The `vkscan` executable and the Python
// module are built on it. Errors: std::invalid_argument for bad arguments
// (the message names the argument), vkscan::FileNotFound for a missing file,
// std::runtime_error for a bad file or a device failure.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace vkscan {

using Vec3 = std::array<double, 3>;
// Row-major: m[4 * row + col], as a NumPy 4x4 array is laid out; a point p
// maps to m * (p, 1).
using Mat4 = std::array<double, 16>;

struct FileNotFound : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Axes of a camera pose (camera to world): OpenCV's x right, y down, z
// forward, or OpenGL's x right, y up, z backward. Pixel coordinates are the
// same in both: (0, 0) is the centre of the top-left pixel, x right, y down.
enum class Convention { opencv, opengl };

struct Camera {
  // Perspective, looking from `eye` at `target`; fovy in degrees. near and
  // far <= 0: fitted to the scene's box as `vkscan render` fits them.
  static Camera look_at(Vec3 eye, Vec3 target, Vec3 up = {0, 1, 0}, double fovy = 45, double near = 0, double far = 0);
  // A pinhole camera: fx, fy, cx, cy in pixels of the image rendered, and
  // `pose` its camera-to-world matrix (a rotation and a translation).
  static Camera from_intrinsics(double fx, double fy, double cx, double cy, const Mat4& pose, double near, double far,
                                Convention convention = Convention::opencv);

  // The camera `vkscan render` uses without camera flags: the scene file's,
  // else one that frames the scene's box (resolved when a frame is rendered).
  static Camera scene_default();

  bool intrinsic = false, from_scene = false;
  Vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fovy = 45, near = 0, far = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // with intrinsic
};

// A mesh given as arrays (row-major, float32 / uint32 as NumPy holds them):
// vertex_count x 3 positions, face_count x 3 vertex indices (counter-clockwise
// seen from the front), optional per-vertex normals (x 3) and texture
// coordinates (x 2). Read during add_mesh only.
struct MeshArrays {
  const float* positions = nullptr;
  size_t vertex_count = 0;
  const uint32_t* faces = nullptr;
  size_t face_count = 0;
  const float* normals = nullptr;
  const float* uvs = nullptr;
};

class Scene {
 public:
  Scene();  // empty: no objects, no lights (a headlight until a light is added)
  ~Scene();
  Scene(const Scene&);
  Scene& operator=(const Scene&);
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  // Any file `vkscan render` reads (.json, .obj, .gltf, .glb); its camera is
  // not used (pass a Camera to render()).
  static Scene load(const std::string& path);

  // Adds an object; returns its index (the object AOV shows 1 + it).
  // `material_json`: one material as the scene format writes it ("" for the
  // default), `transform`: its model matrix (null for the identity).
  int add_mesh(const MeshArrays& mesh, const std::string& material_json = "", const Mat4* transform = nullptr);
  void set_transform(int index, const Mat4& transform);
  // The object draws nothing from now on; the other objects keep their indices.
  void remove(int index);
  // One light as the scene format writes it: {"type": "point", ...}.
  void add_light(const std::string& light_json);
  int object_count() const;
  // The box of every object's vertices in world coordinates (lo, hi), for
  // placing cameras; lo > hi when the scene is empty.
  std::array<Vec3, 2> bounds() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// What render() returns; each field is filled when its AOV was asked for.
enum Aov : unsigned {
  kColor = 1u << 0,   // uint8 sRGB, 3 per pixel: the PNG's pixels
  kLinear = 1u << 1,  // float linear RGB before the tone map (the CLI's color AOV)
  kDepth = 1u << 2,   // float, the CLI's depth AOV: reversed window depth, 1 at near, 0 where nothing is drawn
  kZ = 1u << 3,       // float, distance along the view axis in scene units, 0 where nothing is drawn
  kIds = 1u << 4,     // uint32 triangle ids (1 + index in scene order), 0 = background
  kObject = 1u << 5,  // uint32, 1 + the object's index, 0 = background
  kNormal = 1u << 6,  // float world-space normal, 3 per pixel
  kAlbedo = 1u << 7,  // float Od, 3 per pixel
};
// "color", "linear", ... -> the bit; throws std::invalid_argument naming it.
Aov aov_named(const std::string& name);

struct Images {
  int width = 0, height = 0;
  std::vector<uint8_t> color;
  std::vector<float> linear, depth, z, normal, albedo;
  std::vector<uint32_t> ids, object;
};

class Renderer {
 public:
  // device: an index of `vkscan devices`, -1 picks as the CLI does.
  Renderer(int width, int height, int device = -1);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  int width() const;
  int height() const;
  std::string device_name() const;
  // Renders one frame (calls from several threads take turns). Kernels are made on the first frame that needs them
  // and reused (a second frame of the same kind creates no pipeline), and the
  // host frame's memory is kept for the next frame.
  Images render(const Scene& scene, const Camera& camera, unsigned aovs = kColor);
  uint32_t pipelines_created() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkscan
