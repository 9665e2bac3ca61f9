// The camera and the viewing pipeline's matrices (textbook ch. 19): WC -> VC by
// glm::lookAt, VC -> clip space by a reversed-depth projection (near plane
// maps to depth 1, far plane to 0, as the textbook's z-buffer wants).
#pragma once
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "scene/mesh.h"

namespace vks {

enum class Projection { perspective, parallel };

struct Camera {
  glm::vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  Projection projection = Projection::perspective;
  float fovy = 45.0f;            // vertical field of view, degrees (perspective)
  glm::vec2 window{4.0f, 3.0f};  // view window in WC (parallel)
  float near = 0.1f, far = 100.0f;
  // A pinhole camera's intrinsics in clip units, replacing fovy (perspective):
  // x_clip = lens.x x_v + lens.z z_v, y_clip = lens.y y_v + lens.w z_v. From
  // fx, fy, cx, cy in pixels of a W x H image with pixel (i, j)'s centre at
  // (i, j): lens = (2 fx / W, 2 fy / H, 1 - (2 cx + 1) / W, (2 cy + 1) / H - 1).
  std::optional<glm::dvec4> lens;
};

// Camera settings as far as they are given; the rest comes from framing the scene.
struct CameraSpec {
  std::optional<glm::vec3> eye, target, up;
  std::optional<Projection> projection;
  std::optional<float> fovy, near, far;
  std::optional<glm::vec2> window;
};

struct Bounds {
  glm::vec3 lo{1e30f}, hi{-1e30f};
  void add(glm::vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  void add(const Bounds& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }  // an empty b adds nothing
  bool empty() const { return lo.x > hi.x; }
};

// The box of every mesh's vertices in WC (through its model matrix): what the
// default camera frames, and what the shadow maps and the radiosity patches
// are sized by.
Bounds world_bounds(const std::vector<Mesh>& meshes);
Bounds world_bounds(const Mesh& mesh);

// Throws std::invalid_argument naming the offending setting.
void validate(const Camera& c);

glm::dmat4 view_matrix(const Camera& c);
// Perspective: depth = n(f - d) / (d(f - n)) for view distance d.
// Parallel: depth = (f - d) / (f - n). Both keep Vulkan's clip volume 0 <= z <= w.
glm::dmat4 projection_matrix(const Camera& c, double aspect);

// The view distance d of a (reversed) window depth: projection_matrix's depth inverted.
double view_distance(const Camera& c, double depth);

// The eye as a homogeneous WC point: (eye, 1), or for a parallel camera the
// direction towards the viewer with w = 0 (the eye at infinity).
glm::dvec4 eye_homogeneous(const Camera& c);

// A camera in front of the box (looking along -z, slightly from above) that
// frames it with a small margin, keeping `fovy` and deriving near and far.
Camera frame_bounds(const Bounds& b, double aspect, float fovy = 45.0f);

}  // namespace vks
