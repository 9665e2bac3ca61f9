// Radiosity meshing (textbook 20.3): every surface split into patches no larger
// than max_patch_area, quads into grids and other faces by midpoint
// subdivision, with vertices shared (welded by position and plane) so that
// vertex radiosities can be interpolated for display.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace vks {

struct Patch {
  uint32_t object = 0;  // index of the scene object it belongs to
  double area = 0;
  glm::dvec3 centroid{0.0}, normal{0.0};
  glm::dvec3 emission{0.0}, reflectance{0.0};  // E and rho per RGB channel
};

struct PatchScene {
  std::vector<Patch> patches;
  std::vector<glm::dvec3> vertices;   // WC
  std::vector<glm::uvec3> triangles;  // one or two per patch, counter-clockwise from the front
  std::vector<uint32_t> tri_patch;
  size_t skipped = 0;  // zero-area patches left out
  double extent = 1;   // the scene's bounding-box diagonal
};

// Throws std::invalid_argument when max_area would make more than `max_patches`.
PatchScene make_patches(const Scene& scene, double max_area, size_t max_patches = 4000000);

}  // namespace vks
