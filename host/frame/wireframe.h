// Wireframe display (textbook 17.1, 17.3): the polygon edges of each mesh, each
// drawn once even where two faces share it, without the diagonals that
// fanning adds; the textbook's visibility rule under back-face removal; clipping
// and setup of the lines.
#pragma once
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "frame/frame.h"

namespace vks {

// Appends the mesh's edges to the frame as clipped, snapped line segments and
// jobs. `world`, `normals` (may be empty) and `clip` are the mesh's vertices;
// `first_face` is the global id of its face 0; `cull` applies the textbook's rule:
// an edge is drawn if one of its vertices is visible (with vertex normals), or
// one of its faces is a front face (without).
void add_edges(const Mesh& mesh, const std::vector<glm::dvec3>& world, const std::vector<glm::dvec3>& normals,
               std::span<const glm::dvec4> clip, bool cull, const glm::dvec4& eye_npc, uint first_face, Frame& frame);

// Appends the mesh's line primitives (and points: lines from a vertex to
// itself) as segments drawn in their material's Od, hidden by faces in front.
void add_line_primitives(const Mesh& mesh, std::span<const glm::dvec4> clip, Frame& frame);

}  // namespace vks
