// Radiosity (textbook 20): B_i = E_i + rho_i sum_j F_ij B_j over the patches, with
// form factors from hemicubes, solved by progressive refinement (shooting, as
// the textbook's pseudocode) or by Gauss-Seidel on the full system.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/hemicube.h"
#include "radiosity/patches.h"

namespace vks {

// Builds the hemicube scene (all patch triangles in one WC mesh).
HemicubeScene hemicube_scene(const PatchScene& patches);

double luminance(const glm::dvec3& c);

struct ShootingState {
  std::vector<glm::dvec3> B, dB;  // radiosity and unshot radiosity per patch
  uint64_t shots = 0;
  double emitted = 0;  // sum of lum(E_i) A_i
  double unshot = 0;   // sum of lum(dB_i) A_i
  // Energy bookkeeping (power per channel): what the shots delivered to each
  // patch, and what left the scene through the open parts of the hemicubes.
  // Emitted = sum (1 - rho_j) received_j + escaped + sum dB_j A_j, exactly.
  std::vector<glm::dvec3> received;
  glm::dvec3 escaped{0.0};
};

// Where a solve's time goes, added up: the hemicubes, the closed-form factors
// with their visibility, choosing each shooter (and the unshot total), and
// handing out its shot.
struct RadiosityTimes {
  HemicubeTimes hemicube;
  double closed_form_ms = 0, select_ms = 0, update_ms = 0;
};

struct ShootingOptions {
  double tolerance = 0.01;  // stop when unshot < tolerance x emitted
  uint64_t max_shots = 0;   // 0: 100 x the number of patches
  // Called after every shot; return false to stop.
  std::function<bool(const ShootingState&, uint32_t shooter, const std::vector<double>& row)> on_shot;
  RadiosityTimes* times = nullptr;
};

// The form factors F_ij of patch i to every patch j (F_ii = 0): what i gathers.
using FormFactorRow = std::function<std::vector<double>(uint32_t i)>;
// What a shot from patch i gives every patch j per unit of i's radiosity:
// F_ji, the form factor from j to i (entry i is 0).
using ShotRow = std::function<std::vector<double>(uint32_t i)>;

// Rows by hemicubes rendered by `gpu` or the CPU reference: one at the patch's
// centroid (points = 1, the textbook's), or averaged over points x points spread
// over the patch, an estimate of the area form factor that keeps reciprocity
// far better (what reciprocal_shots relies on).
FormFactorRow hemicube_rows(const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w, GpuRenderer* gpu,
                            int points = 1, RadiosityTimes* times = nullptr);

// The textbook's shot: F_ji = F_ij A_i / A_j from i's row (reciprocity).
ShotRow reciprocal_shots(const PatchScene& p, FormFactorRow rows);

// The defaults: form factors in closed form, the hemicube deciding visibility
// (closed_form.h): the shot of patch i gives F_ji = V_ij F(c_j -> P_i), with
// V_ij whether i's hemicube sees c_j (with points > 1: the share of i's
// points x points hemicubes that do).
ShotRow closed_form_shots(const PatchScene& p, const HemicubeScene& h, const HemicubeWeights& w, GpuRenderer* gpu,
                          int points = 1, RadiosityTimes* times = nullptr);

// Progressive refinement: B = dB = E; repeatedly shoot from the patch with the
// largest unshot power lum(dB_i) A_i: dR = rho_j dB_i F_ji into dB_j and B_j,
// then dB_i = 0. Only one row exists at a time.
ShootingState solve_shooting(const PatchScene& p, const ShotRow& rows, const ShootingOptions& options);

// The largest n whose n x n form factors (doubles) Gauss-Seidel keeps in memory.
constexpr size_t kGaussSeidelMaxPatches = 16384;

// The full matrix of form factors, one hemicube per patch (row i: F_ij).
std::vector<double> form_factor_matrix(const PatchScene& p, const FormFactorRow& rows,
                                       const std::function<void(size_t)>& progress = {});

// The same from shots: row j gathers F_ji from every shot i, so that
// Gauss-Seidel solves the very system shooting does (with closed-form shots,
// visibility decided by each source's hemicube in both).
std::vector<double> gathering_matrix(const PatchScene& p, const ShotRow& shots,
                                     const std::function<void(size_t)>& progress = {});

// Gauss-Seidel on (I - rho F) B = E per channel, until max |E - (I - rho F) B|
// falls below tolerance x max E. Returns the iterations used.
int solve_gauss_seidel(const PatchScene& p, const std::vector<double>& F, double tolerance, std::vector<glm::dvec3>& B);

// Cohen et al. 1988: ambient = R sum dB_i A_i / sum A_i, R = 1 / (1 - rho_avg)
// with rho_avg the area-weighted reflectance; displayed B_i + rho_i ambient.
glm::dvec3 ambient_term(const PatchScene& p, const std::vector<glm::dvec3>& dB);

// Vertex radiosities: the area-weighted mean of the patches around each vertex.
std::vector<glm::dvec3> vertex_radiosity(const PatchScene& p, const std::vector<glm::dvec3>& B);

}  // namespace vks
