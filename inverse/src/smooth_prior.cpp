// The smooth prior (ForcePrior::kSmooth, see force_identification.h): the
// difference penalty of the chosen order (with mean reversion), the weight by
// the chosen rule (given, GCV, L-curve, discrepancy), every weight in closed
// form from one generalised eigen decomposition of (A^T W^2 A, L^T L). Also
// the prior's log evidence, maximised over the weight and the noise scale,
// and integrated over a log-uniform prior on the weight, for prior: auto.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "brvean/errors.h"
#include "identification.h"

namespace brvean::identification {
namespace {

// The weights searched, by every rule: 10^kLogWeightMin ... 10^kLogWeightMax
// relative to trace(N) / trace(L^T L) (at 10% noise on the benchmark GCV
// picks ~1e2, on a noise-free record from another mesh ~1e-7).
constexpr double kLogWeightMin = -14.0, kLogWeightMax = 6.0, kLogWeightStep = 0.1;

// L^T L of the chosen order, block-diagonal over axles, each axle's block
// divided by its scale s_i^2: banded (T) but for the mean reversion's rank
// one per axle (U).
BandedMinusLowRank DifferencePenalty(const std::vector<AxleBlock>& blocks, int unknowns, double dt,
                                     const IdentificationSpec& spec) {
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<std::pair<const AxleBlock*, double>> reverting;  // block, kappa
  for (const AxleBlock& ax : blocks) {
    const int len = ax.length, o = ax.column;
    const double s2 = 1.0 / (ax.scale * ax.scale);
    if (spec.order == 0) {
      for (int r = 0; r < len; ++r) entries.emplace_back(o + r, o + r, s2);
      continue;
    }
    const int rows_l = len - spec.order;
    const std::vector<double> stencil = spec.order == 1 ? std::vector<double>{-1, 1} : std::vector<double>{1, -2, 1};
    for (int r = 0; r < rows_l; ++r)
      for (size_t p = 0; p < stencil.size(); ++p)
        for (size_t q = 0; q < stencil.size(); ++q)
          entries.emplace_back(o + r + static_cast<int>(p), o + r + static_cast<int>(q), s2 * stencil[p] * stencil[q]);
    // Mean reversion: + (dt / tau)^(2 order) ||f - mean(f)||^2. With order 1
    // this is the action of an Ornstein-Uhlenbeck process of correlation time
    // tau about the axle's (free, unpenalised) mean: where the records hardly
    // see the axle (entering, leaving, beside a heavier axle) its force
    // returns to its mean instead of wandering like the random walk that
    // ||D f||^2 alone encodes. kappa (I - 1 1^T / len): kappa on T's
    // diagonal, sqrt(kappa / len) 1 a column of U.
    if (spec.correlation_time > 0) {
      const double kappa = s2 * std::pow(dt / spec.correlation_time, 2 * spec.order);
      for (int r = 0; r < len; ++r) entries.emplace_back(o + r, o + r, kappa);
      reverting.emplace_back(&ax, kappa);
    }
  }
  BandedMinusLowRank b;
  b.t.resize(unknowns, unknowns);
  b.t.setFromTriplets(entries.begin(), entries.end());
  b.u = Matrix::Zero(unknowns, static_cast<int>(reverting.size()));
  for (size_t k = 0; k < reverting.size(); ++k) {
    const AxleBlock& ax = *reverting[k].first;
    b.u.col(static_cast<int>(k)).segment(ax.column, ax.length).setConstant(std::sqrt(reverting[k].second / ax.length));
  }
  return b;
}

// The eigenvalues of the symmetric tridiagonal (diag, sub), ascending, into
// *diag, and Z^T g into *g: Eigen's implicit QR (computeFromTridiagonal_impl
// and tridiagonal_qr_step, Eigen 3.4) with its rotations applied to g.
void TridiagonalQr(Vector* diag_p, Vector* sub_p, Vector* g_p) {
  Vector& diag = *diag_p;
  Vector& subdiag = *sub_p;
  const Eigen::Index n = diag.size();
  Eigen::Map<Eigen::RowVectorXd> r(g_p->data(), n);
  const double considerAsZero = std::numeric_limits<double>::min();
  const double precision_inv = 1.0 / std::numeric_limits<double>::epsilon();
  const Eigen::Index max_iterations = 30 * n;
  Eigen::Index end = n - 1, start = 0, iter = 0;
  while (end > 0) {
    for (Eigen::Index i = start; i < end; ++i) {
      if (std::abs(subdiag[i]) < considerAsZero) {
        subdiag[i] = 0;
      } else {
        const double scaled = precision_inv * subdiag[i];
        if (scaled * scaled <= std::abs(diag[i]) + std::abs(diag[i + 1])) subdiag[i] = 0;
      }
    }
    while (end > 0 && subdiag[end - 1] == 0) --end;
    if (end <= 0) break;
    if (++iter > max_iterations) throw RunError("identification: the smooth prior's eigenvalues did not converge");
    start = end - 1;
    while (start > 0 && subdiag[start - 1] != 0) --start;
    // One step with Wilkinson's shift (Eigen's, with its underflow guards).
    const double td = (diag[end - 1] - diag[end]) * 0.5, e = subdiag[end - 1];
    double mu = diag[end];
    if (td == 0) {
      mu -= std::abs(e);
    } else if (e != 0) {
      const double e2 = e * e, h = std::hypot(td, e);
      mu -= e2 == 0 ? e / ((td + (td > 0 ? h : -h)) / e) : e2 / (td + (td > 0 ? h : -h));
    }
    double x = diag[start] - mu, z = subdiag[start];
    for (Eigen::Index k = start; k < end && z != 0; ++k) {
      Eigen::JacobiRotation<double> rot;
      rot.makeGivens(x, z);
      const double c = rot.c(), sn = rot.s();
      const double sdk = sn * diag[k] + c * subdiag[k], dkp1 = sn * subdiag[k] + c * diag[k + 1];
      diag[k] = c * (c * diag[k] - sn * subdiag[k]) - sn * (c * subdiag[k] - sn * diag[k + 1]);
      diag[k + 1] = sn * sdk + c * dkp1;
      subdiag[k] = c * sdk - sn * dkp1;
      if (k > start) subdiag[k - 1] = c * subdiag[k - 1] - sn * z;
      x = subdiag[k];
      if (k < end - 1) {
        z = -sn * subdiag[k + 1];
        subdiag[k + 1] = c * subdiag[k + 1];
      }
      r.applyOnTheRight(k, k + 1, rot);
    }
  }
  for (Eigen::Index i = 0; i < n - 1; ++i) {
    Eigen::Index k;
    diag.segment(i, n - i).minCoeff(&k);
    if (k > 0) {
      std::swap(diag[i], diag[k + i]);
      std::swap(r[i], r[k + i]);
    }
  }
}

// The Tikhonov solutions for every weight l, in closed form from the
// generalised eigen decomposition N v = lam B v (B = L^T L + delta I,
// B-orthonormal v): f(l) = V c / (lam + l), c = V^T rhs. Every rule needs
// only lam and c (the forces are one solve at the chosen weight), so the
// eigenvectors are never formed (GeneralisedSpectrum).
struct Spectrum {
  Vector lam, c;
  BandedMinusLowRank b;  // B
  double scale = 0.0, delta = 0.0;  // trace(N) / trace(B); the jitter
  double wy2 = 0.0;
  double residual2(double l) const {
    return std::max(0.0, wy2 - (c.array().square() * (lam.array() + 2 * l) / (lam.array() + l).square()).sum());
  }
  double solution2(double l) const { return (c.array().square() / (lam.array() + l).square()).sum(); }
};

Spectrum Decompose(const NormalEquations& ne, BandedMinusLowRank ltl) {
  const int unknowns = static_cast<int>(ne.rhs.size());
  Spectrum s;
  s.wy2 = ne.wy2;
  const double trace = ltl.t.diagonal().sum() - ltl.u.squaredNorm();
  s.delta = 1e-10 * trace / unknowns;  // jitter: B = L^T L + delta I
  s.b = std::move(ltl);
  Eigen::SparseMatrix<double> jitter(unknowns, unknowns);
  jitter.setIdentity();
  s.b.t += s.delta * jitter;
  s.scale = ne.normal.trace() / (trace + s.delta * unknowns);
  GeneralisedSpectrum(ne.normal, s.b, ne.rhs, &s.lam, &s.c);
  s.lam = s.lam.cwiseMax(0.0);
  return s;
}

// The weight grid: GCV, the L-curve's points and the log evidence of the
// prior (orders 1 and 2, whose axle means are free): f ~ N(0, (alpha B)^-1),
// noise precision beta. With B-orthonormal eigenvectors |beta N + alpha B| =
// |B| prod (beta lam_i + alpha), so with l = alpha / beta and E(l) = ||W y||^2
// - sum c_i^2 / (lam_i + l) (the minimum of the Tikhonov functional)
//   log p = -beta E / 2 - sum log(lam_i + l) / 2 + u log(l) / 2 + neq log(beta / 2 pi) / 2.
// The means made flat in the axle-mean coordinate (as the spectral prior's
// are): - (n_means / 2) log(alpha delta / 2 pi) - sum log(len_i) / 2. The beta
// that maximises it is (neq - n_means) / E(l); maximised over the grid of l
// too, and integrated over a log-uniform prior on l across the grid's range.
void WeightGrid(const Spectrum& s, const NormalEquations& ne, int order, IdentificationResult* res) {
  const int unknowns = static_cast<int>(ne.rhs.size()), neq = ne.equations;
  const bool free_means = order > 0;
  const int n_means = static_cast<int>(ne.blocks.size());
  double log_len = 0;
  for (const AxleBlock& b : ne.blocks) log_len += std::log(static_cast<double>(b.length));
  std::vector<double> log_ps;
  const int grid = static_cast<int>(std::lround((kLogWeightMax - kLogWeightMin) / kLogWeightStep));
  for (int i = 0; i <= grid; ++i) {
    const double l = s.scale * std::pow(10.0, kLogWeightMin + kLogWeightStep * i);
    const double trace_h = (s.lam.array() / (s.lam.array() + l)).sum();
    res->lambdas.push_back(l / s.scale);
    res->gcv.push_back(neq * s.residual2(l) / std::pow(neq - trace_h, 2));
    res->lcurve_residual.push_back(std::sqrt(s.residual2(l)));
    res->lcurve_solution.push_back(std::sqrt(s.solution2(l)));
    const double e = s.wy2 - (s.c.array().square() / (s.lam.array() + l)).sum();
    if (free_means && e > 0) {
      const double beta = (neq - n_means) / e;
      log_ps.push_back(-0.5 * beta * e - 0.5 * (s.lam.array() + l).log().sum() + 0.5 * unknowns * std::log(l) +
                       0.5 * neq * std::log(beta / (2 * M_PI)) -
                       0.5 * n_means * std::log(l * beta * s.delta / (2 * M_PI)) - 0.5 * log_len);
    }
  }
  res->evidence_smooth = NAN;
  if (!log_ps.empty()) {
    const double best = *std::max_element(log_ps.begin(), log_ps.end());
    res->evidence_smooth = best;
    double sum = 0;
    for (double v : log_ps) sum += std::exp(v - best);
    res->criterion_smooth = best + std::log(sum * kLogWeightStep / (kLogWeightMax - kLogWeightMin));
  }
}

// Morozov's discrepancy principle: the weight whose residual equals the
// stated noise, ||W (A f - y)||^2 = number of equations (W = 1/sigma per
// sample). The residual grows monotonically with lambda: bisection on log
// lambda over the grid's range.
double DiscrepancyWeight(const Spectrum& s, int neq, double gcv_weight, IdentificationResult* res) {
  double lo = kLogWeightMin, hi = kLogWeightMax;
  if (s.residual2(s.scale * std::pow(10.0, hi)) < neq) {
    res->warning = "discrepancy principle: even the strongest regularisation fits the records better than "
                   "the stated noise (is measured.noise too large?); used the largest weight";
    return std::pow(10.0, hi);
  }
  if (s.residual2(s.scale * std::pow(10.0, lo)) > neq) {
    res->warning = "discrepancy principle: no weight fits the records to the stated noise (model error, or "
                   "measured.noise too small); used the GCV weight";
    return gcv_weight;
  }
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (s.residual2(s.scale * std::pow(10.0, mid)) < neq ? lo : hi) = mid;
  }
  return std::pow(10.0, 0.5 * (lo + hi));
}

// L-curve corner (Hansen): the point of maximum curvature of (log rho, log
// eta) as functions of log lambda, both analytic here, on a fine grid. Only
// where the curve is a curve: the residual above 1.001 x its floor (below it
// the solution norm grows with no change in fit) and the solution norm above
// 1.001 x its floor (first/second-order L leave constants/lines unpenalised,
// so eta tends to a floor for large lambda).
double LcurveWeight(const Spectrum& s) {
  const double fine = 0.02;
  const int nf = static_cast<int>(std::lround((kLogWeightMax - kLogWeightMin) / fine));
  std::vector<double> x(nf + 1), y(nf + 1), lg(nf + 1);
  for (int k = 0; k <= nf; ++k) {
    lg[k] = kLogWeightMin + fine * k;
    const double lk = s.scale * std::pow(10.0, lg[k]);
    x[k] = 0.5 * std::log10(std::max(s.residual2(lk), 1e-300));
    y[k] = 0.5 * std::log10(std::max(s.solution2(lk), 1e-300));
  }
  const double xfloor = *std::min_element(x.begin(), x.end()), yfloor = *std::min_element(y.begin(), y.end());
  const double xceiling = *std::max_element(x.begin(), x.end());
  double best = -1e300, pick_log = 0;
  for (int k = 1; k < nf; ++k) {
    if (x[k] < xfloor + std::log10(1.001) || y[k] < yfloor + std::log10(1.001) ||
        x[k] > xceiling - std::log10(1.001))
      continue;
    const double dx = (x[k + 1] - x[k - 1]) / (2 * fine), dy = (y[k + 1] - y[k - 1]) / (2 * fine);
    const double ddx = (x[k + 1] - 2 * x[k] + x[k - 1]) / (fine * fine),
                 ddy = (y[k + 1] - 2 * y[k] + y[k - 1]) / (fine * fine);
    const double kappa = (dx * ddy - ddx * dy) / std::pow(dx * dx + dy * dy + 1e-300, 1.5);
    if (kappa > best) best = kappa, pick_log = lg[k];
  }
  return std::pow(10.0, pick_log);
}

class SmoothPrior : public Prior {
 public:
  explicit SmoothPrior(const IdentificationSpec& spec) : spec_(spec) {}
  ForcePrior kind() const override { return ForcePrior::kSmooth; }
  Vector solve(const NormalEquations& ne, IdentificationResult* res) const override {
    const int unknowns = static_cast<int>(ne.rhs.size());
    const Spectrum s = Decompose(ne, DifferencePenalty(ne.blocks, unknowns, ne.dt, spec_));
    WeightGrid(s, ne, spec_.order, res);
    const double gcv_weight = res->lambdas[std::min_element(res->gcv.begin(), res->gcv.end()) - res->gcv.begin()];
    switch (spec_.rule) {
      case WeightRule::kGiven:
        res->lambda = spec_.weight;
        break;
      case WeightRule::kGcv:
        res->lambda = gcv_weight;
        break;
      case WeightRule::kDiscrepancy:
        res->lambda = DiscrepancyWeight(s, ne.equations, gcv_weight, res);
        break;
      case WeightRule::kLcurve:
        res->lambda = LcurveWeight(s);
        break;
    }
    const double l = res->lambda * s.scale;
    // (N + l B) f = rhs: f = V c / (lam + l)
    Matrix h = ne.normal;  // its lower triangle: N + l (T - U U^T)
    for (int k = 0; k < s.b.t.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(s.b.t, k); it; ++it) h(it.row(), it.col()) += l * it.value();
    if (s.b.u.cols() > 0) h.selfadjointView<Eigen::Lower>().rankUpdate(s.b.u, -l);
    const Eigen::LLT<Matrix> llt(h);
    if (llt.info() != Eigen::Success) throw RunError("identification: the smooth prior's system is not positive definite");
    const Vector f = llt.solve(ne.rhs);
    res->residual_norm = std::sqrt(s.residual2(l));
    res->solution_norm = std::sqrt(s.solution2(l));
    res->effective_parameters = (s.lam.array() / (s.lam.array() + l)).sum();
    return f;
  }
  double criterion(const IdentificationResult& r) const override { return r.criterion_smooth; }
  void copy_evidence(const IdentificationResult& from, IdentificationResult* to) const override {
    to->evidence_smooth = from.evidence_smooth;
    to->criterion_smooth = from.criterion_smooth;
  }

 private:
  IdentificationSpec spec_;
};

}  // namespace

Matrix BandedMinusLowRank::dense() const {
  Matrix b = Matrix(t);
  b -= u * u.transpose();
  return b;
}

// GeneralisedSpectrum (identification.h): lam and c without the
// eigenvectors. With B = F F^T, C = F^-1 N F^-T = Q T Q^T (Householder
// tridiagonalisation) and T = Z Lam Z^T (implicit QR with Wilkinson
// shifts), V = F^-T Q Z, so c = Z^T Q^T F^-1 rhs: the QR sweeps' Givens
// rotations applied to one vector instead of accumulated into Z, and Q^T
// applied to it as reflections. The steps after C are Eigen's
// (GeneralizedSelfAdjointEigenSolver: C's scaling to [-1, 1], the
// tridiagonalisation, the deflation test, the shift, the final sort);
// accumulating Z and forming V took 0.7-0.9 s of the 1.6 s on the 1400
// unknowns of the 7-channel record.
// F from B's structure, not a dense Cholesky: T = L L^T (banded, natural
// order, so L is banded), W = L^-1 U and W W^T = Y diag(mu) Y^T (Y
// orthonormal, r columns), so B = L (I - W W^T) L^T = F F^T with
// F = L G, G = I - Y diag(1 - sqrt(1 - mu)) Y^T, and
// G^-1 = I - Y diag(1 - 1 / sqrt(1 - mu)) Y^T. C = G^-1 (L^-1 N L^-T) G^-1:
// two banded solves and rank-r corrections, O(n^2) instead of the dense
// Cholesky and its two triangular solves' n^3 / 3 + 2 n^3 (0.39 of the
// smooth prior's 0.78 s on the 7-channel record).
void GeneralisedSpectrum(const Matrix& normal, const BandedMinusLowRank& b, const Vector& rhs, Vector* lam, Vector* c) {
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> chol(b.t);
  if (chol.info() != Eigen::Success) throw RunError("identification: the smoothness penalty is not positive definite");
  Matrix y = b.u;
  chol.matrixL().solveInPlace(y);
  Vector ginv;  // G^-1 = I - Y diag(ginv) Y^T
  if (y.cols() > 0) {
    const Eigen::SelfAdjointEigenSolver<Matrix> e(y.transpose() * y);
    const Vector mu = e.eigenvalues();
    if (!(mu.maxCoeff() < 1)) throw RunError("identification: the smoothness penalty is not positive definite");
    y = y * e.eigenvectors() * mu.cwiseMax(1e-300).cwiseSqrt().cwiseInverse().asDiagonal();
    ginv = Vector::Ones(mu.size()) - (Vector::Ones(mu.size()) - mu).cwiseSqrt().cwiseInverse();
    for (int k = 0; k < mu.size(); ++k)
      if (!(mu(k) > 0)) ginv(k) = 0;  // a direction U does not reach: no correction
  }
  Matrix cmat = normal.selfadjointView<Eigen::Lower>();
  chol.matrixL().solveInPlace(cmat);
  cmat.transposeInPlace();
  chol.matrixL().solveInPlace(cmat);
  *c = rhs;
  chol.matrixL().solveInPlace(*c);
  if (y.cols() > 0) {
    const Matrix p = cmat.selfadjointView<Eigen::Lower>() * y;  // C0 Y
    const Matrix dyt = ginv.asDiagonal() * y.transpose();
    const Matrix ytp = y.transpose() * p;
    // (I - Y D Y^T) C0 (I - Y D Y^T) = C0 - Y D P^T - P D Y^T + Y (D Y^T P D) Y^T
    cmat.noalias() -= y * (ginv.asDiagonal() * p.transpose());
    cmat.noalias() -= p * dyt;
    cmat.noalias() += y * (ginv.asDiagonal() * ytp * ginv.asDiagonal()) * y.transpose();
    *c -= y * (ginv.asDiagonal() * (y.transpose() * *c));
  }
  double cscale = cmat.triangularView<Eigen::Lower>().toDenseMatrix().cwiseAbs().maxCoeff();
  if (cscale == 0) cscale = 1;
  cmat.triangularView<Eigen::Lower>() /= cscale;
  const Eigen::Tridiagonalization<Matrix> tri(cmat);
  Vector diag = tri.diagonal(), sub = tri.subDiagonal();
  *c = tri.matrixQ().adjoint() * *c;
  TridiagonalQr(&diag, &sub, c);
  *lam = diag * cscale;
}

std::unique_ptr<Prior> MakeSmoothPrior(const IdentificationSpec& spec) { return std::make_unique<SmoothPrior>(spec); }

}  // namespace brvean::identification
