// Triangle meshes in model coordinates, as both backends' front end sees them.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vks {

struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;  // MC
  glm::mat4 model{1.0f};             // MC -> WC
  // Triangles in scene order: a polygon with k vertices becomes the k - 2
  // triangles (v0, vi, vi+1) in place, so triangle ids follow the file.
  std::vector<glm::uvec3> triangles;
  bool cull = true;  // back-face culling for this object (off: two-sided)
};

// Appends the fan (v0, vi, vi+1) of a convex polygon.
void fan(const std::vector<unsigned>& polygon, std::vector<glm::uvec3>& out);

// Loads an OBJ file (positions and faces). Every malformed statement, face with
// fewer than three vertices, out-of-range index or non-finite coordinate is an
// error "FILE:LINE: message" (std::runtime_error).
Mesh load_obj(const std::string& path);

}  // namespace vks
