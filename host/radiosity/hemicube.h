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
                                   double spin = 0, Cull cull = Cull::back);

// Where hemicubes' time goes, added up over calls: the five faces' frames
// built on the host, the call to the GPU (upload, submit, wait, read back),
// and within it the GPU's rasters and delta form factor sums (timestamps).
// The CPU reference's rasters and sums count as raster.
struct HemicubeTimes {
  double setup_ms = 0, gpu_call_ms = 0, raster_ms = 0, sum_ms = 0;
  uint64_t hemicubes = 0;
};

// One hemicube's item buffers with the projections that made them: the
// nearest triangle seen from p through every cell of its hemisphere.
struct HemicubeView {
  glm::dvec3 p{0.0};
  std::vector<glm::dmat4> faces;             // clip from world: the top, then the sides
  std::vector<std::vector<uint64_t>> items;  // each face's z-buffer (depth_key: depth and triangle id)
  int n = 0;                                 // the top is n x n, a side n x n/2
};

// The form factor row in 2^-50 units: entry j is F(p -> patch j). With a GPU the
// faces are rendered and summed by the kernels, otherwise by the CPU reference.
std::vector<uint64_t> hemicube_row(const HemicubeScene& scene, const HemicubeWeights& w, const glm::dvec3& p,
                                   const glm::dvec3& normal, GpuRenderer* gpu, double spin = 0,
                                   HemicubeTimes* times = nullptr);

// The item buffers of the hemicube at p, back faces drawn too: for visibility,
// where a patch blocks from either side (a centroid inside a closed block
// sees nothing, as nothing sees it).
HemicubeView hemicube_view(const HemicubeScene& scene, int n, const glm::dvec3& p, const glm::dvec3& normal,
                           GpuRenderer* gpu, double spin = 0, HemicubeTimes* times = nullptr);

}  // namespace vks
