// The motion AOV: per pixel, the screen-space displacement in pixels (x
// right, y down) from this frame's pixel centre to where the same surface
// point was in the previous frame, camera and object motion both. The point
// is the pixel's ray met with the plane of the triangle the pixel shows (in
// double, from the triangle's own vertices, not from the stored depth), taken
// back to its object's coordinates and out again through the previous
// frame's model matrix and camera. The background, and a point behind the
// previous camera, get 0.
#pragma once
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh.h"

namespace vks {

struct MotionFrames {
  int width = 0, height = 0;
  glm::dmat4 clip_from_world, previous_clip_from_world;
  // Each mesh's model matrix in the previous frame; empty: the meshes' own
  // (nothing moved but the camera).
  std::vector<glm::dmat4> previous_models;
};

// (dx, dy) per pixel, rows top to bottom; `ids` the frame's triangle ids.
std::vector<glm::vec2> motion_vectors(const std::vector<Mesh>& meshes, std::span<const uint32_t> ids,
                                      const MotionFrames& frames);

}  // namespace vks
