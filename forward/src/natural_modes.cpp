// Lowest natural modes by Spectra (shift-invert Lanczos) on CHOLMOD factors.
#include "brvean/natural_modes.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "brvean/errors.h"
#include "brvean/sparse_solver.h"

namespace brvean {
namespace {

// y = (K - sigma M)^-1 x, factored once per shift (Spectra's OpType concept).
class ShiftInvertOp {
 public:
  using Scalar = double;
  // `k_factor` (optional): K already factored, used for the shift 0.
  ShiftInvertOp(const SparseMatrix& k, const SparseMatrix& m, const SparseSpdSolver* k_factor)
      : k_(k), m_(m), k_factor_(k_factor) {}
  Eigen::Index rows() const { return k_.rows(); }
  Eigen::Index cols() const { return k_.cols(); }
  void set_shift(const double& sigma) {
    if (sigma == 0.0 && k_factor_) {
      active_ = k_factor_;
      return;
    }
    const SparseMatrix a = k_ - sigma * m_;
    if (!solver_.factor(a))
      throw RunError("bridge stiffness is singular (a mechanism): check supports and sections");
    active_ = &solver_;
  }
  void perform_op(const double* x_in, double* y_out) const { active_->solve(x_in, y_out); }

 private:
  const SparseMatrix& k_;
  const SparseMatrix& m_;
  const SparseSpdSolver* k_factor_;
  SparseSpdSolver solver_;
  const SparseSpdSolver* active_ = nullptr;
};

int CountHalfWaves(const std::vector<double>& w) {
  double peak = 0;
  for (double v : w) peak = std::max(peak, std::abs(v));
  if (peak == 0) return 0;
  int sign = 0, waves = 0;
  for (double v : w) {
    if (std::abs(v) < 0.05 * peak) continue;
    const int s = v > 0 ? 1 : -1;
    if (s != sign) {
      ++waves;
      sign = s;
    }
  }
  return waves;
}

}  // namespace

Vector NaturalModes::frequencies_hz() const { return omega / (2 * M_PI); }

RayleighCoefficients RayleighDamping(double ratio, double wi, double wj) {
  RayleighCoefficients r;
  r.alpha = 2 * ratio * wi * wj / (wi + wj);
  r.beta = 2 * ratio / (wi + wj);
  return r;
}

ModeLabel LabelMode(const BridgeModel& model, const Vector& phi) {
  ModeLabel label;
  const BridgeModel::DeckField f = model.deck_deflection(phi);
  if (model.width() == 0.0) {  // beam: every mode bends
    label.kind = "bending";
    label.half_waves = CountHalfWaves(f.w);
    return label;
  }
  if (model.vertical_mass_fraction(phi) < 0.5) {
    label.kind = "in_plane";
    return label;
  }
  // Split w into parts symmetric and antisymmetric about the deck centre line.
  double sym = 0, anti = 0;
  const double width = model.width();
  size_t peak_node = 0;
  for (size_t n = 0; n < f.w.size(); ++n) {
    const double mirrored = model.deflection(f.x[n], width - f.y[n]).row.dot(phi);
    sym += std::pow(0.5 * (f.w[n] + mirrored), 2);
    anti += std::pow(0.5 * (f.w[n] - mirrored), 2);
    if (std::abs(f.w[n]) > std::abs(f.w[peak_node])) peak_node = n;
  }
  // Transverse profile through the peak and longitudinal profile along the
  // line of the peak.
  std::vector<double> across, along;
  for (size_t n = 0; n < f.w.size(); ++n) {
    if (f.x[n] == f.x[peak_node]) across.push_back(f.w[n]);
    if (f.y[n] == f.y[peak_node]) along.push_back(f.w[n]);
  }
  label.half_waves = CountHalfWaves(along);
  const int transverse_waves = CountHalfWaves(across);
  const double total = sym + anti;
  if (sym > 0.8 * total)
    label.kind = transverse_waves <= 1 ? "bending" : "transverse_bending";
  else if (anti > 0.8 * total)
    label.kind = transverse_waves <= 2 ? "torsion" : "transverse_bending";
  else
    label.kind = "mixed";
  return label;
}

NaturalModes SolveNaturalModes(const BridgeModel& model, int count, bool label, const SparseSpdSolver* k_factor) {
  const int n = model.dof_count();
  BRVEAN_CHECK(count >= 1, "mode count must be positive");
  const int nev = std::min(count, n - 1);
  const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
  ShiftInvertOp op(model.stiffness(), model.mass(), k_factor);
  Spectra::SparseSymMatProd<double> bop(model.mass());
  Spectra::SymGEigsShiftSolver<ShiftInvertOp, Spectra::SparseSymMatProd<double>,
                               Spectra::GEigsMode::ShiftInvert>
      solver(op, bop, nev, ncv, 0.0);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw RunError("eigen solver did not converge for " + std::to_string(nev) + " modes");
  const Vector lambda = solver.eigenvalues();
  const Matrix vectors = solver.eigenvectors();
  std::vector<int> order(lambda.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lambda(a) < lambda(b); });
  NaturalModes modes;
  modes.omega.resize(nev);
  modes.shapes.resize(n, nev);
  for (int k = 0; k < nev; ++k) {
    const int s = order[k];
    modes.omega(k) = std::sqrt(std::max(lambda(s), 0.0));
    Vector phi = vectors.col(s);
    phi /= std::sqrt(phi.dot(model.mass() * phi));
    // Deterministic sign: the largest vertical deflection positive. Of
    // deflections equal in size to 1e-6 (a symmetric deck's torsion modes
    // peak at mirrored points, +a and -a to round-off) the first in the
    // deck's node order decides, so that round-off cannot flip the sign
    // (it did: Ma Tau Wai mode 4 with another fill-reducing ordering).
    const BridgeModel::DeckField f = model.deck_deflection(phi);
    double largest = 0;
    for (double w : f.w) largest = std::max(largest, std::abs(w));
    double peak = 0;
    for (double w : f.w)
      if (std::abs(w) >= (1 - 1e-6) * largest) {
        peak = w;
        break;
      }
    if (peak < 0) phi = -phi;
    modes.shapes.col(k) = phi;
    modes.labels.push_back(label ? LabelMode(model, phi) : ModeLabel{});
  }
  return modes;
}

}  // namespace brvean
