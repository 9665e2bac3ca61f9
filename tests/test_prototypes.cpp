// Prototypes and Barr deformations: exact normals, outward orientation,
// closed surfaces, and deformed normals against the analytic normal of the
// deformed parametric surface (central differences of S(u, v) in double).
#include <gtest/gtest.h>

#include <cmath>

#include "reference/cpu_reference.h"
#include "scene/prototypes.h"
#include "support.h"

namespace vks {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Prototypes, NormalsAreExactAndOutward) {
  for (PrototypeKind kind : {PrototypeKind::cube, PrototypeKind::sphere, PrototypeKind::cylinder, PrototypeKind::cone,
                             PrototypeKind::torus, PrototypeKind::plane}) {
    Prototype p;
    p.kind = kind;
    Mesh m = make_prototype(p);
    SCOPED_TRACE(int(kind));
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
      glm::dvec3 x(m.positions[i]), n(m.normals[i]);
      EXPECT_NEAR(glm::length(n), 1.0, 1e-6);
      if (kind == PrototypeKind::sphere) {
        EXPECT_LT(glm::length(n - x / 1.0), 1e-6);
      }
      if (kind == PrototypeKind::torus) {  // from the tube's centre circle
        glm::dvec3 ring = glm::normalize(glm::dvec3(x.x, 0, x.z)) * double(p.radii.x);
        EXPECT_LT(glm::length(n - (x - ring) / double(p.radii.y)), 1e-5);
      }
    }
    for (auto& t : m.triangles) {  // faces counter-clockwise from outside
      glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
      glm::dvec3 face = glm::cross(b - a, c - a), mean(m.normals[t.x] + m.normals[t.y] + m.normals[t.z]);
      EXPECT_GT(glm::dot(face, mean), 0.0);
    }
  }
}

TEST(Prototypes, ClosedSurfacesHaveNoHoles) {
  // With culling off every silhouette pixel is covered exactly twice, with
  // back-face culling (by face planes) exactly once.
  for (PrototypeKind kind : {PrototypeKind::cube, PrototypeKind::sphere, PrototypeKind::cylinder, PrototypeKind::cone,
                             PrototypeKind::torus}) {
    Prototype p;
    p.kind = kind;
    p.segments = kind == PrototypeKind::cube ? glm::ivec2(3, 3) : glm::ivec2(0, 0);
    Mesh m = make_prototype(p);
    m.normals.clear();
    SCOPED_TRACE(int(kind));
    FrameSettings s = test::settings(120, 100, {1.3f, 2.1f, 3.4f}, {0, 0, 0}, Cull::none);
    auto both = coverage_count(build_frame({m}, s));
    s.cull = Cull::back;
    auto front = coverage_count(build_frame({m}, s));
    uint64_t inside = 0;
    for (size_t i = 0; i < both.size(); ++i) {
      ASSERT_EQ(both[i] % 2, 0u) << "pixel " << i;
      if (kind != PrototypeKind::torus) {
        ASSERT_EQ(front[i] * 2, both[i]) << "pixel " << i;
      }
      inside += front[i] != 0;
    }
    EXPECT_GT(inside, 1000u);
  }
}

// The deformed sphere S(u, v) = D(P(u, v)) in the parametrization make_prototype uses.
glm::dvec3 deformed_sphere(const std::vector<Deformation>& steps, double u, double v) {
  double phi = 2 * kPi * u, th = kPi * (1 - v);
  glm::dvec3 p(std::sin(th) * std::cos(phi), std::cos(th), -std::sin(th) * std::sin(phi));
  for (auto& d : steps) p = deform_point(d, p);
  return p;
}

TEST(Prototypes, DeformedNormalsMatchTheDeformedSurface) {
  const std::vector<std::vector<Deformation>> cases = {
      {{DeformKind::twist, 90}},
      {{DeformKind::taper, -0.4f}},
      {{DeformKind::bend, 50}},
      {{DeformKind::taper, 0.3f}, {DeformKind::twist, -120}, {DeformKind::bend, 35}},
  };
  for (const auto& steps : cases) {
    Prototype p;
    p.kind = PrototypeKind::sphere;
    p.segments = {24, 12};
    Mesh m = make_prototype(p);
    deform(m, steps);
    double worst = 0;
    for (int j = 1; j < 12; ++j)  // the poles have no tangent plane in (u, v)
      for (int i = 0; i <= 24; ++i) {
        double u = i / 24.0, v = j / 12.0, h = 1e-5;
        glm::dvec3 su = (deformed_sphere(steps, u + h, v) - deformed_sphere(steps, u - h, v)) / (2 * h);
        glm::dvec3 sv = (deformed_sphere(steps, u, v + h) - deformed_sphere(steps, u, v - h)) / (2 * h);
        glm::dvec3 want = glm::normalize(glm::cross(su, sv));
        glm::dvec3 got(m.normals[size_t(j) * 25 + i]);
        worst = std::max(worst, glm::length(got - want));
        EXPECT_LT(glm::length(glm::dvec3(m.positions[size_t(j) * 25 + i]) - deformed_sphere(steps, u, v)), 1e-5);
      }
    EXPECT_LT(worst, 1e-4) << "steps " << steps.size();
  }
}

TEST(Prototypes, DeformationJacobianMatchesDifferences) {
  for (Deformation d :
       {Deformation{DeformKind::twist, 70}, Deformation{DeformKind::taper, 0.6f}, Deformation{DeformKind::bend, -40}}) {
    glm::dvec3 p(0.3, -0.7, 0.45);
    glm::dmat3 j = deform_jacobian(d, p);
    for (int c = 0; c < 3; ++c) {
      glm::dvec3 e(0.0);
      e[c] = 1e-6;
      glm::dvec3 fd = (deform_point(d, p + e) - deform_point(d, p - e)) / 2e-6;
      EXPECT_LT(glm::length(fd - j[c]), 1e-6) << "column " << c;
    }
  }
}

}  // namespace
}  // namespace vks
