// The hemicube (textbook 20.4; Cohen and Greenberg 1985): the point form factors
// from a point with a normal to every patch of a scene, by rendering the five
// faces of a unit hemicube with the ordinary rasterizer into an item buffer.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "frame/frame.h"
#include "scene/mesh.h"

namespace vks {

class GpuRenderer;

// Delta form factors of an N x N top face and an N x N/2 side face (all four
// sides are alike), each cell's integral computed in closed form in double:
// top (z = 1): dF = dA / (pi (x^2 + y^2 + 1)^2); side (x = 1, z in [0, 1]):
// dF = z dA / (pi (y^2 + z^2 + 1)^2). Cells in image order, row 0 at the top.
struct HemicubeWeights {
  int n = 0;
  std::vector<double> top, side;
  std::vector<uint64_t> fixed;  // top then side, in 2^-50 units (HEMICUBE_UNIT_SCALE)
};
HemicubeWeights hemicube_weights(int n);

// The five faces' projections: clip space of the face looking from `p` along
// the normal (top) or one of four tangent directions (sides, upper half only).
// `spin` turns the tangent frame about the normal (radians): hemicubes at
// several points of a patch, each turned differently, alias differently
// instead of all alike on geometry aligned with the cell grid.
std::vector<glm::dmat4> hemicube_faces(const glm::dvec3& p, const glm::dvec3& normal, double near, double far,
                                       double spin = 0);

// A scene prepared for hemicubes: one mesh of all patch triangles (WC) and the
// patch of each triangle.
struct HemicubeScene {
  Mesh mesh;
  std::vector<uint32_t> tri_patch;
  uint32_t patches = 0;
  double near = 1e-4, far = 1e4;
};

// The five item-buffer frames of the hemicube at p (the rasterizer's own frames).
std::vector<Frame> hemicube_frames(const HemicubeScene& scene, const glm::dvec3& p, const glm::dvec3& normal, int n,
                                   double spin = 0);

// The form factor row in 2^-50 units: entry j is F(p -> patch j). With a GPU the
// faces are rendered and summed by the kernels, otherwise by the CPU reference.
std::vector<uint64_t> hemicube_row(const HemicubeScene& scene, const HemicubeWeights& w, const glm::dvec3& p,
                                   const glm::dvec3& normal, GpuRenderer* gpu, double spin = 0);

}  // namespace vks
