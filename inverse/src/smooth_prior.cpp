// The smooth prior (ForcePrior::kSmooth, see force_identification.h): the
// difference penalty of the chosen order (with mean reversion), the weight by
// the chosen rule (given, GCV, L-curve, discrepancy), every weight in closed
// form from one generalised eigen decomposition of (A^T W^2 A, L^T L). Also
// the prior's log evidence, maximised over the weight and the noise scale,
// and integrated over a log-uniform prior on the weight, for prior: auto.
#include <Eigen/Dense>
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
// Where a weight whose system does not factor is raised to, relative to the
// pencil's largest eigenvalue: a condition number of 1e12 keeps about four
// digits in double precision.
constexpr double kConditionFloor = 1e-12;

// L^T L of the chosen order, block-diagonal over axles, each axle's block
// divided by its scale s_i^2; dense blocks (the mean reversion's rank one).
BlockDiagonal DifferencePenalty(const std::vector<AxleBlock>& blocks, double dt, const IdentificationSpec& spec) {
  BlockDiagonal ltl;
  for (const AxleBlock& ax : blocks) {
    const int len = ax.length;
    const double s2 = 1.0 / (ax.scale * ax.scale);
    Matrix block = Matrix::Zero(len, len);
    ltl.start.push_back(ax.column);
    if (spec.order == 0) {
      block.diagonal().array() += s2;
      ltl.block.push_back(std::move(block));
      continue;
    }
    const int rows_l = len - spec.order;
    const std::vector<double> stencil = spec.order == 1 ? std::vector<double>{-1, 1} : std::vector<double>{1, -2, 1};
    for (int r = 0; r < rows_l; ++r)
      for (size_t p = 0; p < stencil.size(); ++p)
        for (size_t q = 0; q < stencil.size(); ++q) block(r + p, r + q) += s2 * stencil[p] * stencil[q];
    // Mean reversion: + (dt / tau)^(2 order) ||f - mean(f)||^2. With order 1
    // this is the action of an Ornstein-Uhlenbeck process of correlation time
    // tau about the axle's (free, unpenalised) mean: where the records hardly
    // see the axle (entering, leaving, beside a heavier axle) its force
    // returns to its mean instead of wandering like the random walk that
    // ||D f||^2 alone encodes.
    if (spec.correlation_time > 0) {
      const double kappa = s2 * std::pow(dt / spec.correlation_time, 2 * spec.order);
      block.array() -= kappa / len;
      block.diagonal().array() += kappa;
    }
    ltl.block.push_back(std::move(block));
  }
  return ltl;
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
  BlockDiagonal b;  // B
  double scale = 0.0, delta = 0.0;  // trace(N) / trace(B); the jitter
  double wy2 = 0.0;
  double residual2(double l) const {
    return std::max(0.0, wy2 - (c.array().square() * (lam.array() + 2 * l) / (lam.array() + l).square()).sum());
  }
  double solution2(double l) const { return (c.array().square() / (lam.array() + l).square()).sum(); }
};

Spectrum Decompose(const NormalEquations& ne, BlockDiagonal ltl) {
  const int unknowns = static_cast<int>(ne.rhs.size());
  Spectrum s;
  s.wy2 = ne.wy2;
  double trace = 0;
  for (const Matrix& block : ltl.block) trace += block.trace();
  s.delta = 1e-10 * trace / unknowns;  // jitter: B = L^T L + delta I
  s.b = std::move(ltl);
  for (Matrix& block : s.b.block) block.diagonal().array() += s.delta;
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
    const Spectrum s = Decompose(ne, DifferencePenalty(ne.blocks, ne.dt, spec_));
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
    // (N + l B) f = rhs. It must factor in double precision: its condition
    // in B's metric is (lam_max + l) / (lam_min + l) with lam_min about 0
    // where the records do not see a force pattern, so a weight of ~1e-16
    // lam_max leaves no digits and the Cholesky fails. A rule that asks for
    // that little smoothing is fitting what white noise cannot explain
    // (correlated misfit: model error; a white-noise record has a finite
    // optimal weight). The weight is then raised by decades, from 1e-12
    // lam_max, until the system factors, and the result says so.
    auto system = [&](double l) {
      Matrix h = ne.normal;  // N + l B
      for (size_t k = 0; k < s.b.block.size(); ++k) {
        const Eigen::Index o = s.b.start[k], len = s.b.block[k].rows();
        h.block(o, o, len, len) += l * s.b.block[k];
      }
      return Eigen::LLT<Matrix>(h);
    };
    double l = res->lambda * s.scale;
    Eigen::LLT<Matrix> llt = system(l);
    if (llt.info() != Eigen::Success) {
      const double asked = res->lambda;
      l = std::max(10 * l, kConditionFloor * std::max(s.lam.maxCoeff(), 0.0));
      for (int tries = 0; tries < 12 && (llt = system(l)).info() != Eigen::Success; ++tries) l *= 10;
      if (llt.info() != Eigen::Success)
        throw RunError("identification: the smooth prior's system is not positive definite at any weight");
      res->lambda = l / s.scale;
      AddWarning(res, "the smooth prior's weight (" + ShortNumber(asked) +
                          ") left a system that does not factor and was raised to " + ShortNumber(res->lambda) +
                          ": the records ask for less smoothing than white noise allows, a sign that the model "
                          "cannot explain them (model_adequacy); state measured.noise with weight: discrepancy, or "
                          "calibrate the bridge first");
    }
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

Matrix BlockDiagonal::dense() const {
  Eigen::Index n = 0;
  for (const Matrix& b : block) n += b.rows();
  Matrix d = Matrix::Zero(n, n);
  for (size_t k = 0; k < block.size(); ++k) d.block(start[k], start[k], block[k].rows(), block[k].rows()) = block[k];
  return d;
}

// GeneralisedSpectrum (identification.h): lam and c without the
// eigenvectors. With B = G G^T (Cholesky), C = G^-1 N G^-T = Q T Q^T
// (Householder tridiagonalisation) and T = Z Lam Z^T (implicit QR with
// Wilkinson shifts), V = G^-T Q Z, so c = Z^T Q^T G^-1 rhs: the QR sweeps'
// Givens rotations applied to one vector instead of accumulated into Z, and
// Q^T applied to it as reflections. The steps are Eigen's
// (GeneralizedSelfAdjointEigenSolver: C, its scaling to [-1, 1], the
// tridiagonalisation, the deflation test, the shift, the final sort);
// accumulating Z and forming V took 0.7-0.9 s of the 1.6 s on the 1400
// unknowns of the 7-channel record.
// G by B's blocks (B is block-diagonal over the axles): each block's
// Cholesky, and C's lower block triangle by blocks of triangular solves
// (two axles of equal length L: 6 L^3 flops, against the whole Cholesky's
// and its two solves' 8 L^3 / 3 + 16 L^3; the same factor: G's
// off-diagonal blocks are zero).
// (Factoring B's banded part alone and correcting for the mean reversion's
// rank one was tried: as fast again, but the correction spreads the axle
// means' huge eigenvalues over every entry of C, and the small eigenvalues
// lost their digits: the Ma Tau Wai deck's three-axle truck at 10 m/s on a
// class B road, dynamic error 2.0 -> 25 with the smooth prior.)
void GeneralisedSpectrum(const Matrix& normal, const BlockDiagonal& b, const Vector& rhs, Vector* lam, Vector* c) {
  const Eigen::Index n = normal.rows();
  std::vector<Eigen::LLT<Matrix>> chol;
  Eigen::Index covered = 0;
  for (size_t k = 0; k < b.block.size(); ++k) {
    if (b.start[k] != covered) throw RunError("identification: the smoothness penalty's blocks do not tile it");
    chol.emplace_back(b.block[k]);
    if (chol.back().info() != Eigen::Success)
      throw RunError("identification: the smoothness penalty is not positive definite");
    covered += b.block[k].rows();
  }
  if (covered != n) throw RunError("identification: the smoothness penalty's blocks do not tile it");
  // C's blocks on and below the diagonal only (what the tridiagonalisation
  // reads): row block k's solve over the columns up to its own block's end,
  // column block k's over the rows from its own block on.
  Matrix cmat = normal.selfadjointView<Eigen::Lower>();
  *c = rhs;
  for (size_t k = 0; k < chol.size(); ++k) {
    const Eigen::Index o = b.start[k], len = b.block[k].rows();
    chol[k].matrixL().solveInPlace<Eigen::OnTheLeft>(cmat.block(o, 0, len, o + len));
    chol[k].matrixL().solveInPlace(c->segment(o, len));
  }
  for (size_t k = 0; k < chol.size(); ++k) {
    const Eigen::Index o = b.start[k], len = b.block[k].rows();
    chol[k].matrixU().solveInPlace<Eigen::OnTheRight>(cmat.block(o, o, n - o, len));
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
