// Form factors in closed form, the hemicube deciding only what is visible
// (after Baum, Rushmeier and Winget 1989). A hemicube at one point of a patch
// gives the point form factor from there, not the patch's area form factor:
// near a box's edges the two differ by tens of percent, and shooting, which
// hands patch j the share F_ij A_i / A_j of patch i's shot, then breaks the
// furnace by percents; and its cells alias on small patches by as much.
// Here a shot from patch i gives every patch j
//   F_ji = V_ij F(c_j -> P_i),
// F(c -> P) Lambert's contour integral from j's centroid to i's triangles and
// V_ij the share of j's points that i's hemicube sees (PointVisibility). The
// receiver's own point form factors sum to exactly 1 in a closed scene, so the
// furnace holds for any meshing; Gauss-Seidel gathers from the same shots, so
// the two solvers solve one system (radiosity.h: closed_form_shots).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/hemicube.h"
#include "radiosity/patches.h"

namespace vks {

// Lambert's formula: the form factor from a point x with unit normal n to a
// planar polygon (corners in order, either winding), the polygon clipped to
// the half-space in front of x first. 0 when nothing is left.
constexpr size_t kMaxPolygonCorners = 8;
double point_polygon_form_factor(const glm::dvec3& x, const glm::dvec3& n, std::span<const glm::dvec3> polygon);

// The triangles of each patch (a patch's triangles are consecutive).
struct PatchTriangles {
  std::vector<uint32_t> first, count;
};
PatchTriangles patch_triangles(const PatchScene& p);

// F(x -> patch j): the sum over j's triangles, 0 when x lies behind j's front
// side (a patch emits and receives on its front only).
double point_patch_form_factor(const PatchScene& p, const PatchTriangles& t, const glm::dvec3& x, const glm::dvec3& n,
                               uint32_t j);

// The scene a hemicube's item buffers are read against.
struct VisibilityScene {
  VisibilityScene(const PatchScene& scene, const std::vector<uint32_t>& tri_patch_of);
  const PatchScene& p;
  const std::vector<uint32_t>& tri_patch;  // the patch of each triangle id - 1
  PatchTriangles t;
  std::vector<glm::dvec4> planes;  // of each triangle: normal, and minus its offset
};

// What a hemicube's item buffers say about points of other patches.
class PointVisibility {
 public:
  PointVisibility(const HemicubeView& view, const VisibilityScene& scene) : view_(view), s_(scene) {}
  // Whether point y of patch j is seen from the view's point on patch i: the
  // segment between them, tested exactly against the patches seen in the cell
  // of y's direction and the eight around it (other than i and j). The
  // neighbours count because a cell's centre ray passes up to a cell away
  // from y; an occluder none of the nine cells shows (edge-on from here) is
  // missed.
  bool sees(uint32_t i, uint32_t j, const glm::dvec3& y) const;

 private:
  bool crosses_patch(const glm::dvec3& c, uint32_t q) const;
  const HemicubeView& view_;
  const VisibilityScene& s_;
};

}  // namespace vks
