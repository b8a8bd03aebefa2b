// The spectral prior (ForcePrior::kSpectral, see force_identification.h):
// sparse Bayesian learning on a line basis, from the normal equations of the
// force samples (normal = A^T W^2 A, rhs = A^T W^2 y, wy2 = ||W y||^2, neq
// equations). The basis coefficients z (per axle: the mean, then cos and sin
// of each line, scaled by s_i) have X = W A Phi, so X^T X = Phi^T normal Phi
// and X^T W y = Phi^T rhs: the records enter only through the normal
// equations already formed. MacKay's updates (Tipping 2001, eq. 16; the two
// coefficients of a line on every axle share one precision):
//   H = beta X^T X + diag(alpha),  mu = beta H^-1 X^T W y,
//   gamma_j = 1 - alpha_j (H^-1)_jj,
//   alpha_b = sum_{j in b} gamma_j / sum_{j in b} mu_j^2,
//   beta = (neq - sum gamma) / ||W y - X mu||^2;
// each iteration first tries, for every kept line at once, the precision
// that maximises its share of the evidence with the others held (Tipping &
// Faul 2003), moved by at most a factor e^3, and keeps it when the evidence
// rises (else MacKay's step); until the log evidence changes by less than
// 1e-6 of itself. A line whose prior amplitude falls below 1e-6 of the mean
// axle weight is pruned (its columns leave H), so the later iterations run
// on the lines kept; at convergence the lines whose Bayes factor is below 1
// are pruned too, the pruned ones whose factor is above e put back
// (revise_by_bayes_factor; after 10 rounds, or once a set of lines repeats,
// only the latter), and the iteration resumes.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/interrupt.h"
#include "brvean/spectrum.h"
#include "identification.h"

namespace brvean::identification {

// LowerInverse (identification.h): the inverse of the lower triangle by
// blocks: inv [L11 0; L21 L22] = [X11 0; -X22 L21 X11 X22], the products as
// triangular-times-dense (n^3 / 3 flops at matrix-product speed; a
// triangular solve against the identity took 3x the Cholesky's time on the
// 1122 columns of the 7-channel record, this about 1x).
Matrix LowerInverse(const Matrix& l) {
  const Eigen::Index n = l.rows();
  if (n <= 96) {
    Matrix x = Matrix::Identity(n, n);
    l.triangularView<Eigen::Lower>().solveInPlace(x);
    return x;
  }
  const Eigen::Index h = n / 2;
  Matrix x = Matrix::Zero(n, n);
  x.topLeftCorner(h, h) = LowerInverse(l.topLeftCorner(h, h));
  x.bottomRightCorner(n - h, n - h) = LowerInverse(l.bottomRightCorner(n - h, n - h));
  const Matrix t = l.bottomLeftCorner(n - h, h) * x.topLeftCorner(h, h).triangularView<Eigen::Lower>();
  x.bottomLeftCorner(n - h, h).noalias() = -(x.bottomRightCorner(n - h, n - h).triangularView<Eigen::Lower>() * t);
  return x;
}

namespace {

// The line basis: per axle its free mean and the cos / sin of lines
// b dnu, b = 1..nb, and the normal equations in its coefficients.
struct LineBasis {
  double dnu = 0.0;
  int lines = 0, per = 0, cols = 0;
  std::vector<Matrix> phi;  // per axle: length x per
  Matrix xtx;               // cols x cols
  Vector xty;
  // Column j: axle j / per, line (j % per + 1) / 2 (0 = the free mean).
  int line_of(int j) const { return (j % per + 1) / 2; }
};

LineBasis MakeLineBasis(const NormalEquations& ne, double max_frequency) {
  const std::vector<AxleBlock>& blocks = ne.blocks;
  const int na = static_cast<int>(blocks.size()), unknowns = static_cast<int>(ne.rhs.size());
  LineBasis lb;
  int longest = 0;
  for (const AxleBlock& b : blocks) longest = std::max(longest, b.length);
  lb.dnu = 1.0 / (2.0 * longest * ne.dt);
  lb.lines = std::max(0, static_cast<int>(std::floor(max_frequency / lb.dnu + 1e-9)));
  lb.per = 1 + 2 * lb.lines;
  lb.cols = na * lb.per;
  const int nb = lb.lines, per = lb.per;
  // Phi_a (length x per) of each axle; N Phi (unknowns x cols) axle by axle.
  lb.phi.resize(na);
  for (int a = 0; a < na; ++a) {
    lb.phi[a].resize(blocks[a].length, per);
    for (int k = 0; k < blocks[a].length; ++k) {
      lb.phi[a](k, 0) = 1.0;
      for (int b = 1; b <= nb; ++b) {
        const double arg = 2 * M_PI * b * lb.dnu * k * ne.dt;
        lb.phi[a](k, 2 * b - 1) = blocks[a].scale * std::cos(arg);
        lb.phi[a](k, 2 * b) = blocks[a].scale * std::sin(arg);
      }
    }
  }
  // N Phi (unknowns x cols) and X^T X = Phi^T (N Phi), axle by axle, by
  // the FFT: Phi_a's columns are the cosines and sines of 2 pi b k / (2 longest)
  // (N Phi_a = (Phi_a^T N_a)^T, N symmetric).
  const auto basis_rows = [&](const Matrix& rows, int a) {  // Phi_a^T rows
    Matrix c, s, out(per, rows.cols());
    ColumnCosineSineSums(rows, 2 * longest, nb + 1, &c, &s);
    out.row(0) = c.row(0);
    for (int b = 1; b <= nb; ++b) {
      out.row(2 * b - 1) = blocks[a].scale * c.row(b);
      out.row(2 * b) = blocks[a].scale * s.row(b);
    }
    return out;
  };
  Matrix n_phi(unknowns, lb.cols);
  for (int a = 0; a < na; ++a)
    n_phi.middleCols(a * per, per) = basis_rows(ne.normal.middleRows(blocks[a].column, blocks[a].length), a).transpose();
  lb.xtx.resize(lb.cols, lb.cols);
  lb.xty.resize(lb.cols);
  for (int a = 0; a < na; ++a) {
    lb.xtx.middleRows(a * per, per) = basis_rows(n_phi.middleRows(blocks[a].column, blocks[a].length), a);
    lb.xty.segment(a * per, per).noalias() = lb.phi[a].transpose() * ne.rhs.segment(blocks[a].column, blocks[a].length);
  }
  lb.xtx = 0.5 * (lb.xtx + lb.xtx.transpose()).eval();
  return lb;
}

// One line's share of the log evidence as a function of x = log alpha_b,
// the other hyperparameters held (Tipping & Faul 2003, for a group of g
// coefficients; s_k, q_k the eigenvalues of its sparsity matrix S_b^- and its
// quality vector Q_b^- in their basis):
//   l_b(x) = sum_k [x - log(e^x + s_k) + q_k^2 / (e^x + s_k)] / 2,  l_b(inf) = 0
// (the line absent).
double LineShare(const Vector& sk, const Vector& qk, double x) {
  double l = 0;
  for (int k = 0; k < sk.size(); ++k) {
    const double d = std::exp(x) + sk(k);
    l += 0.5 * (x - std::log(d) + qk(k) * qk(k) / d);
  }
  return l;
}

// The x that maximises LineShare, the other lines held (Tipping & Faul 2003
// for one coefficient: alpha = s^2 / (q^2 - s)): walked uphill from x0 in
// steps of 0.25 while dl_b/dx keeps its sign, then bisected on it;
//   dl_b/dx = sum_k [s_k / (e^x + s_k) - q_k^2 e^x / (e^x + s_k)^2] / 2.
// Returns x_hi when l_b rises to the top of [x_lo, x_hi] (the line absent).
double BestLineShare(const Vector& sk, const Vector& qk, double x0, double x_lo, double x_hi) {
  const auto slope = [&](double x) {
    const double a = std::exp(x);
    double d = 0;
    for (int k = 0; k < sk.size(); ++k) d += sk(k) / (a + sk(k)) - qk(k) * qk(k) * a / ((a + sk(k)) * (a + sk(k)));
    return d;
  };
  double x = std::clamp(x0, x_lo, x_hi);
  const double up = slope(x) > 0 ? 1.0 : -1.0;
  double lo = x, hi = x;
  for (;;) {
    const double next = std::clamp(x + 0.25 * up, x_lo, x_hi);
    if (next == x) return x;
    if (slope(next) * up <= 0) {
      lo = std::min(x, next), hi = std::max(x, next);
      break;
    }
    x = next;
  }
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (slope(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The evidence iteration: the line precisions alpha, the noise precision
// beta, the posterior over the kept lines' coefficients.
class SparseLineLearning {
 public:
  SparseLineLearning(const NormalEquations& ne, const LineBasis& lb)
      : ne_(&ne), lb_(&lb), weight_mean_(ne.weight_mean) {
    groups_ = lb.lines;
    alpha_.assign(groups_ + 1, 1.0 / std::pow(0.1 * weight_mean_, 2));  // start: lines of 10% of the weight
    active_.assign(groups_ + 1, 1);
    prune_ = 1e12 / (weight_mean_ * weight_mean_);
    x_lo_ = -2 * std::log(10 * weight_mean_);
    x_hi_ = std::log(prune_);
  }

  // Runs to convergence; returns the iterations.
  int run(IdentificationResult* res);
  // The forces, line amplitudes and the prior's result fields.
  Vector finish(int iterations, double max_frequency, IdentificationResult* res) const;

 private:
  void posterior();
  bool revise_by_bayes_factor(bool prune, double* marginal);
  void line_factors(int line, const std::vector<std::vector<int>>& members, Vector* sk, Vector* qk) const;
  double integrated(const Vector& sk, const Vector& qk, double* x_top) const;
  void update_hyperparameters(bool exact);

  std::vector<std::vector<int>> members() const;

  // Pointers, not references: run() keeps a copy of the iteration to go back to.
  const NormalEquations* ne_;
  const LineBasis* lb_;
  double weight_mean_, prune_;
  // log alpha_b's range: line amplitudes 10 x the mean weight (x_lo_) to the
  // pruning threshold, 1e-6 of it (x_hi_ = log prune_).
  double x_lo_ = 0.0, x_hi_ = 0.0;
  int groups_ = 0;
  std::vector<double> alpha_;
  std::vector<char> active_;
  double beta_ = 1.0, log_evidence_ = -INFINITY, r2_ = 0.0, gamma_sum_ = 0.0;
  // The current posterior (over the columns idx_ of the kept lines).
  std::vector<int> idx_;
  Vector mu_, prec_, sigma_diag_;
  Matrix linv_;
};

// One posterior: H = beta X_a^T X_a + diag(prec), mu = beta H^-1 X_a^T W y,
// the residual and the log evidence at the current hyperparameters.
void SparseLineLearning::posterior() {
  PollInterrupt();  // a stop asked from outside (Python's Ctrl-C), once per dense solve
  idx_.clear();
  for (int j = 0; j < lb_->cols; ++j)
    if (active_[lb_->line_of(j)]) idx_.push_back(j);
  const int m = static_cast<int>(idx_.size()), na = static_cast<int>(ne_->blocks.size());
  Matrix h(m, m);
  Vector b(m);
  prec_.resize(m);
  for (int q = 0; q < m; ++q) {
    for (int p = 0; p < m; ++p) h(p, q) = beta_ * lb_->xtx(idx_[p], idx_[q]);
    const int line = lb_->line_of(idx_[q]);
    // the free means get a vanishing precision (1e-12 of their data term)
    prec_(q) = line == 0 ? 1e-12 * h(q, q) : alpha_[line];
    b(q) = lb_->xty(idx_[q]);
  }
  h.diagonal() += prec_;
  const Eigen::LLT<Matrix> llt(h);
  if (llt.info() != Eigen::Success) throw RunError("identification: the spectral prior's system is not positive definite");
  mu_ = beta_ * llt.solve(b);
  linv_ = LowerInverse(llt.matrixLLT());
  sigma_diag_ = linv_.colwise().squaredNorm().transpose();
  // ||W y - X mu||^2, with X_a^T X_a mu = (H mu - prec .* mu) / beta
  const Vector xtx_mu = (h * mu_ - prec_.cwiseProduct(mu_)) / beta_;
  r2_ = std::max(1e-300, ne_->wy2 - 2 * b.dot(mu_) + mu_.dot(xtx_mu));
  double log_det = 0, log_prec = 0, penalty = 0;
  for (int q = 0; q < m; ++q) {
    log_det += 2 * std::log(llt.matrixLLT()(q, q));
    if (lb_->line_of(idx_[q]) > 0) log_prec += std::log(prec_(q)), penalty += prec_(q) * mu_(q) * mu_(q);
  }
  log_evidence_ = 0.5 * (-beta_ * r2_ - penalty - log_det + log_prec + ne_->equations * std::log(beta_ / (2 * M_PI)) +
                         na * std::log(2 * M_PI));
}

// The kept columns' positions in the posterior, by line (0: the means).
std::vector<std::vector<int>> SparseLineLearning::members() const {
  std::vector<std::vector<int>> by_line(groups_ + 1);
  for (int q = 0; q < static_cast<int>(idx_.size()); ++q) by_line[lb_->line_of(idx_[q])].push_back(q);
  return by_line;
}

// s_k, q_k of a line (LineShare). Kept lines: Sigma_bb = (alpha_b I +
// S_b^-)^-1 and mu_b = Sigma_bb Q_b^- from the posterior. Pruned lines:
//   S_b = beta X_b^T X_b - beta^2 X_b^T X_a Sigma X_a^T X_b,  Q_b = beta X_b^T (W y - X_a mu).
void SparseLineLearning::line_factors(int line, const std::vector<std::vector<int>>& members, Vector* sk,
                                      Vector* qk) const {
  const int m = static_cast<int>(idx_.size());
  Matrix sb;
  Vector qb;
  if (active_[line]) {
    const std::vector<int>& qs = members[line];
    const int gsize = static_cast<int>(qs.size());
    Matrix sbb(gsize, gsize);
    Vector mub(gsize);
    for (int p = 0; p < gsize; ++p) {
      mub(p) = mu_(qs[p]);
      for (int r = 0; r < gsize; ++r) sbb(p, r) = linv_.col(qs[p]).dot(linv_.col(qs[r]));
    }
    const Matrix sbb_inv = sbb.inverse();
    sb = sbb_inv;
    sb.diagonal().array() -= prec_(qs[0]);
    qb = sbb_inv * mub;
  } else {
    std::vector<int> cols_b;
    for (int j = 0; j < lb_->cols; ++j)
      if (lb_->line_of(j) == line) cols_b.push_back(j);
    const int gsize = static_cast<int>(cols_b.size());
    Matrix xab(m, gsize);
    sb.resize(gsize, gsize);
    qb.resize(gsize);
    for (int p = 0; p < gsize; ++p) {
      for (int q = 0; q < m; ++q) xab(q, p) = lb_->xtx(idx_[q], cols_b[p]);
      for (int r = 0; r < gsize; ++r) sb(p, r) = beta_ * lb_->xtx(cols_b[p], cols_b[r]);
      qb(p) = beta_ * (lb_->xty(cols_b[p]) - xab.col(p).dot(mu_));
    }
    const Matrix t = linv_.triangularView<Eigen::Lower>() * xab;
    sb -= beta_ * beta_ * t.transpose() * t;
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (sb + sb.transpose()));
  *sk = es.eigenvalues().cwiseMax(0.0);
  *qk = es.eigenvectors().transpose() * qb;
}

// With a log-uniform hyperprior on alpha_b (line amplitudes from 1e-6 to 10 x
// the mean axle weight), exp(M_b) = mean of exp(l_b) over it (quadrature) is
// the Bayes factor of the line present (its precision free) against absent.
// `x_top`: the quadrature point where l_b is largest.
double SparseLineLearning::integrated(const Vector& sk, const Vector& qk, double* x_top) const {
  constexpr int kQuadrature = 600;
  double top = -INFINITY;
  std::vector<double> values(kQuadrature);
  for (int i = 0; i < kQuadrature; ++i) {
    const double x = x_lo_ + (x_hi_ - x_lo_) * (i + 0.5) / kQuadrature;
    values[i] = LineShare(sk, qk, x);
    if (values[i] > top) top = values[i], *x_top = x;
  }
  double sum = 0;
  for (double v : values) sum += std::exp(v - top);
  return top + std::log(sum / kQuadrature);
}

// At convergence: a kept line with a Bayes factor below 1 (M_b < 0) is
// pruned and the iteration goes on (the maximised evidence keeps lines that
// fit the noise by a little; the Bayes factor charges them for their
// hyperparameter), if `prune`; a pruned line whose Bayes factor is above
// e^kReadmit is put back at the maximum of its share (the iteration
// prunes a line for good when its amplitude falls below the threshold, and
// the lines it leaves can make it wanted again: with the others adjusted a
// dropped line had M_b in the thousands on the three-axle truck at 25 m/s,
// credited to the criterion below although its forces were not in the
// posterior). `marginal`:
//   log p(y) ~ L(alpha^) - sum_kept l_b(x^_b) + sum_all M_b,
// the evidence with every line's precision integrated out, for the
// comparison with the other priors.
//
// kReadmit = 1 nat above the pruning's 0 (hysteresis, so that one line is
// not put back and pruned in turn) and kRevisions = 10 rounds of both, then
// readmission only (at once when a round leaves a set of lines an earlier
// one did: Ma Tau Wai's alternated between two from its second round, and
// the ten rounds cost 0.2 s): ASSUMPTIONS. Lines can still alternate (the
// tandem's at 25 m/s on class B did, 10 rounds), and stopping with the
// pruning left lines out that the criterion credited (+202 nats over the
// maximised evidence, dynamic error 1.07); stopping with the readmission
// keeps lines whose factor is below 1, which the criterion charges for
// (0.44). It ends: readmission only adds lines, and they are finite.
constexpr double kReadmit = 1.0;
constexpr int kRevisions = 10;

bool SparseLineLearning::revise_by_bayes_factor(bool prune, double* marginal) {
  const std::vector<std::vector<int>> members = this->members();
  bool changed = false;
  *marginal = log_evidence_;
  for (int line = 1; line <= groups_; ++line) {
    Vector sk, qk;
    line_factors(line, members, &sk, &qk);
    double x_top = x_hi_;
    const double m_b = integrated(sk, qk, &x_top);
    if (active_[line]) {
      if (prune && m_b < 0) active_[line] = 0, changed = true;
      *marginal -= LineShare(sk, qk, std::log(prec_(members[line][0])));
    } else if (m_b > kReadmit) {
      active_[line] = 1, changed = true;
      alpha_[line] = std::exp(std::min(BestLineShare(sk, qk, x_top, x_lo_, x_hi_), x_hi_ - 1.0));
    }
    *marginal += m_b;
  }
  return changed;
}

// The evidence updates of the line precisions and the noise scale: MacKay's
// (alpha_b = sum gamma / sum mu^2) or, `exact`, each line's maximum of its
// share of the evidence with the others held (BestLineShare), log alpha_b
// moved by at most kStep; the noise scale by MacKay's in both.
//
// kStep = 3 (a factor 20 in a line's precision per iteration) is an
// ASSUMPTION chosen by measurement on the sinusoidal and broadband
// benchmarks and Ma Tau Wai Test 3 (0.5, 1, 2.3, 3, 4.6 and unbounded
// tried): unbounded, the updates prune at once lines that MacKay's keep
// (the benchmark's front axle 1.84 -> 3.65% at 1% noise); at 1 they are
// rejected so often that the iteration is no faster than MacKay's alone.
constexpr double kStep = 3.0;

void SparseLineLearning::update_hyperparameters(bool exact) {
  const int m = static_cast<int>(idx_.size());
  std::vector<double> g(groups_ + 1, 0.0), mu2(groups_ + 1, 0.0);
  gamma_sum_ = 0;
  for (int q = 0; q < m; ++q) {
    const double gamma = 1 - prec_(q) * sigma_diag_(q);
    gamma_sum_ += gamma;
    const int line = lb_->line_of(idx_[q]);
    g[line] += gamma;
    mu2[line] += mu_(q) * mu_(q);
  }
  if (exact) {
    const std::vector<std::vector<int>> members = this->members();
    for (int line = 1; line <= groups_; ++line) {
      if (!active_[line]) continue;
      Vector sk, qk;
      line_factors(line, members, &sk, &qk);
      const double x0 = std::log(alpha_[line]);
      const double x = std::clamp(BestLineShare(sk, qk, x0, x_lo_, x_hi_), x0 - kStep, x0 + kStep);
      alpha_[line] = std::exp(x);
      if (x >= x_hi_) active_[line] = 0;
    }
  } else {
    for (int line = 1; line <= groups_; ++line) {
      if (!active_[line]) continue;
      alpha_[line] = std::max(g[line], 1e-300) / std::max(mu2[line], 1e-300);
      if (alpha_[line] > prune_) active_[line] = 0;
    }
  }
  // beta: the stated noise's scale, bounded to [0.01, 100] x the stated noise
  beta_ = std::clamp((ne_->equations - gamma_sum_) / r2_, 1e-4, 1e4);
}

// Each iteration tries the exact updates first and keeps them when they
// raise the evidence, else takes MacKay's from the same posterior (the
// exact ones, all lines at once, can overshoot: from the start, where every
// line's 10% amplitude over-explains the records, they prune them all).
// Converged when the evidence changes by less than 1e-6 of itself.
int SparseLineLearning::run(IdentificationResult* res) {
  r2_ = ne_->wy2;
  posterior();
  int it = 0, revisions = 0;
  std::vector<std::vector<char>> seen;  // the sets of lines the revisions left
  for (; it < 1000; ++it) {
    const double previous = log_evidence_;
    // MacKay's updates need the posterior but not its inverse factor: the
    // copy leaves that out (10 MB at 1122 columns).
    Matrix linv = std::move(linv_);
    SparseLineLearning before = *this;
    linv_ = std::move(linv);
    update_hyperparameters(true);
    posterior();
    if (log_evidence_ < previous) {
      *this = std::move(before);
      update_hyperparameters(false);
      posterior();
    }
    if (std::abs(log_evidence_ - previous) < 1e-6 * std::max(1.0, std::abs(log_evidence_))) {
      double marginal = 0;
      if (!revise_by_bayes_factor(revisions++ < kRevisions, &marginal)) {
        res->criterion_spectral = marginal;
        break;
      }
      // A set of lines seen before: they alternate; readmission only from here.
      if (std::find(seen.begin(), seen.end(), active_) != seen.end()) revisions = kRevisions;
      seen.push_back(active_);
      posterior();  // the iteration goes on with the lines revised
    }
  }
  return it;
}

Vector SparseLineLearning::finish(int it, double max_frequency, IdentificationResult* res) const {
  const std::vector<AxleBlock>& blocks = ne_->blocks;
  const int na = static_cast<int>(blocks.size()), per = lb_->per, nb = lb_->lines;
  Vector z = Vector::Zero(lb_->cols);
  for (size_t q = 0; q < idx_.size(); ++q) z(idx_[q]) = mu_(static_cast<int>(q));
  Vector f = Vector::Zero(ne_->rhs.size());
  double dynamic2 = 0;
  for (int a = 0; a < na; ++a) {
    f.segment(blocks[a].column, blocks[a].length) = lb_->phi[a] * z.segment(a * per, per);
    dynamic2 += (lb_->phi[a].rightCols(per - 1) * z.segment(a * per + 1, per - 1)).squaredNorm();
  }
  res->prior = ForcePrior::kSpectral;
  res->frequency_step = lb_->dnu;
  res->max_frequency = max_frequency;
  res->lines_searched = nb;
  res->iterations = it + 1;
  res->noise_scale = 1 / std::sqrt(beta_);
  res->evidence_spectral = log_evidence_;
  res->residual_norm = std::sqrt(r2_);
  res->solution_norm = std::sqrt(dynamic2);
  res->effective_parameters = gamma_sum_;
  res->lambda = 0;
  std::vector<int> kept;
  for (int line = 1; line <= nb; ++line)
    if (active_[line]) kept.push_back(line);
  res->line_frequency.clear();
  res->line_amplitude.resize(static_cast<int>(kept.size()), na);
  for (size_t r = 0; r < kept.size(); ++r) {
    res->line_frequency.push_back(kept[r] * lb_->dnu);
    for (int a = 0; a < na; ++a)
      res->line_amplitude(static_cast<int>(r), a) =
          blocks[a].scale * std::hypot(z(a * per + 2 * kept[r] - 1), z(a * per + 2 * kept[r]));
  }
  return f;
}

class SpectralPrior : public Prior {
 public:
  explicit SpectralPrior(double max_frequency) : max_frequency_(max_frequency) {}
  ForcePrior kind() const override { return ForcePrior::kSpectral; }
  Vector solve(const NormalEquations& ne, IdentificationResult* res) const override {
    const LineBasis basis = MakeLineBasis(ne, max_frequency_);
    SparseLineLearning sbl(ne, basis);
    const int it = sbl.run(res);
    return sbl.finish(it, max_frequency_, res);
  }
  double criterion(const IdentificationResult& r) const override { return r.criterion_spectral; }
  void copy_evidence(const IdentificationResult& from, IdentificationResult* to) const override {
    to->evidence_spectral = from.evidence_spectral;
    to->criterion_spectral = from.criterion_spectral;
  }

 private:
  double max_frequency_;
};

}  // namespace

std::unique_ptr<Prior> MakeSpectralPrior(double max_frequency) { return std::make_unique<SpectralPrior>(max_frequency); }

}  // namespace brvean::identification
