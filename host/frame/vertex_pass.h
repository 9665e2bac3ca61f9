// The vertex pass of a camera or depth frame (frame_stages.h): MC -> WC ->
// clip space per vertex, the vertex-normal back-face test (textbook 17.1) and
// the vertex records the shading reads.
#pragma once
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "frame/setup.h"
#include "shaders/shared/shade.h"

namespace vks {

// One mesh's inputs and outputs, as pointers (null: not read, or not kept).
struct VertexPass {
  glm::dmat4 to_world{1.0}, to_clip{1.0};
  glm::dmat3 to_world_normal{1.0};  // the inverse transpose of to_world's upper 3 x 3
  glm::dvec4 eye{0.0};              // the eye of the NPC back-face test in WC (frame.h: backface_e)
  const glm::vec3* positions = nullptr;
  const glm::vec3* normals = nullptr;
  const glm::vec2* uvs = nullptr;
  const glm::vec3* ods = nullptr;
  glm::dvec3* world = nullptr;  // WC positions
  glm::dvec3* world_normals = nullptr;
  uint8_t* facing = nullptr;       // per vertex: its normal faces the eye (where normals)
  glm::dvec4* clip = nullptr;      // always written
  DeviceCorner* device = nullptr;  // the same in device coordinates (setup.h: device_corner)
  int width = 0, height = 0;       // the image's, for device
  Vertex* vertices = nullptr;      // the shading's records (normals and facing only with these)
};

// Vertices [begin, end) of the pass.
void run_vertex_pass(const VertexPass& pass, size_t begin, size_t end);

}  // namespace vks
