// The default form factors (closed form where the hemicube sees a patch)
// against closed forms: Lambert's formula, Howell's area factors, the white
// furnace for any meshing of a closed box with both solvers, and shooting
// against Gauss-Seidel on the Cornell box.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "radiosity/closed_form.h"
#include "radiosity/radiosity.h"
#include "support.h"

namespace vks {
namespace {

TEST(ClosedForm, LambertsFormula) {
  const glm::dvec3 o(0.0), up(0, 0, 1);
  // A square centred above at distance = side, and = side / 2 (the contour formula's values).
  for (auto [half, want] : {std::pair{0.5, 0.239456}, std::pair{1.0, 0.554126}}) {
    const std::vector<glm::dvec3> square{{-half, -half, 1}, {half, -half, 1}, {half, half, 1}, {-half, half, 1}};
    EXPECT_NEAR(point_polygon_form_factor(o, up, square), want, 1e-6);
    std::vector<glm::dvec3> reversed(square.rbegin(), square.rend());
    EXPECT_NEAR(point_polygon_form_factor(o, up, reversed), want, 1e-6) << "either winding";
  }
  // A wall standing across the tangent plane counts with its upper half only.
  const std::vector<glm::dvec3> wall{{-1, 1, -1}, {1, 1, -1}, {1, 1, 1}, {-1, 1, 1}};
  const std::vector<glm::dvec3> upper{{-1, 1, 0}, {1, 1, 0}, {1, 1, 1}, {-1, 1, 1}};
  EXPECT_GT(point_polygon_form_factor(o, up, upper), 0.05);
  EXPECT_NEAR(point_polygon_form_factor(o, up, wall), point_polygon_form_factor(o, up, upper), 1e-12);
  const std::vector<glm::dvec3> below{{-1, 1, -2}, {1, 1, -2}, {0, 1, -1}};
  EXPECT_EQ(point_polygon_form_factor(o, up, below), 0.0) << "wholly behind";
}

TEST(ClosedForm, GaussPointsOnTheReceiverGiveHowellsAreaFactors) {
  // Area factors as the average of closed-form point factors over 5 x 5 Gauss
  // points: perpendicular unit squares sharing an edge (Howell C-14) and opposed
  // ones at distance 1 (C-11), to 1e-6 (the integrand is smooth enough).
  const double g[5] = {0.0469100770306680, 0.2307653449471585, 0.5, 0.7692346550528415, 0.9530899229693320};
  const double wg[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444, 0.2393143352496832,
                        0.1184634425280945};
  for (auto [other, want] :
       {std::pair{std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, 0.200043776},
        std::pair{std::vector<glm::dvec3>{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}, 0.199824896}}) {
    double sum = 0;
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b < 5; ++b) sum += wg[a] * wg[b] * point_polygon_form_factor({g[a], g[b], 0}, {0, 0, 1}, other);
    EXPECT_NEAR(sum, want, want * 1e-5);
  }
}

// A closed unit box facing inwards, face f meshed into m[f] x m[f] square
// patches (faces of different densities meet in T-junctions: still closed).
PatchScene gridded_box(double rho, const std::array<int, 6>& m) {
  Scene s;
  MaterialDef mat{"furnace", FrameSettings::default_material()};
  mat.reflectance = glm::vec3(float(rho));
  mat.emission = glm::vec3(1.0f);
  s.materials.push_back(mat);
  // Origin and the two edges of each face, u x v pointing into the box.
  const glm::vec3 faces[6][3] = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}},
                                 {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},
                                 {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}};
  Mesh box;
  for (int f = 0; f < 6; ++f) {
    const auto& [o, u, v] = faces[f];
    const int n = m[f];
    const unsigned base = unsigned(box.positions.size());
    for (int b = 0; b <= n; ++b)
      for (int a = 0; a <= n; ++a) box.positions.push_back(o + u * (float(a) / n) + v * (float(b) / n));
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const unsigned c = base + unsigned(b * (n + 1) + a);
        add_polygon(box, {c, c + 1, c + unsigned(n) + 2, c + unsigned(n) + 1});
      }
  }
  box.material = 1;
  s.meshes.push_back(box);
  return make_patches(s, 2.0);  // every quad one patch
}

class ClosedFormRadiosity : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::shared_gpu().gpu) renderer = std::make_unique<GpuRenderer>(*test::shared_gpu().gpu);
  }
  // Both matrices by the defaults: one hemicube of N at each centroid, closed form.
  void factor(const PatchScene& p, int hemicube) {
    const size_t n = p.patches.size();
    const HemicubeScene h = hemicube_scene(p);
    const HemicubeWeights w = hemicube_weights(hemicube);
    gather = gathering_matrix(p, closed_form_shots(p, h, w, renderer.get()));
    shot = gather;  // row i: what i's shot gives every j, F_ji
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) shot[i * n + j] = gather[j * n + i];
  }
  ShotRow stored_shots(size_t n) const {
    return [this, n](uint32_t i) {
      return std::vector<double>(shot.begin() + ptrdiff_t(i * n), shot.begin() + ptrdiff_t((i + 1) * n));
    };
  }
  std::unique_ptr<GpuRenderer> renderer;  // null: the CPU reference hemicube
  std::vector<double> gather, shot;
};

// Shooting to convergence: far below the 0.5% compared against.
ShootingState converged(const PatchScene& p, const ShotRow& rows) {
  ShootingOptions o;
  o.tolerance = 1e-7;
  o.max_shots = 10000000;
  return solve_shooting(p, rows, o);
}

TEST_F(ClosedFormRadiosity, WhiteFurnaceForAnyMeshingWithTheDefaults) {
  // Every B = E / (1 - rho) for any meshing: equal patches (11 x 11 per face)
  // and faces meshed at six densities, rho 0.5 and 0.9, both solvers.
  for (const auto& [what, m] : {std::pair{"equal patches", std::array<int, 6>{11, 11, 11, 11, 11, 11}},
                                std::pair{"mixed sizes", std::array<int, 6>{5, 16, 7, 13, 9, 11}}}) {
    PatchScene p = gridded_box(0.5, m);
    factor(p, 256);
    for (double rho : {0.5, 0.9}) {
      for (Patch& q : p.patches) q.reflectance = glm::dvec3(rho);
      const double want = 1 / (1 - rho);
      std::vector<glm::dvec3> gs;
      solve_gauss_seidel(p, gather, 1e-9, gs);
      const ShootingState st = converged(p, stored_shots(p.patches.size()));
      double worst_gs = 0, worst_shot = 0;
      for (size_t j = 0; j < p.patches.size(); ++j) {
        worst_gs = std::max(worst_gs, std::abs(gs[j].r / want - 1));
        worst_shot = std::max(worst_shot, std::abs(st.B[j].r / want - 1));
      }
      EXPECT_LT(worst_gs, 0.005) << what << ", rho " << rho << ", Gauss-Seidel";
      EXPECT_LT(worst_shot, 0.005) << what << ", rho " << rho << ", shooting";
      std::printf(
          "white furnace, %s (%zu patches), rho %.1f, N = 256: worst patch %.3f%% (Gauss-Seidel), %.3f%% "
          "(shooting)\n",
          what, p.patches.size(), rho, worst_gs * 100, worst_shot * 100);
    }
  }
}

TEST_F(ClosedFormRadiosity, CornellShootingAgreesWithGaussSeidelWithTheDefaults) {
  // The Cornell box with its own settings (patch size, N). Both solvers take
  // the closed-form factors, visibility decided by each source's hemicube, so
  // they solve one system: every patch within 0.5%.
  const Scene s = load_scene(std::string(VKSCAN_SCENES) + "/cornell.json");
  const PatchScene p = make_patches(s, s.radiosity.max_patch_area);
  const size_t n = p.patches.size();
  ASSERT_GT(n, 500u);
  factor(p, s.radiosity.hemicube);
  std::vector<glm::dvec3> gs;
  solve_gauss_seidel(p, gather, 1e-9, gs);
  const ShootingState st = converged(p, stored_shots(n));
  double top = 0, worst = 0;
  for (const glm::dvec3& b : gs) top = std::max({top, b.r, b.g, b.b});
  for (size_t j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(st.B[j][c] - gs[j][c]) / std::max(gs[j][c], 1e-9 * top));
  EXPECT_LT(worst, 0.005);
  std::printf("cornell, %zu patches, N = %d: shooting and Gauss-Seidel differ by up to %.4f%% of a patch's B\n", n,
              s.radiosity.hemicube, worst * 100);
}

uint32_t nearest_patch(const PatchScene& p, const glm::dvec3& at) {
  uint32_t best = 0;
  for (uint32_t j = 1; j < p.patches.size(); ++j)
    if (glm::length(p.patches[j].centroid - at) < glm::length(p.patches[best].centroid - at)) best = j;
  return best;
}

TEST_F(ClosedFormRadiosity, TheHemicubesLimitIsTheClosedForm) {
  // The light's form factor from receivers in full view of it: the closed form
  // against the hemicube at N = 1024 (within 0.4%), where the default N = 128
  // aliases by percents on its 16 small patches seen at a slant.
  const Scene s = load_scene(std::string(VKSCAN_SCENES) + "/cornell.json");
  const PatchScene p = make_patches(s, s.radiosity.max_patch_area);
  const HemicubeScene h = hemicube_scene(p);
  const PatchTriangles t = patch_triangles(p);
  uint32_t light = p.patches.size();
  for (uint32_t i = 0; i < p.patches.size(); ++i)
    if (p.patches[i].emission != glm::dvec3(0.0)) light = std::min(light, p.patches[i].object);
  for (auto [what, at] :
       {std::pair{"back wall", glm::dvec3(278, 450, 559.2)}, std::pair{"green wall", glm::dvec3(0, 450, 280)},
        std::pair{"floor, back left", glm::dvec3(100, 0, 500)}}) {
    const uint32_t j = nearest_patch(p, at);
    const Patch& r = p.patches[j];
    auto light_sum = [&](const std::vector<double>& row) {
      double sum = 0;
      for (uint32_t i = 0; i < p.patches.size(); ++i)
        if (p.patches[i].object == light) sum += row[i];
      return sum;
    };
    std::vector<double> closed(p.patches.size());
    for (uint32_t i = 0; i < p.patches.size(); ++i) closed[i] = point_patch_form_factor(p, t, r.centroid, r.normal, i);
    const double want = light_sum(closed);
    const double fine = light_sum(hemicube_rows(p, h, hemicube_weights(1024), renderer.get())(j));
    const double coarse = light_sum(hemicube_rows(p, h, hemicube_weights(128), renderer.get())(j));
    EXPECT_NEAR(fine, want, want * 0.004) << what;
    std::printf("the light from the %s: closed form %.6f, hemicube N = 1024 %+.3f%%, N = 128 %+.3f%%\n", what, want,
                100 * (fine / want - 1), 100 * (coarse / want - 1));
  }
}

}  // namespace
}  // namespace vks
