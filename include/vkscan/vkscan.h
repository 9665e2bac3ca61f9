// vkscan as a library: a Renderer that keeps its Vulkan device, kernels and
// buffers across frames, Scenes loaded from any file `vkscan render` reads or
// built from arrays, Cameras by look-at or by intrinsics, and every AOV as an
// image buffer (rows top to bottom). The `vkscan` executable and the Python
// module are built on it. Errors: std::invalid_argument for bad arguments
// (the message names the argument), vkscan::FileNotFound for a missing file,
// std::runtime_error for a bad file or a device failure.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "unfilled.h"

namespace vks {
class Gpu;
}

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

  // Parts of a camera that replace the scene camera's, as `vkscan render`'s
  // camera flags do; a part left unset keeps the scene's (or the default's).
  struct Parts {
    std::optional<Vec3> eye, target, up;
    std::optional<double> fovy, near, far;
    std::optional<bool> parallel;                 // a parallel projection
    std::optional<std::array<double, 2>> window;  // its window's width and height in scene units
  };
  // The camera `vkscan render` uses: the scene file's (`name`: one of the
  // cameras its file brings, by name or index; "" its own), else one that
  // frames the scene's box, with `parts` replaced (resolved when a frame is
  // rendered, fitting near and far to the box where they are not given).
  static Camera scene_default(const std::string& name = "", const Parts& parts = {});

  bool intrinsic = false, from_scene = false;
  std::string scene_camera;  // with from_scene
  Parts parts;               // with from_scene
  Vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fovy = 45, near = 0, far = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // with intrinsic
};

// A camera as a frame sees it, every part explicit.
struct LookAt {
  Vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fovy = 45, near = 0, far = 0;
};

// A mesh given as arrays (row-major, float32 / uint32 as NumPy holds them):
// vertex_count x 3 positions, face_count x 3 vertex indices (counter-clockwise
// seen from the front; none: every vertex a point, a point cloud), optional
// per-vertex normals (x 3), texture coordinates (x 2) and colors (x 3, linear
// RGB: each vertex's Od). Read during add_mesh only.
struct MeshArrays {
  const float* positions = nullptr;
  size_t vertex_count = 0;
  const uint32_t* faces = nullptr;
  size_t face_count = 0;
  const float* normals = nullptr;
  const float* uvs = nullptr;
  const float* colors = nullptr;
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
  // The image size the scene file asks for (its render.width and height).
  std::array<int, 2> image_size() const;
  // What the loader noticed but did not refuse (a material that reflects
  // more light than it receives, ...), one sentence each.
  std::vector<std::string> warnings() const;
  // The box of every object's vertices in world coordinates (lo, hi), for
  // placing cameras; lo > hi when the scene is empty.
  std::array<Vec3, 2> bounds() const;
  // An object's model matrix (row-major, as set_transform takes it).
  Mat4 transform(int index) const;

  // The animations the file brings: the scene format's `animation`, or a
  // glTF file's, in the file's order. Frame k of one shows the time
  // start + k / fps; its frames are first to end - 1 (at its own fps).
  struct Animation {
    std::string name;
    double start = 0, end = 0;  // seconds: the keys' range
    double fps = 24;            // the scene file's, or 24
    int first = 0, end_frame = 1;
  };
  std::vector<Animation> animations() const;
  // The animation `name_or_index` names (its name, or its index as text);
  // throws std::invalid_argument naming `flag` and the animations there are.
  int find_animation(const std::string& name_or_index, const std::string& flag = "animation") const;
  // Frames first to end - 1 of animation `index` played at `fps` (0: its own).
  std::array<int, 2> frame_range(int index, double fps = 0) const;
  double frame_time(int index, int frame, double fps = 0) const;
  // Every object, light and camera of the file as animation `index` has them
  // at `seconds`, from the scene as it was when first posed; the default
  // camera keeps framing the box of that first pose, so that it stands still.
  void pose(int index, double seconds);

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// How a frame is drawn where it should differ from the scene file's render
// settings (`vkscan render`'s flags of the same names); a part left unset
// keeps the scene's. Names are the scene format's.
struct Settings {
  std::optional<std::string> shading;         // flat, gouraud or phong, for every object
  std::optional<std::string> cull;            // back or none
  std::optional<std::string> wireframe;       // off, lines, hidden or overlay
  std::optional<std::string> tonemap;         // clamp or reinhard
  std::optional<std::string> texture_filter;  // trilinear or anisotropic
  std::optional<double> exposure;             // in stops: the color is scaled by 2^exposure
  std::optional<bool> shadows;                // the lights' shadow maps on or off
  std::optional<Vec3> line_color;             // the wireframe's, linear RGB
  std::optional<int> line_width;              // the wireframe's, in pixels
  std::optional<int> point_size;              // point primitives' pixels across (1 to 64)
  std::optional<std::string> point_shape;     // square or disc
};

// What render() returns; each field is filled when its AOV was asked for.
enum Aov : unsigned {
  kColor = 1u << 0,   // 8-bit sRGB: the PNG's pixels
  kLinear = 1u << 1,  // float linear RGB before the tone map (the CLI's color AOV)
  kDepth = 1u << 2,   // float, the CLI's depth AOV: reversed window depth, 1 at near, 0 where nothing is drawn
  kZ = 1u << 3,       // float, distance along the view axis in scene units, 0 where nothing is drawn
  kIds = 1u << 4,     // uint32 triangle ids (1 + index in scene order), 0 = background
  kObject = 1u << 5,  // uint32, 1 + the object's index, 0 = background
  kNormal = 1u << 6,  // float world-space normal, 3 per pixel
  kAlbedo = 1u << 7,  // float Od, 3 per pixel
  kShadow = 1u << 8,  // every shadow-casting light's shadow maps (Images::shadow_maps)
  kMotion = 1u << 9,  // float (dx, dy) per pixel: to where the surface point was in the previous frame
};
// "color", "linear", ... -> the bit; throws std::invalid_argument naming it.
Aov aov_named(const std::string& name);

// A light's shadow maps side by side (a point light's six cube faces in the
// order +x -x +y -y +z -z), each texel its reversed depth: 1 at the light's
// near plane, 0 where nothing was drawn. Empty for a light without shadows.
struct ShadowMaps {
  int width = 0, height = 0;
  std::vector<float> depth;
};

// What a frame did: the host stages' counts and every stage's time.
struct FrameReport {
  uint64_t triangles_in = 0, culled_box = 0, culled_backface = 0, culled_outside = 0, clipped = 0, pieces = 0,
           rasterized = 0, raster_jobs = 0, tiles = 0, tiles_shaded = 0, tile_entries = 0, tiles_preloaded = 0,
           edges = 0, line_segments = 0, points_in = 0, points_drawn = 0, pixels_covered = 0;
  bool lines = false;        // the frame drew wireframe lines
  uint64_t shadow_maps = 0;  // the lights' shadow maps the frame reads
  // Kept from the frame before, not rendered again: the same lights, shadow
  // settings, objects and transforms (a camera that moves alone).
  bool shadow_maps_kept = false;
  std::vector<std::pair<std::string, double>> host_ms, device_ms;  // stage name, milliseconds
};

// Values an image holds, kept alive by this handle (copies share them): the
// renderer's own buffer where the host sees the device's memory (lavapipe),
// else a copy read back from the device. A buffer goes back to its Renderer
// for a later frame when the last handle lets go of it.
template <class T>
class Pixels {
 public:
  Pixels() = default;
  Pixels(std::shared_ptr<const T> values, size_t count) : values_(std::move(values)), count_(count) {}
  explicit Pixels(std::vector<T> v) {
    auto held = std::make_shared<const std::vector<T>>(std::move(v));
    count_ = held->size();
    values_ = std::shared_ptr<const T>(held, held->data());
  }
  const T* data() const { return values_.get(); }
  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const T& operator[](size_t i) const { return values_.get()[i]; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + count_; }
  const std::shared_ptr<const T>& shared() const { return values_; }  // for a binding that keeps them alive

 private:
  std::shared_ptr<const T> values_;
  size_t count_ = 0;
};

struct Images {
  int width = 0, height = 0;
  // One uint32 per pixel, its bytes in memory red, green, blue and 255 (the
  // PNG's pixels as RGBA8).
  Pixels<uint32_t> color;
  Values<float> linear, depth, z, normal, albedo;
  Values<uint32_t> ids, object;
  std::vector<ShadowMaps> shadow_maps;  // with kShadow: one per light of the frame, in order
  // With kMotion, 2 per pixel: the displacement in pixels (x right, y down)
  // from the pixel's centre to where the surface point it shows was in the
  // previous frame (Previous), camera and object motion both; 0 for the
  // background and where nothing moved.
  Values<float> motion;
  double exposure = 1;  // the factor `linear` is scaled by before the tone map
  FrameReport report;
};

class Scene;
// The camera a frame of `scene` at width x height sees through `camera`, as
// Renderer::render() resolves it: the scene's camera with the parts replaced,
// the default framing of the scene's box where it has none, near and far
// fitted to the box where they are not given.
LookAt resolve_camera(const Scene& scene, const Camera& camera, int width, int height);

// Compiles every kernel of `folder` (*.comp, as shaders/ holds them) with
// `defines` (NAME or NAME=VALUE) for the Renderers this process makes from
// now on, in place of the built-in ones. Throws std::runtime_error with the
// compiler's messages.
void use_shaders(const std::string& folder, const std::vector<std::string>& defines = {});

// The PNG `vkscan render` writes (8-bit RGB, the rows filtered by Up and
// deflated by libdeflate at level 6) of width x height pixels whose red byte
// lies at rgb + y * row_stride + x * pixel_stride, green and blue after it:
// for Images::color, (bytes of color.data(), 4, 4 * width); for a NumPy
// (H, W, 3) uint8 array, its strides. The same pixels give the same bytes.
std::vector<unsigned char> encode_png(int width, int height, const uint8_t* rgb, std::ptrdiff_t pixel_stride,
                                      std::ptrdiff_t row_stride);

// The frame before, for the motion AOV: its camera, and each object's model
// matrix then, in scene order (empty: the objects did not move).
struct Previous {
  Camera camera;
  std::vector<Mat4> transforms;
};

struct RendererOptions {
  int device = -1;          // an index of `vkscan devices`, -1 picks as the CLI does
  bool cpu = false;         // the scalar CPU reference instead of a Vulkan device
  bool validation = false;  // Vulkan's validation layer on (validation_messages() counts)
  // For presenting to a window (`vkscan view`): the window system's Vulkan
  // instance extensions (GLFW's), and the device's swapchain.
  std::vector<std::string> instance_extensions;
  bool swapchain = false;
};

class Renderer {
 public:
  // device: an index of `vkscan devices`, -1 picks as the CLI does.
  Renderer(int width, int height, int device = -1);
  Renderer(int width, int height, const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  int width() const;
  int height() const;
  // Frames from now on at this size (a window's, resized); kernels stay.
  void resize(int width, int height);
  std::string device_name() const;
  // Renders one frame (calls from several threads take turns). Kernels are made on the first frame that needs them
  // and reused (a second frame of the same kind creates no pipeline), and the
  // host frame's memory is kept for the next frame.
  // `previous`: the frame before, for kMotion (null: this frame itself, so all motion is 0).
  Images render(const Scene& scene, const Camera& camera, unsigned aovs = kColor, const Settings& settings = {},
                const Previous* previous = nullptr);
  uint32_t pipelines_created() const;
  // The kernels' pipelines made so far: how many, how many of them from the
  // kernel cache an earlier process left, and the milliseconds they took.
  struct PipelineStats {
    uint32_t created = 0, from_cache = 0;
    double ms = 0;
  };
  PipelineStats pipeline_stats() const;
  uint64_t validation_messages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend vks::Gpu* gpu_of(Renderer& renderer);  // host/api/renderer_access.h, for a window
};

}  // namespace vkscan
