// Radiosity against closed forms and published values (docs/testing.md lists the sources): delta form factors that
// sum to 1, the hemicube against Lambert's contour formula, area form factors
// (Howell C-11, C-14), the white furnace, shooting against Gauss-Seidel on the
// Cornell box, the progressive-refinement invariant and the energy balance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "shaders/shared/hemicube.h"
#include "reference/cpu_reference.h"
#include "radiosity/radiosity.h"
#include "support.h"

namespace vks {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Lambert's formula: the point form factor from p (unit normal n) to a polygon
// wholly in front of p's tangent plane.
double lambert(const glm::dvec3& p, const glm::dvec3& n, const std::vector<glm::dvec3>& v) {
  double sum = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    glm::dvec3 a = v[i] - p, b = v[(i + 1) % v.size()] - p;
    glm::dvec3 g = glm::normalize(glm::cross(a, b));
    sum += std::acos(glm::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * glm::dot(n, g);
  }
  return std::abs(sum) / (2 * kPi);
}

// One patch per polygon (fanned), counter-clockwise as seen from `viewer`.
HemicubeScene targets(const std::vector<std::vector<glm::dvec3>>& polys, glm::dvec3 viewer = glm::dvec3(0.0)) {
  HemicubeScene h;
  for (size_t k = 0; k < polys.size(); ++k) {
    auto poly = polys[k];
    glm::dvec3 c = glm::cross(poly[1] - poly[0], poly[2] - poly[0]);
    if (glm::dot(c, poly[0] - viewer) > 0) std::reverse(poly.begin(), poly.end());  // face the viewer
    unsigned base = unsigned(h.mesh.positions.size());
    for (auto& v : poly) h.mesh.positions.push_back(glm::vec3(v));
    for (unsigned i = 1; i + 1 < poly.size(); ++i) {
      h.mesh.triangles.push_back({base, base + i, base + i + 1});
      h.tri_patch.push_back(uint32_t(k));
    }
  }
  h.patches = uint32_t(polys.size());
  h.near = 1e-5, h.far = 100;
  return h;
}

double row_value(const std::vector<uint64_t>& row, size_t j) { return double(row[j]) / HEMICUBE_UNIT_SCALE; }

TEST(Hemicube, DeltaFormFactorsSumToOne) {
  for (int n : {8, 16, 50, 64, 100, 128, 256, 512}) {
    HemicubeWeights w = hemicube_weights(n);
    double sum = 0;
    for (double v : w.top) sum += v;
    for (double v : w.side) sum += 4 * v;
    EXPECT_NEAR(sum, 1.0, 1e-12) << "N = " << n;
    long double fixed = 0;
    for (size_t i = 0; i < w.fixed.size(); ++i) fixed += (i < w.top.size() ? 1 : 4) * (long double)w.fixed[i];
    EXPECT_NEAR(double(fixed / HEMICUBE_UNIT_SCALE), 1.0, 1e-9) << "N = " << n;
  }
  // The closed-form cell integrals against a fine midpoint rule.
  HemicubeWeights w = hemicube_weights(8);
  auto top = [](double x, double y) { return 1 / (kPi * std::pow(x * x + y * y + 1, 2)); };
  auto side = [](double y, double z) { return z / (kPi * std::pow(y * y + z * z + 1, 2)); };
  for (int cell : {0, 9, 27, 63}) {
    int r = cell / 8, c = cell % 8, m = 400;
    double sum_top = 0, sum_side = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        double u = -1 + (c + (i + 0.5) / m) * 0.25;
        sum_top += top(u, 1 - (r + (j + 0.5) / m) * 0.25);
        if (r < 4) sum_side += side(u, 1 - (r + (j + 0.5) / m) * 0.25);
      }
    EXPECT_NEAR(w.top[cell], sum_top * 0.0625 / (m * m), 1e-8);
    if (r < 4) {
      EXPECT_NEAR(w.side[cell], sum_side * 0.0625 / (m * m), 1e-8);
    }
  }
}

TEST(Hemicube, AgainstLambertsFormula) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), size(0.2, 2.0), dist(0.5, 4.0);
  const HemicubeWeights w = hemicube_weights(256);
  const glm::dvec3 p(0.0), n(0, 0, 1);
  double sq = 0, worst = 0;
  int counted = 0;
  for (int k = 0; k < 60; ++k) {
    // A random triangle or quad around a random direction above the tangent plane.
    glm::dvec3 dir = glm::normalize(glm::dvec3(u(rng), u(rng), 0.35 + 0.65 * std::abs(u(rng))));
    glm::dvec3 centre = dir * dist(rng);
    glm::dvec3 a = glm::normalize(glm::cross(dir, glm::dvec3(u(rng), u(rng), u(rng)))), b = glm::cross(dir, a);
    glm::dvec3 tilt = glm::normalize(dir + 0.6 * glm::dvec3(u(rng), u(rng), u(rng)));
    a = glm::normalize(a - tilt * glm::dot(a, tilt)), b = glm::cross(tilt, a);
    double s = size(rng);
    std::vector<glm::dvec3> poly;
    int corners = k % 2 ? 4 : 3;
    for (int i = 0; i < corners; ++i) {
      double ang = 2 * kPi * i / corners + 0.3 * u(rng);
      poly.push_back(centre + s * (std::cos(ang) * a + std::sin(ang) * b));
    }
    bool in_front = true;
    for (auto& v : poly) in_front &= v.z > 0.05;
    if (!in_front) continue;
    HemicubeScene h = targets({poly});
    size_t cells = 0;
    for (const Frame& f : hemicube_frames(h, p, n, 256))
      for (uint64_t key : rasterize(f)) cells += key != 0;
    if (cells < 200) continue;
    double want = lambert(p, n, poly), got = row_value(hemicube_row(h, w, p, n, nullptr), 0);
    double rel = (got - want) / want;
    sq += rel * rel, worst = std::max(worst, std::abs(rel)), ++counted;
  }
  ASSERT_GT(counted, 25);
  EXPECT_LE(std::sqrt(sq / counted), 0.003) << "RMS relative error over " << counted << " targets";
  EXPECT_LE(worst, 0.015);
  // Lambert's contour formula: a square centred above at distance = side, and = side / 2.
  for (auto [half, want] : {std::pair{0.5, 0.239456}, std::pair{1.0, 0.554126}}) {
    HemicubeScene h = targets({{{-half, -half, 1}, {half, -half, 1}, {half, half, 1}, {-half, half, 1}}});
    EXPECT_NEAR(row_value(hemicube_row(h, w, p, n, nullptr), 0), want, want * 0.003);
  }
}

TEST(Hemicube, CoplanarTrianglesSumToTheirQuad) {
  const HemicubeWeights w = hemicube_weights(128);
  std::vector<glm::dvec3> quad{{-0.3, 0.2, 1.1}, {0.9, 0.1, 1.3}, {1.0, 1.2, 1.5}, {-0.4, 0.9, 1.2}};
  double whole = row_value(hemicube_row(targets({quad}), w, {0, 0, 0}, {0, 0, 1}, nullptr), 0);
  auto halves = hemicube_row(targets({{quad[0], quad[1], quad[2]}, {quad[0], quad[2], quad[3]}}), w, {0, 0, 0},
                             {0, 0, 1}, nullptr);
  EXPECT_NEAR(row_value(halves, 0) + row_value(halves, 1), whole, 1e-7);
}

// The area form factor from square A to square B by averaging point form
// factors at the centres of a k x k grid on A.
double area_form_factor(const std::vector<glm::dvec3>& a, const glm::dvec3& normal, const std::vector<glm::dvec3>& b,
                        int k) {
  const HemicubeWeights w = hemicube_weights(256);
  HemicubeScene h = targets({b}, (a[0] + a[2]) * 0.5);
  double sum = 0;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      double s = (i + 0.5) / k, t = (j + 0.5) / k;
      glm::dvec3 p = a[0] + s * (a[1] - a[0]) + t * (a[3] - a[0]);
      sum += row_value(hemicube_row(h, w, p, normal, nullptr), 0);
    }
  return sum / (k * k);
}

TEST(Hemicube, AreaFormFactorsByAveraging) {
  std::vector<glm::dvec3> floor{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_NEAR(area_form_factor(floor, {0, 0, 1}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}, 12), 0.199825,
              0.199825 * 0.005)
      << "opposed unit squares at distance 1 (Howell C-11)";
  EXPECT_NEAR(area_form_factor(floor, {0, 0, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, 16), 0.200044,
              0.200044 * 0.005)
      << "perpendicular squares sharing an edge (Howell C-14)";
}

// A closed box of six faces facing inwards, every face one material.
Scene closed_box(double rho, double e) {
  Scene s;
  MaterialDef m{"furnace", FrameSettings::default_material()};
  m.reflectance = glm::vec3(float(rho));
  m.emission = glm::vec3(float(e));
  s.materials.push_back(m);
  Mesh box;
  const glm::vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  box.positions.assign(c, c + 8);
  // Counter-clockwise seen from inside the box.
  for (std::vector<unsigned> f :
       {std::vector<unsigned>{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1}, {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 5, 6, 2}})
    add_polygon(box, f);
  box.material = 1;
  s.meshes.push_back(box);
  return s;
}

class Radiosity : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::shared_gpu().gpu) renderer = std::make_unique<GpuRenderer>(*test::shared_gpu().gpu);
  }
  std::unique_ptr<GpuRenderer> renderer;  // null: the CPU reference hemicube
};

// Rows of a stored matrix, for solving again without new hemicubes.
FormFactorRow stored_rows(const std::vector<double>& F, size_t n) {
  return [&F, n](uint32_t i) {
    return std::vector<double>(F.begin() + ptrdiff_t(i * n), F.begin() + ptrdiff_t((i + 1) * n));
  };
}

// Two unit squares as a patch scene, one patch each: the floor (facing +z)
// and `other` (corners counter-clockwise as seen from the floor's side).
PatchScene two_squares(const std::vector<glm::vec3>& other) {
  Scene s;
  s.materials.push_back({"grey", FrameSettings::default_material()});
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.positions.insert(m.positions.end(), other.begin(), other.end());
  add_polygon(m, {0, 1, 2, 3});
  add_polygon(m, {4, 5, 6, 7});
  s.meshes.push_back(m);
  return make_patches(s, 2.0);
}

TEST_F(Radiosity, GaussPointRowsGiveAreaFormFactors) {
  // hemicube_rows with 4 x 4 Gauss points on the floor patch: Howell's values.
  const HemicubeWeights w = hemicube_weights(256);
  for (auto [other, want, what] :
       {std::tuple{std::vector<glm::vec3>{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}, 0.199825, "opposed (C-11)"},
        std::tuple{std::vector<glm::vec3>{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, 0.200044,
                   "perpendicular (C-14)"}}) {
    const PatchScene p = two_squares(other);
    ASSERT_EQ(p.patches.size(), 2u);
    const HemicubeScene h = hemicube_scene(p);
    EXPECT_NEAR(hemicube_rows(p, h, w, renderer.get(), 4)(0)[1], want, want * 0.005) << what;
    EXPECT_NEAR(hemicube_rows(p, h, w, renderer.get(), 4)(1)[0], want, want * 0.005) << what << ", reciprocal";
  }
}

// Shooting to convergence in the rho = 0.9, E = 1 furnace: the largest
// relative distance of a patch's B from E / (1 - rho) = 10.
double furnace_shooting_error(const PatchScene& p, const std::vector<double>& F) {
  ShootingOptions o;
  o.tolerance = 1e-7;
  o.max_shots = 1000000;
  const ShootingState st = solve_shooting(p, reciprocal_shots(p, stored_rows(F, p.patches.size())), o);
  double worst = 0;
  for (auto& b : st.B) worst = std::max(worst, std::abs(b.r - 10.0) / 10.0);
  return worst;
}

TEST_F(Radiosity, WhiteFurnace) {
  // The white furnace: every B = E / (1 - rho) = 10 for any meshing. Gauss-Seidel
  // gathers with the rows, which sum to exactly 1 in a closed box; shooting
  // distributes with F_ij A_i / A_j, so it rests on reciprocity, which one
  // hemicube at a patch's centroid keeps only to a few percent near the box's
  // edges (the point form factor is not the area's). 3 x 3 hemicubes at Gauss
  // points of each patch estimate the area form factor and keep it.
  const Scene s = closed_box(0.9, 1.0);
  const PatchScene p = make_patches(s, 1.0 / (16 * 16) * 1.0001);  // 16 x 16 patches per face
  const size_t n = p.patches.size();
  ASSERT_EQ(n, 6u * 16 * 16);
  const HemicubeScene h = hemicube_scene(p);
  const HemicubeWeights w = hemicube_weights(256);
  std::vector<double> F = form_factor_matrix(p, hemicube_rows(p, h, w, renderer.get(), 3));
  for (size_t i = 0; i < n; ++i) {
    double row = 0;
    for (size_t j = 0; j < n; ++j) row += F[i * n + j];
    ASSERT_NEAR(row, 1.0, 1e-9) << "a closed box: every cell of every hemicube sees a patch";
  }
  std::vector<glm::dvec3> B;
  solve_gauss_seidel(p, F, 1e-6, B);
  for (auto& b : B) ASSERT_NEAR(b.r, 10.0, 10.0 * 0.002) << "Gauss-Seidel";
  const double worst = furnace_shooting_error(p, F);
  EXPECT_LT(worst, 0.002) << "shooting in the furnace, worst patch";
  std::printf("white furnace, %zu patches, N = 256, 3 x 3 hemicubes: shooting's worst patch %.3f%% from 10\n", n,
              worst * 100);
}

TEST_F(Radiosity, OneCentroidHemicubeBreaksReciprocityNearEdges) {
  // The textbook's single hemicube per patch, for the record and as the reason for
  // --hemicube-points: shooting in the same furnace (384 patches, N = 128) is
  // off by several percent, 3 x 3 Gauss points bring it under 0.2%.
  const PatchScene p = make_patches(closed_box(0.9, 1.0), 1.0 / (8 * 8) * 1.0001);
  const HemicubeScene h = hemicube_scene(p);
  const HemicubeWeights w = hemicube_weights(128);
  double worst[2] = {0, 0};
  for (int k : {1, 3}) {
    worst[k / 3] = furnace_shooting_error(p, form_factor_matrix(p, hemicube_rows(p, h, w, renderer.get(), k)));
  }
  EXPECT_GT(worst[0], 0.02) << "one hemicube at the centroid";
  EXPECT_LT(worst[1], 0.002) << "3 x 3 Gauss points";
  std::printf("white furnace, 384 patches, N = 128: shooting's worst patch %.2f%% (1 hemicube), %.3f%% (3 x 3)\n",
              worst[0] * 100, worst[1] * 100);
}

TEST_F(Radiosity, ClosedCubeOnePatchPerFace) {
  // The closed cube (one patch a face, exact factors from Howell's catalogue): top face E = 1, rho = 0.5 everywhere.
  Scene s = closed_box(0.5, 0.0);
  MaterialDef top = s.materials[1];
  top.emission = glm::vec3(1.0f);
  s.materials.push_back(top);
  s.meshes[0].tri_materials = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  s.meshes[0].tri_materials[2] = s.meshes[0].tri_materials[3] = 2;  // the face at z = 1 emits
  const PatchScene p = make_patches(s, 2.0);
  ASSERT_EQ(p.patches.size(), 6u);
  const HemicubeScene h = hemicube_scene(p);
  // Area form factors by hemicubes at one point are too rough here; the oracle
  // values follow from the exact factors (opposite 0.19982490, adjacent 0.20004378).
  std::vector<double> F(36, 0.20004378);
  for (int i = 0; i < 6; ++i) F[i * 6 + i] = 0, F[i * 6 + (i ^ 1)] = 0.19982490;
  std::vector<glm::dvec3> B;
  solve_gauss_seidel(p, F, 1e-12, B);
  EXPECT_NEAR(B[1].r, 1.090909, 1e-5) << "the emitting face";
  EXPECT_NEAR(B[0].r, 0.181746, 1e-5) << "the opposite face";
  for (int side : {2, 3, 4, 5}) EXPECT_NEAR(B[side].r, 0.181836, 1e-5);
  (void)h;
}

TEST_F(Radiosity, CornellShootingAgreesWithGaussSeidelAndKeepsItsInvariants) {
  Scene s = load_scene(std::string(VKSCAN_SCENES) + "/cornell.json");
  const PatchScene p = make_patches(s, 15000);
  const size_t n = p.patches.size();
  ASSERT_GT(n, 60u);
  const HemicubeScene h = hemicube_scene(p);
  const HemicubeWeights w = hemicube_weights(64);
  std::vector<double> F = form_factor_matrix(p, hemicube_rows(p, h, w, renderer.get()));
  // The same form factors as shooting uses: F'_ji = F_ij A_i / A_j (reciprocity).
  std::vector<double> reciprocal(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) reciprocal[j * n + i] = F[i * n + j] * p.patches[i].area / p.patches[j].area;
  std::vector<glm::dvec3> gs, gathered;
  solve_gauss_seidel(p, reciprocal, 1e-12, gs);
  solve_gauss_seidel(p, F, 1e-12, gathered);

  ShootingOptions o;
  o.tolerance = 1e-9;
  std::vector<glm::dvec3> shot(n, glm::dvec3(0.0));  // sum of dB_i at the moments i shot
  double last_unshot = 1e300;
  int checked = 0;
  o.on_shot = [&](const ShootingState& st, uint32_t i, const std::vector<double>& row) {
    for (size_t j = 0; j < n; ++j) EXPECT_EQ(row[j], F[i * n + j] * (p.patches[i].area / p.patches[j].area));
    EXPECT_LE(st.unshot, last_unshot * (1 + 1e-12)) << "unshot power never grows";
    last_unshot = st.unshot;
    // B_i - dB_i is all that patch i has shot so far; the invariant of
    // The progressive-refinement invariant with F_ji = F_ij A_i / A_j (reciprocity, as shooting uses it).
    if (st.shots % 25 == 0) {
      for (size_t j = 0; j < n; ++j) {
        glm::dvec3 want = p.patches[j].emission;
        for (size_t k = 0; k < n; ++k)
          want +=
              p.patches[j].reflectance * F[k * n + j] * (p.patches[k].area / p.patches[j].area) * (st.B[k] - st.dB[k]);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(st.B[j][c], want[c], 1e-9 * (1 + std::abs(want[c])));
      }
      ++checked;
    }
    // Energy balance: emitted = absorbed + escaped + unshot.
    glm::dvec3 emitted(0.0), balance = st.escaped;
    for (size_t j = 0; j < n; ++j) {
      emitted += p.patches[j].emission * p.patches[j].area;
      balance += (glm::dvec3(1.0) - p.patches[j].reflectance) * st.received[j] + st.dB[j] * p.patches[j].area;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(balance[c], emitted[c], 1e-4 * emitted[c]);
    return true;
  };
  ShootingState st = solve_shooting(p, reciprocal_shots(p, hemicube_rows(p, h, w, renderer.get())), o);
  EXPECT_GT(checked, 3);
  double differs = 0, top = 0;
  for (size_t j = 0; j < n; ++j) top = std::max(top, luminance(gs[j]));
  for (size_t j = 0; j < n; ++j) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(st.B[j][c], gs[j][c], 1e-4 * gs[j][c] + 1e-9);
    if (p.patches[j].emission == glm::dvec3(0.0))
      differs = std::max(differs, std::abs(luminance(gathered[j]) - luminance(gs[j])) / top);
  }
  std::printf(
      "cornell, %zu patches: gathering instead of shooting form factors moves B by up to %.2f%% of the "
      "brightest patch\n",
      n, differs * 100);
}

class RadiosityGpu : public test::GpuTest {};

TEST_F(RadiosityGpu, SameItemBufferAsTheReference) {
  Scene s = load_scene(std::string(VKSCAN_SCENES) + "/cornell.json");
  const PatchScene p = make_patches(s, 8000);
  const HemicubeScene h = hemicube_scene(p);
  const HemicubeWeights w = hemicube_weights(64);
  GpuRenderer r(*gpu);
  for (uint32_t i : {0u, 7u, uint32_t(p.patches.size() / 2), uint32_t(p.patches.size() - 1)}) {
    const Patch& q = p.patches[i];
    for (const Frame& f : hemicube_frames(h, q.centroid, q.normal, 64))
      EXPECT_TRUE(r.render(f).zbuf == rasterize(f)) << "patch " << i;
    EXPECT_EQ(hemicube_row(h, w, q.centroid, q.normal, &r), hemicube_row(h, w, q.centroid, q.normal, nullptr));
  }
}

}  // namespace
}  // namespace vks
