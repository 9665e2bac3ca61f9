// Point primitives (shaders/shared/points.h): each visible point's splat, and
// every point's color, for a camera frame.
#pragma once
#include <span>

#include <glm/glm.hpp>

#include "frame/frame.h"

namespace vks {

// The splats of mesh's points inside the view volume (a point is kept or
// dropped whole, by its centre, as OpenGL clips points), appended to
// f.points, and the colors of all of them, the first with id `first_id`:
// each point's vertex color, or its mesh material's Od.
void add_points(const Mesh& mesh, std::span<const glm::dvec4> clip, uint first_id, Frame& f);

}  // namespace vks
