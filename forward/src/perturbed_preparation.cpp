// A bridge preparation by first-order perturbation of another. See
// PerturbPreparation in interaction_solver.h.
#include <Eigen/Dense>
#include <cmath>

#include "brvean/interaction_solver.h"
#include "brvean/validation.h"
#include "crossing.h"

namespace brvean {
namespace {

// Block iterations for each mode's part outside the retained modes: the
// first is the mode-acceleration (static) approximation; each further one
// gains a factor lambda_i / lambda_(N+1) on mode i. ASSUMPTION: 3, chosen on
// the small deck's columns against fresh preparations (test
// DeckColumnsMatchCentralDifferencesOfFreshPreparations): girder E 2.6e-4
// with one iteration, 4.4e-5 with three, 4.1e-5 with six; torsion ratio
// 4.7e-3, 2.9e-3, 2.4e-3 (docs/calibration.md).
constexpr int kOutsideIterations = 3;
// First-order theory needs the change's coupling of two modes small against
// their eigenvalue gap.
constexpr double kCouplingToGap = 0.1;
// The largest change taken, |dK| / |K| and |dM| / |M| (Frobenius): a
// finite-difference step is 1e-3; ASSUMPTION: 0.05, where the second order
// is ~0.25% of the change.
constexpr double kLargestChange = 0.05;

// The modes of (K + dK, M + dM) from those of (K, M), to first order; false
// where two modes are too close for it.
bool PerturbedModes(const NaturalModes& modes, const BridgeModel& model, const SparseSpdSolver& k_solver,
                    const SparseMatrix& dk, const SparseMatrix& dm, NaturalModes* out) {
  const Matrix& phi = modes.shapes;
  const int nm = static_cast<int>(phi.cols());
  const Vector lambda = modes.omega.cwiseAbs2();
  // r_i = (dK - lambda_i dM) phi_i; a_ji = phi_j^T r_i.
  const Matrix dm_phi = dm * phi;
  const Matrix r = dk * phi - dm_phi * lambda.asDiagonal();
  const Matrix a = phi.transpose() * r;
  Matrix c = Matrix::Zero(nm, nm);
  for (int i = 0; i < nm; ++i)
    for (int j = 0; j < nm; ++j) {
      if (j == i) {
        c(i, i) = -0.5 * phi.col(i).dot(dm_phi.col(i));  // keeps phi^T M phi = 1
        continue;
      }
      const double gap = lambda(i) - lambda(j);
      if (!(std::abs(a(j, i)) <= kCouplingToGap * std::abs(gap))) return false;
      c(j, i) = a(j, i) / gap;
    }
  // y_i outside the retained modes: (K - lambda_i M) y_i = -r_i on the
  // complement, by y <- P K^-1 (-r + lambda M y), P = I - Phi Phi^T M.
  const SparseMatrix& m = model.mass();
  Matrix y = Matrix::Zero(phi.rows(), nm);
  for (int it = 0; it < kOutsideIterations; ++it) {
    Matrix rhs = -r;
    if (it > 0) rhs.noalias() += (m * y) * lambda.asDiagonal();
    const Matrix x = k_solver.solve(rhs);
    y = x - phi * (phi.transpose() * (m * x));
  }
  out->shapes = phi + phi * c + y;
  out->omega.resize(nm);
  for (int i = 0; i < nm; ++i) {
    const double l = lambda(i) + a(i, i);
    if (!(l > 0) || (i > 0 && !(l > out->omega(i - 1) * out->omega(i - 1)))) return false;  // order kept
    out->omega(i) = std::sqrt(l);
  }
  out->labels = modes.labels;
  return true;
}

}  // namespace

std::shared_ptr<const PreparedBridge> PerturbPreparation(const std::shared_ptr<const PreparedBridge>& base,
                                                         const Config& config) {
  if (!base || base->base || config.analysis.method != SolverMethod::kModal) return nullptr;
  ValidateBridgeConfig(config);
  if (crossing::ModesToPrepare(config) != base->modes.omega.size()) return nullptr;
  auto p = std::make_shared<PreparedBridge>();
  p->key = PreparationKey(config);
  p->model = BuildBridgeModel(config.bridge, RequiredMeshLinesX(config.outputs));
  const BridgeModel& m0 = *base->model;
  if (p->model->dof_count() != m0.dof_count()) return nullptr;
  p->delta_k = SparseMatrix(p->model->stiffness() - m0.stiffness()).pruned();  // entries dK leaves alone: none
  const SparseMatrix dm = SparseMatrix(p->model->mass() - m0.mass()).pruned();
  // A small change only: first order's error grows with its square.
  if (!(p->delta_k.norm() <= kLargestChange * m0.stiffness().norm()) ||
      !(dm.norm() <= kLargestChange * m0.mass().norm()))
    return nullptr;
  if (!PerturbedModes(base->modes, m0, base->k_solver, p->delta_k, dm, &p->modes)) return nullptr;
  crossing::DampingAndOutputs(config, p.get());
  p->base = base;
  return p;
}

}  // namespace brvean
