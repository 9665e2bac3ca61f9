#include "radiosity/radiosity.h"

#include "util/clock.h"
#include "radiosity/closed_form.h"
#include "util/parallel.h"
#include "shaders/shared/hemicube.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace vks {

HemicubeScene hemicube_scene(const PatchScene& p) {
  HemicubeScene h;
  for (auto& v : p.vertices) h.mesh.positions.push_back(glm::vec3(v));
  h.mesh.triangles = p.triangles;
  h.tri_patch = p.tri_patch;
  h.patches = uint32_t(p.patches.size());
  h.near = p.extent * 1e-6;
  h.far = p.extent * 4;
  return h;
}

double luminance(const glm::dvec3& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

namespace {

struct SamplePoint {
  glm::dvec3 p;
  double weight;  // the share of the patch's area it stands for
};

// The k-point Gauss-Legendre rule on [0, 1]: nodes and weights (Newton on P_k).
using Rule = std::vector<std::pair<double, double>>;  // nodes and weights on [0, 1]
Rule gauss_legendre(int k) {
  Rule rule;
  for (int i = 0; i < k; ++i) {
    double x = std::cos(3.14159265358979323846 * (i + 0.75) / (k + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;  // P_0, P_1, then up to P_k by Bonnet's recursion
      for (int n = 2; n <= k; ++n) std::tie(p0, p1) = std::pair(p1, ((2 * n - 1) * x * p1 - (n - 1) * p0) / n);
      dp = k * (x * p1 - p0) / (x * x - 1);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-15) break;
    }
    rule.push_back({(1 - x) / 2, 1 / ((1 - x * x) * dp * dp)});  // on [0, 1]: weights sum to 1
  }
  return rule;
}

// Points spread over a patch (weights sum to 1) for the area form factor
// F_ij = (1/A_i) integral over A_i of F(x -> A_j): a k x k Gauss-Legendre
// product rule on the quad (a, b, c), (a, c, d) through its bilinear map, or
// on each triangle through the collapsed square (u, v (1 - u)); k = 1 is the
// textbook's one hemicube at the centroid. Gauss points, not cell centres: in the
// white furnace (test_radiosity) k = 3 puts shooting within 0.06% of E/(1 - rho)
// where k = 4 cell centres leave 0.3%.
std::vector<SamplePoint> patch_points(const PatchScene& p, uint32_t patch, uint32_t first_tri, const Rule& rule) {
  if (rule.size() == 1) return {{p.patches[patch].centroid, 1.0}};
  auto corner = [&](uint32_t t, int c) { return p.vertices[p.triangles[t][c]]; };
  std::vector<SamplePoint> out;
  const bool two = first_tri + 1 < p.triangles.size() && p.tri_patch[first_tri + 1] == patch;
  if (two && p.triangles[first_tri + 1].x == p.triangles[first_tri].x &&
      p.triangles[first_tri + 1].y == p.triangles[first_tri].z) {
    const glm::dvec3 a = corner(first_tri, 0), b = corner(first_tri, 1), c = corner(first_tri, 2),
                     d = corner(first_tri + 1, 2);
    for (auto [v, wv] : rule)
      for (auto [u, wu] : rule) {
        const glm::dvec3 du = (1 - v) * (b - a) + v * (c - d), dv = (1 - u) * (d - a) + u * (c - b);
        out.push_back({(1 - u) * (1 - v) * a + u * (1 - v) * b + u * v * c + (1 - u) * v * d,
                       wu * wv * glm::length(glm::cross(du, dv))});
      }
  } else {
    for (uint32_t t = first_tri; t < p.triangles.size() && p.tri_patch[t] == patch; ++t) {
      const glm::dvec3 a = corner(t, 0), e1 = corner(t, 1) - a, e2 = corner(t, 2) - a;
      const double area2 = glm::length(glm::cross(e1, e2));
      for (auto [u, wu] : rule)
        for (auto [v, wv] : rule) out.push_back({a + u * e1 + v * (1 - u) * e2, wu * wv * (1 - u) * area2});
    }
  }
  double total = 0;
  for (auto& s : out) total += s.weight;
  for (auto& s : out) s.weight /= total;
  return out;
}

// Hemicube s of a patch turned by the golden angle from the last (none for k = 1).
double spin_of(size_t s) { return 2.399963229728653 * double(s); }

// The hemicube row of patch i averaged over its sample points.
std::vector<double> averaged_row(const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w,
                                 GpuRenderer* gpu, uint32_t i, const std::vector<SamplePoint>& points,
                                 HemicubeTimes* times) {
  std::vector<double> row(p.patches.size(), 0.0);
  for (size_t s = 0; s < points.size(); ++s) {
    std::vector<uint64_t> fixed = hemicube_row(h, w, points[s].p, p.patches[i].normal, gpu, spin_of(s), times);
    for (size_t j = 0; j < fixed.size(); ++j) row[j] += points[s].weight * (double(fixed[j]) / HEMICUBE_UNIT_SCALE);
  }
  row[i] = 0;
  return row;
}

}  // namespace

// F(patch i -> patch j) for all j, averaged over hemicubes at k x k points of
// patch i; F_ii = 0 (a planar patch cannot see itself).
FormFactorRow hemicube_rows(const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w, GpuRenderer* gpu,
                            int k, RadiosityTimes* times) {
  if (k < 1 || k > 16) throw std::invalid_argument("--hemicube-points must lie in [1, 16]");
  const PatchTriangles t = patch_triangles(p);
  const Rule rule = gauss_legendre(k);
  return [&p, &h, &w, gpu, rule, t, times](uint32_t i) {
    return averaged_row(p, h, w, gpu, i, patch_points(p, i, t.first[i], rule), times ? &times->hemicube : nullptr);
  };
}

ShotRow reciprocal_shots(const PatchScene& p, FormFactorRow rows) {
  return [&p, rows = std::move(rows)](uint32_t i) {
    std::vector<double> row = rows(i);
    for (size_t j = 0; j < row.size(); ++j) row[j] *= p.patches[i].area / p.patches[j].area;
    return row;
  };
}

ShotRow closed_form_shots(const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w, GpuRenderer* gpu,
                          int k, RadiosityTimes* times) {
  if (k < 1 || k > 16) throw std::invalid_argument("--hemicube-points must lie in [1, 16]");
  const Rule rule = gauss_legendre(k);
  auto scene = std::make_shared<const VisibilityScene>(p, h.tri_patch);
  // Each receiver's visibility points: 2 x 2 Gauss points, so that a shadow's
  // edge across a patch shades it in quarters, not all or nothing.
  auto targets = std::make_shared<std::vector<std::vector<SamplePoint>>>();
  for (uint32_t j = 0; j < p.patches.size(); ++j)
    targets->push_back(patch_points(p, j, scene->t.first[j], gauss_legendre(2)));
  return [&p, &h, &w, gpu, rule, scene, targets, times](uint32_t i) {
    const std::vector<SamplePoint> points = patch_points(p, i, scene->t.first[i], rule);
    const Patch& shooter = p.patches[i];
    std::vector<HemicubeView> views(points.size());
    std::vector<PointVisibility> sees;
    for (size_t s = 0; s < points.size(); ++s) {
      views[s] =
          hemicube_view(h, w.n, points[s].p, shooter.normal, gpu, spin_of(s), times ? &times->hemicube : nullptr);
      sees.emplace_back(views[s], *scene);
    }
    const auto t0 = Clock::now();
    std::vector<double> row(p.patches.size(), 0.0);
    parallel_for(
        p.patches.size(),
        [&](size_t j) {
          const Patch& receiver = p.patches[j];
          if (j == i || glm::dot(receiver.centroid - shooter.centroid, shooter.normal) <= 0) return;
          double visible = 0;  // the share of (i's point, j's point) pairs in sight of each other
          for (size_t s = 0; s < points.size(); ++s)
            for (const SamplePoint& y : (*targets)[j])
              if (sees[s].sees(i, uint32_t(j), y.p)) visible += points[s].weight * y.weight;
          if (visible > 0)
            row[j] = visible * point_patch_form_factor(p, scene->t, receiver.centroid, receiver.normal, i);
        },
        256);
    if (times) times->closed_form_ms += ms_since(t0);
    return row;
  };
}

std::vector<double> gathering_matrix(const PatchScene& p, const ShotRow& shots,
                                     const std::function<void(size_t)>& progress) {
  std::vector<double> F = form_factor_matrix(p, shots, progress);
  const size_t n = p.patches.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) std::swap(F[i * n + j], F[j * n + i]);
  return F;
}

ShootingState solve_shooting(const PatchScene& p, const ShotRow& rows, const ShootingOptions& o) {
  const size_t n = p.patches.size();
  ShootingState s;
  s.received.assign(n, glm::dvec3(0.0));
  for (const Patch& q : p.patches) {
    s.B.push_back(q.emission), s.dB.push_back(q.emission);
    s.emitted += luminance(q.emission) * q.area;
  }
  s.unshot = s.emitted;
  if (!(s.emitted > 0)) throw std::invalid_argument("the scene emits no light: give a material an emission");
  const uint64_t max_shots = o.max_shots ? o.max_shots : 100 * uint64_t(n);
  while (s.unshot > o.tolerance * s.emitted && s.shots < max_shots) {
    auto t0 = Clock::now();
    uint32_t i = 0;
    double best = -1;
    for (size_t k = 0; k < n; ++k) {
      double power = luminance(s.dB[k]) * p.patches[k].area;
      if (power > best) best = power, i = uint32_t(k);
    }
    if (o.times) o.times->select_ms += ms_since(t0);
    const std::vector<double> row = rows(i);
    t0 = Clock::now();
    const glm::dvec3 shot = s.dB[i];
    const double ai = p.patches[i].area;
    double seen = 0;
    for (size_t j = 0; j < n; ++j) {
      if (row[j] == 0) continue;
      const double aj = p.patches[j].area;
      seen += row[j] * aj;  // power, in units of the shot's radiosity
      const glm::dvec3 dr = p.patches[j].reflectance * shot * row[j];
      s.dB[j] += dr;
      s.B[j] += dr;
      s.received[j] += shot * (row[j] * aj);
    }
    s.escaped += shot * (ai - seen);
    s.dB[i] = glm::dvec3(0.0);
    ++s.shots;
    if (o.times) o.times->update_ms += ms_since(t0), t0 = Clock::now();
    s.unshot = 0;
    for (size_t k = 0; k < n; ++k) s.unshot += luminance(s.dB[k]) * p.patches[k].area;
    if (o.times) o.times->select_ms += ms_since(t0);
    if (o.on_shot && !o.on_shot(s, i, row)) break;
  }
  return s;
}

std::vector<double> form_factor_matrix(const PatchScene& p, const FormFactorRow& rows,
                                       const std::function<void(size_t)>& progress) {
  const size_t n = p.patches.size();
  if (n > kGaussSeidelMaxPatches)
    throw std::invalid_argument("--solver gauss-seidel keeps all n^2 form factors: " + std::to_string(n) +
                                " patches need " + std::to_string(double(n) * n * 8 / (1 << 30)) +
                                " GiB, the limit is " + std::to_string(kGaussSeidelMaxPatches) +
                                " patches (2 GiB); use --solver shooting or a larger --max-patch-area");
  std::vector<double> F(n * n);
  for (uint32_t i = 0; i < n; ++i) {
    std::vector<double> row = rows(i);
    std::copy(row.begin(), row.end(), F.begin() + ptrdiff_t(i * n));
    if (progress) progress(i + 1);
  }
  return F;
}

int solve_gauss_seidel(const PatchScene& p, const std::vector<double>& F, double tolerance,
                       std::vector<glm::dvec3>& B) {
  const size_t n = p.patches.size();
  B.assign(n, glm::dvec3(0.0));
  double emax = 0;
  for (const Patch& q : p.patches) emax = std::max({emax, q.emission.r, q.emission.g, q.emission.b});
  if (!(emax > 0)) throw std::invalid_argument("the scene emits no light: give a material an emission");
  for (size_t i = 0; i < n; ++i) B[i] = p.patches[i].emission;
  for (int it = 1; it <= 10000; ++it) {
    // One sweep: x_i = (b_i - sum_{j != i} A_ij x_j) / A_ii with A = I - rho F.
    for (size_t i = 0; i < n; ++i) {
      glm::dvec3 gathered(0.0);
      const double* row = &F[i * n];
      for (size_t j = 0; j < n; ++j)
        if (j != i) gathered += row[j] * B[j];
      const glm::dvec3 rho = p.patches[i].reflectance;
      B[i] = (p.patches[i].emission + rho * gathered) / (glm::dvec3(1.0) - rho * row[i]);
    }
    double residual = 0;  // max |b - A x|
    for (size_t i = 0; i < n; ++i) {
      glm::dvec3 ax = B[i];
      const double* row = &F[i * n];
      for (size_t j = 0; j < n; ++j) ax -= p.patches[i].reflectance * row[j] * B[j];
      glm::dvec3 r = glm::abs(p.patches[i].emission - ax);
      residual = std::max({residual, r.r, r.g, r.b});
    }
    if (residual <= tolerance * emax) return it;
  }
  throw std::runtime_error("Gauss-Seidel did not converge in 10000 sweeps (is some reflectance >= 1?)");
}

glm::dvec3 ambient_term(const PatchScene& p, const std::vector<glm::dvec3>& dB) {
  glm::dvec3 rho_area(0.0), unshot(0.0);
  double area = 0;
  for (size_t i = 0; i < p.patches.size(); ++i) {
    rho_area += p.patches[i].reflectance * p.patches[i].area;
    unshot += dB[i] * p.patches[i].area;
    area += p.patches[i].area;
  }
  const glm::dvec3 rho_avg = rho_area / area;
  return unshot / area / (glm::dvec3(1.0) - rho_avg);
}

std::vector<glm::dvec3> vertex_radiosity(const PatchScene& p, const std::vector<glm::dvec3>& B) {
  std::vector<glm::dvec3> sum(p.vertices.size(), glm::dvec3(0.0));
  std::vector<double> weight(p.vertices.size(), 0.0);
  for (size_t t = 0; t < p.triangles.size(); ++t) {
    const uint32_t patch = p.tri_patch[t];
    // A patch counts once at each of its vertices, with its area.
    for (unsigned v : {p.triangles[t].x, p.triangles[t].y, p.triangles[t].z}) {
      bool again = t > 0 && p.tri_patch[t - 1] == patch &&
                   (p.triangles[t - 1].x == v || p.triangles[t - 1].y == v || p.triangles[t - 1].z == v);
      if (again) continue;
      sum[v] += B[patch] * p.patches[patch].area;
      weight[v] += p.patches[patch].area;
    }
  }
  for (size_t v = 0; v < sum.size(); ++v)
    if (weight[v] > 0) sum[v] /= weight[v];
  return sum;
}

}  // namespace vks
