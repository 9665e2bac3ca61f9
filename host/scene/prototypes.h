// Object generation from prototypes in MC (textbook ch. 19): cube, sphere,
// cylinder, cone, torus and plane with tessellation parameters and exact
// normals, and Barr's global deformations (twist, taper, bend) applied before
// the object's transform, with normals mapped by the deformation's Jacobian.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh.h"

namespace vks {

enum class PrototypeKind { cube, sphere, cylinder, cone, torus, plane };

struct Prototype {
  PrototypeKind kind = PrototypeKind::sphere;
  float radius = 1.0f;          // sphere, cylinder, cone
  float height = 2.0f;          // cylinder, cone: along y, centred at the origin
  glm::vec2 radii{1.0f, 0.3f};  // torus: ring radius R and tube radius r (around the y axis)
  glm::vec2 size{2.0f, 2.0f};   // cube: edge length (x); plane: extent in x and z
  glm::ivec2 segments{0, 0};    // 0: the kind's default (see default_segments)
  bool caps = true;             // cylinder, cone
};

// Default tessellation: cube {1, -}, sphere {32, 16}, cylinder and cone {32, 1},
// torus {48, 24}, plane {1, 1}.
glm::ivec2 default_segments(PrototypeKind kind);

Mesh make_prototype(const Prototype& p);

enum class DeformKind { twist, taper, bend };

// Barr (1984), about the y axis, with rate k per unit of y:
// twist: rotation about y by k y (k in degrees per unit);
// taper: x and z scaled by 1 + k y;
// bend:  the y axis bent into a circle of curvature k (degrees per unit) in the x-y plane.
struct Deformation {
  DeformKind kind;
  float k;
};

glm::dvec3 deform_point(const Deformation& d, const glm::dvec3& p);
glm::dmat3 deform_jacobian(const Deformation& d, const glm::dvec3& p);

// Deforms positions and maps normals with the inverse transpose of the Jacobian
// (keeping their orientation where the Jacobian's determinant is negative).
void deform(Mesh& mesh, const std::vector<Deformation>& steps);

}  // namespace vks
