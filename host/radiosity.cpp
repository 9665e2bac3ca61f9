#include "radiosity.h"

#include "../shaders/shared/hemicube.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// F(centroid of patch i -> patch j) for all j; F_ii = 0 (a planar patch cannot see itself).
FormFactorRow hemicube_rows(const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w,
                            GpuRenderer* gpu) {
  return [&p, &h, &w, gpu](uint32_t i) {
    std::vector<uint64_t> fixed = hemicube_row(h, w, p.patches[i].centroid, p.patches[i].normal, gpu);
    std::vector<double> row(fixed.size());
    for (size_t j = 0; j < fixed.size(); ++j) row[j] = double(fixed[j]) / HEMICUBE_UNIT_SCALE;
    row[i] = 0;
    return row;
  };
}

ShootingState solve_shooting(const PatchScene& p, const FormFactorRow& rows, const ShootingOptions& o) {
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
    uint32_t i = 0;
    double best = -1;
    for (size_t k = 0; k < n; ++k) {
      double power = luminance(s.dB[k]) * p.patches[k].area;
      if (power > best) best = power, i = uint32_t(k);
    }
    const std::vector<double> row = rows(i);
    const glm::dvec3 shot = s.dB[i];
    const double ai = p.patches[i].area;
    double seen = 0;
    for (size_t j = 0; j < n; ++j) {
      if (row[j] == 0) continue;
      seen += row[j];
      const glm::dvec3 dr = p.patches[j].reflectance * shot * (row[j] * ai / p.patches[j].area);
      s.dB[j] += dr;
      s.B[j] += dr;
      s.received[j] += shot * (row[j] * ai);
    }
    s.escaped += shot * (ai * (1.0 - seen));
    s.dB[i] = glm::dvec3(0.0);
    ++s.shots;
    s.unshot = 0;
    for (size_t k = 0; k < n; ++k) s.unshot += luminance(s.dB[k]) * p.patches[k].area;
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
