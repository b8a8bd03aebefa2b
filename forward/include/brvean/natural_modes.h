// Natural frequencies and mode shapes of a bridge model: K phi = w^2 M phi,
// lowest N, by Spectra's shift-and-invert Lanczos with the shifted stiffness
// factored once by CHOLMOD. Mode shapes are mass-normalised (phi^T M phi = 1).
#pragma once

#include <string>
#include <vector>

#include "brvean/bridge_model.h"
#include "brvean/errors.h"
#include "brvean/sparse_solver.h"

namespace brvean {

struct ModeLabel {
  std::string kind;   // bending | torsion | transverse_bending | in_plane | mixed
  int half_waves = 0;  // longitudinal half-waves of the vertical deflection
};

struct NaturalModes {
  Vector omega;     // rad/s ascending
  Matrix shapes;    // columns, mass-normalised
  std::vector<ModeLabel> labels;
  Vector frequencies_hz() const;
};

// Throws RunError if the eigen solver does not converge. `label`: classify
// each mode (costs a deflection lookup per deck node and mode). `k_factor`
// (optional): the model's stiffness already factored, which the solve then
// uses instead of factoring K itself (PrepareBridge keeps one).
NaturalModes SolveNaturalModes(const BridgeModel& model, int count, bool label = true,
                               const SparseSpdSolver* k_factor = nullptr);

// Rayleigh damping C = alpha M + beta K with the same ratio at two circular
// frequencies (Clough & Penzien Eq. 12-40).
struct RayleighCoefficients {
  double alpha = 0.0, beta = 0.0;
};
RayleighCoefficients RayleighDamping(double ratio, double omega_i, double omega_j);

// Label a mode from its deck deflection field.
ModeLabel LabelMode(const BridgeModel& model, const Vector& phi);

}  // namespace brvean
