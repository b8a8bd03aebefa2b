// Time-domain moving force identification. See force_identification.h.
#include "brvean/force_identification.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <thread>

#include "brvean/errors.h"
#include "brvean/influence.h"
#include "brvean/interaction_solver.h"
#include "brvean/trajectory.h"

namespace brvean {
namespace {

using AxleLines = AxleLine;
std::vector<AxleLines> AxlesOf(const VehicleConfig& vehicle, const BridgeConfig& bridge) {
  return AxleLayoutOf(vehicle, bridge).axles;
}

struct Axle : AxleLines {
  int vehicle = 0;
  const VehicleConfig* config = nullptr;
  int first = -1, last = -1;   // identification steps on the span
  int column = 0;              // first unknown
};

// The compiled outputs behind the record's channels.
std::vector<const ResponseFunctional*> ChannelFunctionals(const PreparedBridge& prepared,
                                                          const MeasuredRecord& record) {
  std::vector<const ResponseFunctional*> rows;
  for (const auto& ch : record.channels) {
    const CompiledOutput* found = nullptr;
    for (const auto& o : prepared.outputs)
      if (!found && OutputColumnMatches(o.column, ch)) found = &o;
    if (!found) throw InputError(record.file + ": channel '" + ch + "' is not an output of the config");
    rows.push_back(&found->functional);
  }
  return rows;
}

// Static responses of the record's channels to a unit axle load, from the
// model by reciprocity (one solve per channel).
class StaticAxleResponse {
 public:
  StaticAxleResponse(const PreparedBridge& prepared, const MeasuredRecord& record)
      : model_(*prepared.model), rows_(ChannelFunctionals(prepared, record)) {
    const int n = model_.dof_count();
    kinv_rows_.resize(n, static_cast<int>(rows_.size()));
    for (size_t c = 0; c < rows_.size(); ++c) kinv_rows_.col(c) = rows_[c]->row.dense(n);
    kinv_rows_ = prepared.k_solver.solve(kinv_rows_);
  }
  int channels() const { return static_cast<int>(rows_.size()); }
  // out(c) += response of channel c to a unit load of `axle` at x.
  void add(const AxleLines& axle, double x, Eigen::Ref<Vector> out) const {
    for (size_t w = 0; w < axle.y.size(); ++w) {
      const LoadSite site = model_.vertical_load(x, axle.y[w]);
      if (!site.on_bridge) continue;
      for (size_t c = 0; c < rows_.size(); ++c)
        out(c) += axle.share[w] * (site.load.dot(kinv_rows_.col(c)) + rows_[c]->load_term(site, 1.0));
    }
  }

 private:
  const BridgeModel& model_;
  std::vector<const ResponseFunctional*> rows_;
  Matrix kinv_rows_;
};

// Channel weights of the static methods: 1 / the stated noise, or 1 / the
// channel's RMS.
Vector StaticChannelWeights(const MeasuredRecord& record) {
  const int nc = static_cast<int>(record.channels.size()), nt = static_cast<int>(record.time.size());
  Vector weight(nc);
  for (int c = 0; c < nc; ++c) {
    const double sigma = record.noise.empty() ? std::sqrt(record.values.col(c).squaredNorm() / nt) : record.noise[c];
    if (!(sigma > 0)) throw InputError(record.file + ": channel '" + record.channels[c] + "' is all zeros");
    weight(c) = 1.0 / sigma;
  }
  return weight;
}

// Moses' fit with the influence lines of `table`, or of the bridge `prepared`
// (exactly one of them given).
IdentificationResult StaticWeights(const Config& config, const MeasuredRecord& record,
                                   const InfluenceLineTable* table, const PreparedBridge* prepared);

// One axle's unknowns: its first column, how many samples, and its prior
// scale s_i.
struct AxleBlock {
  int column = 0, length = 0;
  double scale = 1.0;
};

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
//   beta = (neq - sum gamma) / ||W y - X mu||^2,
// until the log evidence changes by less than 1e-6 of itself. A line whose
// prior amplitude falls below 1e-6 of the mean axle weight is pruned (its
// columns leave H), so the later iterations run on the lines kept; at
// convergence the lines whose Bayes factor is below 1 are pruned too (below)
// and the iteration resumes.
Vector SpectralForces(const Matrix& normal, const Vector& rhs, double wy2, int neq,
                      const std::vector<AxleBlock>& blocks, double dt, double max_frequency, double weight_mean,
                      IdentificationResult* res) {
  const int na = static_cast<int>(blocks.size()), unknowns = static_cast<int>(rhs.size());
  int longest = 0;
  for (const AxleBlock& b : blocks) longest = std::max(longest, b.length);
  const double dnu = 1.0 / (2.0 * longest * dt);
  const int nb = std::max(0, static_cast<int>(std::floor(max_frequency / dnu + 1e-9)));
  const int per = 1 + 2 * nb, cols = na * per;
  // Phi_a (length x per) of each axle; N Phi (unknowns x cols) axle by axle.
  std::vector<Matrix> phi(na);
  for (int a = 0; a < na; ++a) {
    phi[a].resize(blocks[a].length, per);
    for (int k = 0; k < blocks[a].length; ++k) {
      phi[a](k, 0) = 1.0;
      for (int b = 1; b <= nb; ++b) {
        const double arg = 2 * M_PI * b * dnu * k * dt;
        phi[a](k, 2 * b - 1) = blocks[a].scale * std::cos(arg);
        phi[a](k, 2 * b) = blocks[a].scale * std::sin(arg);
      }
    }
  }
  Matrix n_phi(unknowns, cols);
  for (int a = 0; a < na; ++a)
    n_phi.middleCols(a * per, per).noalias() = normal.middleCols(blocks[a].column, blocks[a].length) * phi[a];
  Matrix xtx(cols, cols);
  Vector xty(cols);
  for (int a = 0; a < na; ++a) {
    xtx.middleRows(a * per, per).noalias() = phi[a].transpose() * n_phi.middleRows(blocks[a].column, blocks[a].length);
    xty.segment(a * per, per).noalias() = phi[a].transpose() * rhs.segment(blocks[a].column, blocks[a].length);
  }
  n_phi.resize(0, 0);
  xtx = 0.5 * (xtx + xtx.transpose()).eval();

  // Column j: axle j / per, line (j % per + 1) / 2 (0 = the free mean), one
  // hyperparameter per line for all axles. (One per line and axle was
  // tried: on the benchmark the 5 kN axle's lines were then pruned at 5%
  // noise, front RPE 7.3% against 4.7%.)
  const int groups = nb;
  auto line_of = [per](int j) { return (j % per + 1) / 2; };
  std::vector<double> alpha(groups + 1, 1.0 / std::pow(0.1 * weight_mean, 2));  // start: lines of 10% of the weight
  std::vector<char> active(groups + 1, 1);
  const double prune = 1e12 / (weight_mean * weight_mean);
  double beta = 1.0, log_evidence = -INFINITY, r2 = wy2, gamma_sum = 0;
  std::vector<int> idx;
  Vector mu;
  int it = 0;
  for (; it < 1000; ++it) {
    idx.clear();
    for (int j = 0; j < cols; ++j)
      if (active[line_of(j)]) idx.push_back(j);
    const int m = static_cast<int>(idx.size());
    Matrix h(m, m);
    Vector prec(m), b(m);
    for (int q = 0; q < m; ++q) {
      for (int p = 0; p < m; ++p) h(p, q) = beta * xtx(idx[p], idx[q]);
      const int line = line_of(idx[q]);
      // the free means get a vanishing precision (1e-12 of their data term)
      prec(q) = line == 0 ? 1e-12 * h(q, q) : alpha[line];
      b(q) = xty(idx[q]);
    }
    h.diagonal() += prec;
    const Eigen::LLT<Matrix> llt(h);
    if (llt.info() != Eigen::Success) throw RunError("identification: the spectral prior's system is not positive definite");
    mu = beta * llt.solve(b);
    Matrix linv = Matrix::Identity(m, m);
    llt.matrixL().solveInPlace(linv);
    const Vector sigma_diag = linv.colwise().squaredNorm().transpose();
    // ||W y - X mu||^2, with X_a^T X_a mu = (H mu - prec .* mu) / beta
    const Vector xtx_mu = (h * mu - prec.cwiseProduct(mu)) / beta;
    r2 = std::max(1e-300, wy2 - 2 * b.dot(mu) + mu.dot(xtx_mu));
    double log_det = 0, log_prec = 0, penalty = 0;
    for (int q = 0; q < m; ++q) {
      log_det += 2 * std::log(llt.matrixLLT()(q, q));
      if (line_of(idx[q]) > 0) log_prec += std::log(prec(q)), penalty += prec(q) * mu(q) * mu(q);
    }
    const double previous = log_evidence;
    log_evidence = 0.5 * (-beta * r2 - penalty - log_det + log_prec + neq * std::log(beta / (2 * M_PI)) +
                          na * std::log(2 * M_PI));
    if (std::abs(log_evidence - previous) < 1e-6 * std::max(1.0, std::abs(log_evidence))) {
      // Converged. Each line's share of the log evidence as a function of
      // x = log alpha_b, the other hyperparameters held (Tipping & Faul 2003,
      // for a group of g coefficients; s_k, q_k the eigenvalues of its
      // sparsity matrix S_b^- and its quality vector Q_b^- in their basis):
      //   l_b(x) = sum_k [x - log(e^x + s_k) + q_k^2 / (e^x + s_k)] / 2,  l_b(inf) = 0
      // (the line absent). Kept lines: Sigma_bb = (alpha_b I + S_b^-)^-1 and
      // mu_b = Sigma_bb Q_b^- from the posterior. Pruned lines:
      //   S_b = beta X_b^T X_b - beta^2 X_b^T X_a Sigma X_a^T X_b,  Q_b = beta X_b^T (W y - X_a mu).
      // With a log-uniform hyperprior on alpha_b (line amplitudes from 1e-6
      // to 10 x the mean axle weight), exp(M_b) = mean of exp(l_b) over it
      // (quadrature) is the Bayes factor of the line present (its precision
      // free) against absent. A kept line with M_b < 0 is pruned and the
      // iteration goes on (the maximised evidence keeps lines that fit the
      // noise by a little; the Bayes factor charges them for their
      // hyperparameter); at the end
      //   log p(y) ~ L(alpha^) - sum_kept l_b(x^_b) + sum_all M_b,
      // the evidence with every line's precision integrated out, for the
      // comparison with the smooth prior.
      std::vector<std::vector<int>> members(groups + 1);
      for (int q = 0; q < m; ++q) members[line_of(idx[q])].push_back(q);
      const double x_lo = -2 * std::log(10 * weight_mean), x_hi = -2 * std::log(1e-6 * weight_mean);
      constexpr int kQuadrature = 600;
      // s_k, q_k of a line.
      auto line_factors = [&](int line, Vector* sk, Vector* qk) {
        Matrix sb;
        Vector qb;
        if (active[line]) {
          const std::vector<int>& qs = members[line];
          const int gsize = static_cast<int>(qs.size());
          Matrix sbb(gsize, gsize);
          Vector mub(gsize);
          for (int p = 0; p < gsize; ++p) {
            mub(p) = mu(qs[p]);
            for (int r = 0; r < gsize; ++r) sbb(p, r) = linv.col(qs[p]).dot(linv.col(qs[r]));
          }
          const Matrix sbb_inv = sbb.inverse();
          sb = sbb_inv;
          sb.diagonal().array() -= prec(qs[0]);
          qb = sbb_inv * mub;
        } else {
          std::vector<int> cols_b;
          for (int j = 0; j < cols; ++j)
            if (line_of(j) == line) cols_b.push_back(j);
          const int gsize = static_cast<int>(cols_b.size());
          Matrix xab(m, gsize);
          sb.resize(gsize, gsize);
          qb.resize(gsize);
          for (int p = 0; p < gsize; ++p) {
            for (int q = 0; q < m; ++q) xab(q, p) = xtx(idx[q], cols_b[p]);
            for (int r = 0; r < gsize; ++r) sb(p, r) = beta * xtx(cols_b[p], cols_b[r]);
            qb(p) = beta * (xty(cols_b[p]) - xab.col(p).dot(mu));
          }
          const Matrix t = linv.triangularView<Eigen::Lower>() * xab;
          sb -= beta * beta * t.transpose() * t;
        }
        const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (sb + sb.transpose()));
        *sk = es.eigenvalues().cwiseMax(0.0);
        *qk = es.eigenvectors().transpose() * qb;
      };
      auto share = [](const Vector& sk, const Vector& qk, double x) {
        double l = 0;
        for (int k = 0; k < sk.size(); ++k) {
          const double d = std::exp(x) + sk(k);
          l += 0.5 * (x - std::log(d) + qk(k) * qk(k) / d);
        }
        return l;
      };
      auto integrated = [&](const Vector& sk, const Vector& qk) {
        double top = -INFINITY;
        std::vector<double> values(kQuadrature);
        for (int i = 0; i < kQuadrature; ++i) {
          values[i] = share(sk, qk, x_lo + (x_hi - x_lo) * (i + 0.5) / kQuadrature);
          top = std::max(top, values[i]);
        }
        double sum = 0;
        for (double v : values) sum += std::exp(v - top);
        return top + std::log(sum / kQuadrature);
      };
      bool pruned = false;
      double marginal = log_evidence;
      for (int line = 1; line <= groups; ++line) {
        Vector sk, qk;
        line_factors(line, &sk, &qk);
        const double m_b = integrated(sk, qk);
        if (active[line]) {
          if (m_b < 0) active[line] = 0, pruned = true;
          marginal -= share(sk, qk, std::log(prec(members[line][0])));
        }
        marginal += m_b;
      }
      if (!pruned) {
        res->criterion_spectral = marginal;
        break;
      }
      log_evidence = -INFINITY;  // the iteration goes on without them
      continue;
    }
    // Evidence updates.
    std::vector<double> g(groups + 1, 0.0), mu2(groups + 1, 0.0);
    gamma_sum = 0;
    for (int q = 0; q < m; ++q) {
      const double gamma = 1 - prec(q) * sigma_diag(q);
      gamma_sum += gamma;
      const int line = line_of(idx[q]);
      g[line] += gamma;
      mu2[line] += mu(q) * mu(q);
    }
    for (int line = 1; line <= groups; ++line) {
      if (!active[line]) continue;
      alpha[line] = std::max(g[line], 1e-300) / std::max(mu2[line], 1e-300);
      if (alpha[line] > prune) active[line] = 0;
    }
    // beta: the stated noise's scale, bounded to [0.01, 100] x the stated noise
    beta = std::clamp((neq - gamma_sum) / r2, 1e-4, 1e4);
  }

  // Forces, line amplitudes.
  Vector z = Vector::Zero(cols);
  for (size_t q = 0; q < idx.size(); ++q) z(idx[q]) = mu(static_cast<int>(q));
  Vector f = Vector::Zero(unknowns);
  double dynamic2 = 0;
  for (int a = 0; a < na; ++a) {
    f.segment(blocks[a].column, blocks[a].length) = phi[a] * z.segment(a * per, per);
    dynamic2 += (phi[a].rightCols(per - 1) * z.segment(a * per + 1, per - 1)).squaredNorm();
  }
  res->prior = ForcePrior::kSpectral;
  res->frequency_step = dnu;
  res->max_frequency = max_frequency;
  res->lines_searched = nb;
  res->iterations = it + 1;
  res->noise_scale = 1 / std::sqrt(beta);
  res->evidence_spectral = log_evidence;
  res->residual_norm = std::sqrt(r2);
  res->solution_norm = std::sqrt(dynamic2);
  res->effective_parameters = gamma_sum;
  res->lambda = 0;
  std::vector<int> kept;
  for (int line = 1; line <= nb; ++line)
    if (active[line]) kept.push_back(line);
  res->line_frequency.clear();
  res->line_amplitude.resize(static_cast<int>(kept.size()), na);
  for (size_t r = 0; r < kept.size(); ++r) {
    res->line_frequency.push_back(kept[r] * dnu);
    for (int a = 0; a < na; ++a)
      res->line_amplitude(static_cast<int>(r), a) =
          blocks[a].scale * std::hypot(z(a * per + 2 * kept[r] - 1), z(a * per + 2 * kept[r]));
  }
  return f;
}

// The smooth prior (ForcePrior::kSmooth): the difference penalty of the
// chosen order (with mean reversion), the weight by the chosen rule, every
// weight in closed form from one generalised eigen decomposition of
// (A^T W^2 A, L^T L). Also the prior's log evidence, maximised over the weight
// and the noise scale (see below), for the comparison with the spectral prior.
Vector SmoothForces(const Matrix& normal, const Vector& rhs, double wy2, int neq, const std::vector<AxleBlock>& blocks,
                    double dt, const IdentificationSpec& spec, IdentificationResult* res) {
  const int unknowns = static_cast<int>(rhs.size());
  Vector f;
  // L^T L of the chosen order, block-diagonal over axles.
  Matrix ltl = Matrix::Zero(unknowns, unknowns);
  for (const AxleBlock& ax : blocks) {
    const int len = ax.length, o = ax.column;
    const double s2 = 1.0 / (ax.scale * ax.scale);
    if (spec.order == 0) {
      ltl.block(o, o, len, len).diagonal().array() += s2;
    } else {
      const int rows_l = len - spec.order;
      for (int r = 0; r < rows_l; ++r) {
        Vector stencil = spec.order == 1 ? Vector((Vector(2) << -1, 1).finished())
                                         : Vector((Vector(3) << 1, -2, 1).finished());
        for (int p = 0; p < stencil.size(); ++p)
          for (int q = 0; q < stencil.size(); ++q) ltl(o + r + p, o + r + q) += s2 * stencil(p) * stencil(q);
      }
      // Mean reversion: + (dt / tau)^(2 order) ||f - mean(f)||^2. With
      // order 1 this is the action of an Ornstein-Uhlenbeck process of
      // correlation time tau about the axle's (free, unpenalised) mean:
      // where the records hardly see the axle (entering, leaving, beside a
      // heavier axle) its force returns to its mean instead of wandering
      // like the random walk that ||D f||^2 alone encodes.
      if (spec.correlation_time > 0) {
        const double kappa = s2 * std::pow(dt / spec.correlation_time, 2 * spec.order);
        auto block = ltl.block(o, o, len, len);
        block.array() -= kappa / len;
        block.diagonal().array() += kappa;
      }
    }
  }
  const double ltl_trace = ltl.trace();
  const double delta = 1e-10 * ltl_trace / unknowns;  // jitter: B = L^T L + delta I
  Matrix bmat = ltl;
  bmat.diagonal().array() += delta;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> ges(normal, bmat);
  if (ges.info() != Eigen::Success) throw RunError("identification: generalised eigen decomposition failed");
  const Vector lam = ges.eigenvalues().cwiseMax(0.0);
  const Matrix& v = ges.eigenvectors();
  const Vector cvec = v.transpose() * rhs;
  const double scale = normal.trace() / bmat.trace();
  auto residual2 = [&](double l) {
    return std::max(0.0, wy2 - (cvec.array().square() * (lam.array() + 2 * l) / (lam.array() + l).square()).sum());
  };
  auto solution2 = [&](double l) { return (cvec.array().square() / (lam.array() + l).square()).sum(); };
  // The weights searched, by every rule: 10^kLogWeightMin ... 10^kLogWeightMax
  // relative to trace(N) / trace(L^T L) (at 10% noise on the benchmark GCV
  // picks ~1e2, on a noise-free record from another mesh ~1e-7).
  constexpr double kLogWeightMin = -14.0, kLogWeightMax = 6.0, kLogWeightStep = 0.1;
  // The log evidence of the prior (orders 1 and 2, whose axle means are free):
  // f ~ N(0, (alpha B)^-1), noise precision beta, B = L^T L + delta I (delta
  // the jitter above, the prior on each axle's unit mean direction). With
  // B-orthonormal eigenvectors |beta N + alpha B| = |B| prod (beta lam_i +
  // alpha), so with l = alpha / beta and E(l) = ||W y||^2 - sum c_i^2 /
  // (lam_i + l) (the minimum of the Tikhonov functional)
  //   log p = -beta E / 2 - sum log(lam_i + l) / 2 + u log(l) / 2 + neq log(beta / 2 pi) / 2.
  // The means made flat in the axle-mean coordinate (as the spectral prior's
  // are): - (n_means / 2) log(alpha delta / 2 pi) - sum log(len_i) / 2. The
  // beta that maximises it is (neq - n_means) / E(l); maximised over the grid
  // of l too.
  const bool free_means = spec.order > 0;
  const int n_means = static_cast<int>(blocks.size());
  double log_len = 0;
  for (const AxleBlock& b : blocks) log_len += std::log(static_cast<double>(b.length));
  std::vector<double> log_ps;
  const int grid = static_cast<int>(std::lround((kLogWeightMax - kLogWeightMin) / kLogWeightStep));
  for (int i = 0; i <= grid; ++i) {
    const double l = scale * std::pow(10.0, kLogWeightMin + kLogWeightStep * i);
    const double trace_h = (lam.array() / (lam.array() + l)).sum();
    res->lambdas.push_back(l / scale);
    res->gcv.push_back(neq * residual2(l) / std::pow(neq - trace_h, 2));
    res->lcurve_residual.push_back(std::sqrt(residual2(l)));
    res->lcurve_solution.push_back(std::sqrt(solution2(l)));
    const double e = wy2 - (cvec.array().square() / (lam.array() + l)).sum();
    if (free_means && e > 0) {
      const double beta = (neq - n_means) / e;
      log_ps.push_back(-0.5 * beta * e - 0.5 * (lam.array() + l).log().sum() + 0.5 * unknowns * std::log(l) +
                       0.5 * neq * std::log(beta / (2 * M_PI)) -
                       0.5 * n_means * std::log(l * beta * delta / (2 * M_PI)) - 0.5 * log_len);
    }
  }
  const double gcv_weight = res->lambdas[std::min_element(res->gcv.begin(), res->gcv.end()) - res->gcv.begin()];
  res->evidence_smooth = NAN;
  if (!log_ps.empty()) {
    const double best = *std::max_element(log_ps.begin(), log_ps.end());
    res->evidence_smooth = best;
    // Integrated over a log-uniform prior on l across the grid's range.
    double sum = 0;
    for (double v : log_ps) sum += std::exp(v - best);
    res->criterion_smooth = best + std::log(sum * kLogWeightStep / (kLogWeightMax - kLogWeightMin));
  }
  if (spec.rule == WeightRule::kGiven) {
    res->lambda = spec.weight;
  } else if (spec.rule == WeightRule::kGcv) {
    res->lambda = gcv_weight;
  } else if (spec.rule == WeightRule::kDiscrepancy) {
    // Morozov's discrepancy principle: the weight whose residual equals the
    // stated noise, ||W (A f - y)||^2 = number of equations (W = 1/sigma per
    // sample). The residual grows monotonically with lambda: bisection on
    // log lambda over the grid's range.
    double lo = kLogWeightMin, hi = kLogWeightMax;
    if (residual2(scale * std::pow(10.0, hi)) < neq) {
      res->lambda = std::pow(10.0, hi);
      res->warning = "discrepancy principle: even the strongest regularisation fits the records better than "
                    "the stated noise (is measured.noise too large?); used the largest weight";
    } else if (residual2(scale * std::pow(10.0, lo)) > neq) {
      res->lambda = gcv_weight;
      res->warning = "discrepancy principle: no weight fits the records to the stated noise (model error, or "
                    "measured.noise too small); used the GCV weight";
    } else {
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (residual2(scale * std::pow(10.0, mid)) < neq ? lo : hi) = mid;
      }
      res->lambda = std::pow(10.0, 0.5 * (lo + hi));
    }
  } else {
    // L-curve corner (Hansen): the point of maximum curvature of
    // (log rho, log eta) as functions of log lambda, both analytic here, on a
    // fine grid. Only where the curve is a curve: the residual above 1.001 x
    // its floor (below it the solution norm grows with no change in fit) and
    // the solution norm above 1.001 x its floor (first/second-order L leave
    // constants/lines unpenalised, so eta tends to a floor for large lambda).
    const double fine = 0.02;
    const int nf = static_cast<int>(std::lround((kLogWeightMax - kLogWeightMin) / fine));
    std::vector<double> x(nf + 1), y(nf + 1), lg(nf + 1);
    for (int k = 0; k <= nf; ++k) {
      lg[k] = kLogWeightMin + fine * k;
      const double lk = scale * std::pow(10.0, lg[k]);
      x[k] = 0.5 * std::log10(std::max(residual2(lk), 1e-300));
      y[k] = 0.5 * std::log10(std::max(solution2(lk), 1e-300));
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
    res->lambda = std::pow(10.0, pick_log);
  }
  const double l = res->lambda * scale;
  f = v * cvec.cwiseQuotient(lam + Vector::Constant(lam.size(), l));
  res->residual_norm = std::sqrt(residual2(l));
  res->solution_norm = std::sqrt(solution2(l));
  res->effective_parameters = (lam.array() / (lam.array() + l)).sum();
  return f;
}

}  // namespace

double RelativePercentageError(const Vector& identified, const Vector& truth) {
  return 100.0 * (identified - truth).norm() / truth.norm();
}

IdentificationResult IdentifyForces(const Config& config, const MeasuredRecord& record,
                                    const IdentificationSpec& spec) {
  const auto start = std::chrono::steady_clock::now();
  IdentificationResult res;
  res.channels = record.channels;
  if (config.vehicles.empty()) throw InputError(config.source_file + ": vehicles: identify needs the axle positions");
  if (spec.rule == WeightRule::kDiscrepancy && record.noise.empty())
    throw InputError(config.source_file +
                     ": identification.regularization.weight: discrepancy needs the records' noise "
                     "(identification.measured.noise)");
  const auto prepared = PrepareBridge(config);
  const BridgeModel& model = *prepared->model;
  const NaturalModes& modes = prepared->modes;
  const int nm = std::min<int>(config.analysis.modes, static_cast<int>(modes.omega.size()));

  // Channels -> compiled outputs.
  const std::vector<const ResponseFunctional*> rows = ChannelFunctionals(*prepared, record);
  const int nc = static_cast<int>(rows.size());

  // Resample the record to the identification rate (block means).
  const int nr = static_cast<int>(record.time.size());
  if (nr < 4) throw InputError(record.file + ": too few samples");
  const double dt_rec = (record.time.back() - record.time.front()) / (nr - 1);
  for (int k = 1; k < nr; ++k)
    if (std::abs(record.time[k] - record.time[k - 1] - dt_rec) > 1e-3 * dt_rec)
      throw InputError(record.file + ":" +
                       std::to_string(static_cast<size_t>(k) < record.lines.size() ? record.lines[k] : k + 2) +
                       ": time step is not uniform");
  const int block = std::max(1, static_cast<int>(std::lround(1.0 / (spec.rate_hz * dt_rec))));
  const int nt = nr / block;
  const double dt = block * dt_rec;
  res.time.resize(nt);
  res.measured = Matrix::Zero(nt, nc);
  for (int k = 0; k < nt; ++k) {
    double t = 0;
    for (int b = 0; b < block; ++b) t += record.time[k * block + b];
    res.time[k] = t / block;
    for (int b = 0; b < block; ++b) res.measured.row(k) += record.values.row(k * block + b) / block;
  }
  std::vector<double> weight(nc);
  for (int c = 0; c < nc; ++c) {
    const double sigma = record.noise.empty()
                             ? 0.01 * std::sqrt(record.values.col(c).squaredNorm() / nr)
                             : record.noise[c] / std::sqrt(static_cast<double>(block));
    if (!(sigma > 0)) throw InputError(record.file + ": channel '" + record.channels[c] + "' is all zeros");
    weight[c] = 1.0 / sigma;
  }

  // Axles and when they are on the span.
  std::vector<Axle> axles;
  const double span = config.bridge.span, approach = config.road.approach;
  for (size_t v = 0; v < config.vehicles.size(); ++v)
    for (const AxleLines& lines : AxlesOf(config.vehicles[v], config.bridge)) {
      Axle a;
      static_cast<AxleLines&>(a) = lines;
      a.vehicle = static_cast<int>(v);
      a.config = &config.vehicles[v];
      axles.push_back(a);
    }
  int unknowns = 0;
  for (auto& a : axles) {
    for (int k = 0; k < nt; ++k) {
      const double x = -approach + a.config->speed * std::max(0.0, res.time[k] - a.config->entry_time) - a.offset;
      if (x > 0 && x < span) {
        if (a.first < 0) a.first = k;
        a.last = k;
      }
    }
    if (a.first < 0)
      throw InputError(config.source_file + ": vehicles[" + std::to_string(a.vehicle) + "] axle " +
                       std::to_string(a.number) + " is never on the span during the record");
    a.column = unknowns;
    unknowns += a.last - a.first + 1;
    res.axle_columns.push_back("axle:" + std::to_string(a.vehicle) + ":" + std::to_string(a.number));
  }
  if (nc < static_cast<int>(axles.size()))
    res.warning = "fewer channels (" + std::to_string(nc) + ") than axles (" + std::to_string(axles.size()) +
                  "): the problem is ill-posed and the forces rest on the regularisation";

  // Modal impulse responses h_m(l): q at l fine steps after a unit modal
  // pulse (the Newmark recursion of bridge_dynamics.cpp, same damping), on
  // q_sub sub-steps per identification step (at most 1 ms and T1/100): the
  // forces are piecewise linear between identification samples and move with
  // the axles inside a step.
  const int q_sub = std::max(1, static_cast<int>(std::ceil(dt / std::min(1e-3, 2 * M_PI / modes.omega(0) / 100))));
  const double dtf = dt / q_sub;
  const int nf = (nt - 1) * q_sub + 1;
  const double b_ = config.analysis.newmark_beta, g_ = config.analysis.newmark_gamma;
  const double a0 = 1 / (b_ * dtf * dtf), a1 = g_ / (b_ * dtf), a2 = 1 / (b_ * dtf), a3 = 1 / (2 * b_) - 1;
  const double a4 = g_ / b_ - 1, a5 = dtf / 2 * (g_ / b_ - 2), a6 = dtf * (1 - g_), a7 = g_ * dtf;
  Matrix h(nf, nm);
  for (int m = 0; m < nm; ++m) {
    const double w = modes.omega(m);
    const double c = prepared->damping.alpha + prepared->damping.beta * w * w;
    const double k_hat = w * w + a0 + a1 * c;
    double q = 1.0 / k_hat, qdd = a0 * q, qd = a7 * qdd;
    h(0, m) = q;
    for (int l = 1; l < nf; ++l) {
      const double qn = (a0 * q + a2 * qd + a3 * qdd + c * (a1 * q + a4 * qd + a5 * qdd)) / k_hat;
      const double qddn = a0 * (qn - q) - a2 * qd - a3 * qdd;
      qd += a6 * qdd + a7 * qddn;
      qdd = qddn;
      q = qn;
      h(l, m) = q;
    }
  }
  // Output rows on the modes, and the static correction of the truncated modes.
  const int n = model.dof_count();
  Matrix out_modal(nc, nm);
  Matrix kinv_rows(n, nc);
  for (int c = 0; c < nc; ++c) {
    for (int m = 0; m < nm; ++m) out_modal(c, m) = rows[c]->row.dot(modes.shapes.col(m));
    kinv_rows.col(c) = rows[c]->row.dense(n);
  }
  kinv_rows = prepared->k_solver.solve(kinv_rows);
  const Vector inv_w2 = modes.omega.head(nm).cwiseInverse().cwiseAbs2();

  // A (rows: step-major, channel-minor; columns: axle blocks of steps).
  const int neq = nt * nc;
  Matrix a_mat = Matrix::Zero(neq, unknowns);
  // Coarse-sample rows of h at each fine offset: hk(o)(k, m) = h(k q - o, m).
  auto axle_x = [&](const Axle& ax, double t) {
    return -approach + ax.config->speed * std::max(0.0, t - ax.config->entry_time) - ax.offset;
  };
  auto unit_load = [&](const Axle& ax, double x, std::vector<LoadSite>* sites) {
    Vector f = Vector::Zero(n);  // nodal loads of a unit axle force at x
    if (sites) sites->clear();
    for (size_t w = 0; w < ax.y.size(); ++w) {
      LoadSite site = model.vertical_load(x, ax.y[w]);
      if (site.on_bridge) f += ax.share[w] * site.load.dense(n);
      if (sites) sites->push_back(site);
    }
    return f;
  };
  const double t0 = res.time.front();
  for (const Axle& ax : axles) {
    for (int j = ax.first; j <= ax.last; ++j) {
      const int col = ax.column + (j - ax.first);
      // The hat of sample j over fine steps i in (j-1, j+1) identification steps.
      Matrix qcoarse = Matrix::Zero(nt, nm);  // modal displacement at the coarse samples
      for (int i = std::max(0, (j - 1) * q_sub + 1); i <= std::min(nf - 1, (j + 1) * q_sub - 1); ++i) {
        const double hat = 1.0 - std::abs(i - j * q_sub) / static_cast<double>(q_sub);
        const double x = axle_x(ax, t0 + i * dtf);
        if (hat <= 0 || x <= 0 || x >= span) continue;
        const Vector s = modes.shapes.leftCols(nm).transpose() * unit_load(ax, x, nullptr);
        for (int k = (i + q_sub - 1) / q_sub; k < nt; ++k)
          qcoarse.row(k) += hat * s.transpose().cwiseProduct(h.row(k * q_sub - i));
      }
      const Matrix resp = qcoarse * out_modal.transpose();  // nt x nc
      for (int k = 0; k < nt; ++k)
        for (int c = 0; c < nc; ++c) a_mat(k * nc + c, col) = resp(k, c);
      std::vector<LoadSite> sites;
      const Vector f = unit_load(ax, axle_x(ax, res.time[j]), &sites);
      const Vector s = modes.shapes.leftCols(nm).transpose() * f;
      // Quasi-static response of the truncated modes, at the loaded step.
      for (int c = 0; c < nc; ++c) {
        double corr = kinv_rows.col(c).dot(f) - out_modal.row(c).dot(s.cwiseProduct(inv_w2));
        for (size_t w = 0; w < sites.size(); ++w)
          if (sites[w].on_bridge) corr += rows[c]->load_term(sites[w], ax.share[w]);
        a_mat(j * nc + c, col) += corr;
      }
    }
  }
  // Per-axle scale of the regulariser: the static weights of Moses' fit of
  // the same record relative to their mean (floored at 5% of the mean so
  // that an axle the static fit sees as empty keeps some freedom); Moses'
  // gross weight is also the check on the result below.
  res.regularization_scale.assign(axles.size(), 1.0);
  const IdentificationResult moses = StaticWeights(config, record, nullptr, prepared.get());
  res.static_check_gross = moses.gross_weight;
  if (spec.scale_by_weight && axles.size() > 1) {
    double mean = 0;
    for (double w : moses.static_weights) mean += std::abs(w) / moses.static_weights.size();
    if (mean > 0)
      for (size_t a = 0; a < axles.size(); ++a)
        res.regularization_scale[a] = std::max(0.05, std::abs(moses.static_weights[a]) / mean);
  }

  Vector y(neq), wvec(neq);
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) {
      y(k * nc + c) = res.measured(k, c);
      wvec(k * nc + c) = weight[c];
    }
  const Matrix wa = wvec.asDiagonal() * a_mat;
  const Vector wy = wvec.cwiseProduct(y);
  // A^T W^2 A by a symmetric rank update (half the flops of the product).
  Matrix normal = Matrix::Zero(unknowns, unknowns);
  normal.selfadjointView<Eigen::Lower>().rankUpdate(wa.transpose());
  normal = normal.selfadjointView<Eigen::Lower>();
  const Vector rhs = wa.transpose() * wy;

  const double wy2 = wy.squaredNorm();
  std::vector<AxleBlock> blocks;
  for (size_t a = 0; a < axles.size(); ++a)
    blocks.push_back({axles[a].column, axles[a].last - axles[a].first + 1, res.regularization_scale[a]});
  double weight_mean = 0;
  for (double w : moses.static_weights) weight_mean += std::abs(w) / moses.static_weights.size();
  const double fmax = spec.max_frequency > 0 ? spec.max_frequency : std::min(40.0, spec.rate_hz / 4);
  if (spec.prior != ForcePrior::kSmooth && fmax >= 0.5 / dt)
    throw InputError(config.source_file + ": identification.regularization.max_frequency (" + std::to_string(fmax) +
                     " Hz) is not below the Nyquist frequency of the identification rate (" +
                     std::to_string(0.5 / dt) + " Hz)");
  // kAuto: both priors, on the two cores (independent, each deterministic),
  // and the forces of the one with the larger evidence.
  IdentificationResult smooth = res, spectral = res;
  Vector f_smooth, f_spectral;
  auto run_spectral = [&] {
    f_spectral = SpectralForces(normal, rhs, wy2, neq, blocks, dt, fmax, weight_mean > 0 ? weight_mean : 1e4, &spectral);
  };
  auto run_smooth = [&] { f_smooth = SmoothForces(normal, rhs, wy2, neq, blocks, dt, spec, &smooth); };
  if (spec.prior == ForcePrior::kAuto) {
    std::exception_ptr failed;
    std::thread worker([&] {
      try {
        run_spectral();
      } catch (...) {
        failed = std::current_exception();
      }
    });
    try {
      run_smooth();
    } catch (...) {
      worker.join();
      throw;
    }
    worker.join();
    if (failed) std::rethrow_exception(failed);
  } else if (spec.prior == ForcePrior::kSpectral) {
    run_spectral();
  } else {
    run_smooth();
  }
  // The comparison (kAuto): each prior's evidence with its hyperparameters
  // integrated out over log-uniform hyperpriors (the spectral prior's line
  // precisions, the smooth prior's weight; the noise scale maximised in
  // both), i.e. Bayesian model comparison. The maximised evidences are
  // optimistic in proportion to the hyperparameters: with them the spectral
  // prior won on broadband loads where its error was 1.3-1.6 x the smooth
  // prior's. A prior whose evidence could not be computed loses.
  bool use_spectral = spec.prior == ForcePrior::kSpectral;
  if (spec.prior == ForcePrior::kAuto)
    use_spectral = std::isnan(smooth.criterion_smooth) ||
                   (!std::isnan(spectral.criterion_spectral) && spectral.criterion_spectral >= smooth.criterion_smooth);
  res = use_spectral ? std::move(spectral) : std::move(smooth);
  Vector f = use_spectral ? std::move(f_spectral) : std::move(f_smooth);
  if (spec.prior == ForcePrior::kAuto) {
    const IdentificationResult& sm = use_spectral ? smooth : res;
    const IdentificationResult& sp = use_spectral ? res : spectral;
    res.evidence_smooth = sm.evidence_smooth, res.criterion_smooth = sm.criterion_smooth;
    res.evidence_spectral = sp.evidence_spectral, res.criterion_spectral = sp.criterion_spectral;
  }
  res.unknowns = unknowns;
  res.equations = neq;
  // How much of the solution the records determine: the effective number of
  // parameters trace(H) = sum lam_i / (lam_i + l) of the generalised problem
  // (measured: Ma Tau Wai 49% of the unknowns; benchmark 28 / 14 / 9% at 1 /
  // 5 / 10% noise). Below 2% the forces are essentially the regulariser's.
  // (Smooth prior only: the spectral prior's forces are few lines by design,
  // its sum gamma counts line coefficients, not force values.)
  if (res.prior == ForcePrior::kSmooth && res.effective_parameters < 0.02 * unknowns) {
    const std::string what = "ill-conditioned or over-regularised: the records determine about " +
                             std::to_string(static_cast<int>(std::lround(res.effective_parameters))) + " of " +
                             std::to_string(unknowns) + " force values; the rest come from the regularisation";
    res.warning = res.warning.empty() ? what : res.warning + "; " + what;
  }

  res.forces = Matrix::Constant(nt, static_cast<int>(axles.size()), NAN);
  for (size_t a = 0; a < axles.size(); ++a) {
    const Axle& ax = axles[a];
    double sum = 0;
    for (int k = ax.first; k <= ax.last; ++k) {
      res.forces(k, static_cast<int>(a)) = f(ax.column + k - ax.first);
      sum += f(ax.column + k - ax.first);
    }
    res.static_weights.push_back(sum / (ax.last - ax.first + 1));
    res.gross_weight += res.static_weights.back();
  }
  // The gross weight of a time-domain identification should agree with the
  // static fit's (which has two orders fewer unknowns): far apart, the weight
  // chosen is too small and the forces follow model error or noise (seen
  // with GCV on a noise-free record from another mesh, where the misfit is
  // correlated model error, not white noise).
  if (std::abs(moses.gross_weight) > 0 &&
      std::abs(res.gross_weight - moses.gross_weight) > 0.1 * std::abs(moses.gross_weight)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the gross weight (%.6g N) differs from the static influence-line fit's (%.6g N) by %.0f%%: the "
                  "regularisation weight is probably too small (state measured.noise and use weight: discrepancy, "
                  "or give a larger weight)",
                  res.gross_weight, moses.gross_weight,
                  100 * std::abs(res.gross_weight - moses.gross_weight) / std::abs(moses.gross_weight));
    res.warning = res.warning.empty() ? std::string(buf) : res.warning + "; " + buf;
  }
  const Vector fit = a_mat * f;
  res.fit.resize(nt, nc);
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) res.fit(k, c) = fit(k * nc + c);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

namespace {
// Linear interpolation of column c of a table at x (0 outside the span).
double TableAt(const InfluenceLineTable& t, int c, double x) {
  if (x <= t.x.front() || x >= t.x.back()) return 0.0;
  const auto it = std::upper_bound(t.x.begin(), t.x.end(), x);
  const size_t j = static_cast<size_t>(it - t.x.begin()) - 1;
  const double f = (x - t.x[j]) / (t.x[j + 1] - t.x[j]);
  return (1 - f) * t.values(j, c) + f * t.values(j + 1, c);
}
}  // namespace

InfluenceLineTable CalibrateInfluenceLines(const Config& config, const MeasuredRecord& record, int intervals) {
  if (config.vehicles.size() != 1)
    throw InputError(config.source_file + ": influence-line calibration needs exactly one (known) vehicle");
  if (intervals < 4) throw InputError(config.source_file + ": influence-line calibration needs at least 4 intervals");
  const VehicleConfig& vehicle = config.vehicles[0];
  const std::vector<AxleLines> axles = AxlesOf(vehicle, config.bridge);
  const double span = config.bridge.span, approach = config.road.approach, dx = span / intervals;
  const int nu = intervals - 1;  // interior ordinates; IL = 0 at both supports
  const int nt = static_cast<int>(record.time.size()), nc = static_cast<int>(record.channels.size());
  Matrix a = Matrix::Zero(nt, nu);
  bool seen = false;
  for (int k = 0; k < nt; ++k)
    for (size_t i = 0; i < axles.size(); ++i) {
      const double x = -approach + vehicle.speed * std::max(0.0, record.time[k] - vehicle.entry_time) - axles[i].offset;
      if (x <= 0 || x >= span) continue;
      seen = true;
      const double u = x / dx;
      const int j = std::min(intervals - 1, static_cast<int>(u));
      const double f = u - j;
      // hat functions of ordinates j and j+1 (ordinate m is unknown m-1)
      if (j >= 1) a(k, j - 1) += axles[i].load * (1 - f);
      if (j + 1 <= nu) a(k, j) += axles[i].load * f;
    }
  if (!seen) throw InputError(config.source_file + ": vehicles[0] is never on the span during the record");
  // Second differences of the ordinates (with the zero end values).
  Matrix d2 = Matrix::Zero(nu, nu);
  for (int m = 0; m < nu; ++m) {
    d2(m, m) = -2;
    if (m > 0) d2(m, m - 1) = 1;
    if (m + 1 < nu) d2(m, m + 1) = 1;
  }
  // The smoothing weight by generalised cross validation over all channels:
  // GCV(mu) = n ||Y - A X_mu||^2 / (n - trace H_mu)^2 (a two-axle truck
  // leaves the lines poorly determined at the wavelength 2 x spacing, where
  // W1 + W2 e^{-ik s} is smallest, and the record's dynamics and noise are
  // amplified there without it).
  const Matrix ata = a.transpose() * a;
  const Matrix reg = d2.transpose() * d2;
  const Matrix aty = a.transpose() * record.values;
  const double yty = record.values.squaredNorm(), scale = ata.trace() / reg.trace();
  double best_gcv = INFINITY, mu = 0;
  Matrix ordinates;
  for (double e = -10; e <= 2.01; e += 0.25) {
    const double m = scale * std::pow(10.0, e);
    const Eigen::LDLT<Matrix> ldlt(ata + m * reg);
    if (ldlt.info() != Eigen::Success) continue;
    const Matrix x = ldlt.solve(aty);
    // ||Y - A X||^2 = Y'Y - 2 X'A'Y + X'A'A X, per channel summed
    const double rss = std::max(0.0, yty - 2 * (x.cwiseProduct(aty)).sum() + (x.cwiseProduct(ata * x)).sum());
    const double dof = nt - ldlt.solve(ata).trace();
    if (!(dof > 0)) continue;
    const double gcv = nt * nc * rss / (dof * dof);
    if (gcv < best_gcv) best_gcv = gcv, mu = m, ordinates = x;
  }
  if (!std::isfinite(best_gcv))
    throw InputError(record.file + ": the record does not determine the influence lines (the axles cover too little of the span)");
  InfluenceLineTable t;
  t.channels = record.channels;
  t.smoothing = mu / scale;
  t.values = Matrix::Zero(intervals + 1, nc);
  for (int m = 0; m <= intervals; ++m) t.x.push_back(m * dx);
  t.x.back() = span;
  t.values.middleRows(1, nu) = ordinates;
  return t;
}

IdentificationResult IdentifyStaticWeights(const Config& config, const MeasuredRecord& record,
                                           const InfluenceLineTable* table) {
  if (table) return StaticWeights(config, record, table, nullptr);
  const auto prepared = PrepareBridge(config);
  return StaticWeights(config, record, nullptr, prepared.get());
}

namespace {
IdentificationResult StaticWeights(const Config& config, const MeasuredRecord& record,
                                   const InfluenceLineTable* table, const PreparedBridge* prepared) {
  const auto start = std::chrono::steady_clock::now();
  IdentificationResult res;
  res.channels = record.channels;
  if (config.vehicles.empty()) throw InputError(config.source_file + ": vehicles: identify needs the axle positions");
  const int nc = static_cast<int>(record.channels.size()), nt = static_cast<int>(record.time.size());
  const Vector weight = StaticChannelWeights(record);
  // The influence lines: a calibrated table's, or the model's.
  std::vector<int> table_column(nc, -1);
  std::unique_ptr<StaticAxleResponse> model_lines;
  if (table) {
    for (int c = 0; c < nc; ++c) {
      const auto it = std::find(table->channels.begin(), table->channels.end(), record.channels[c]);
      if (it == table->channels.end())
        throw InputError(record.file + ": channel '" + record.channels[c] + "' has no calibrated influence line");
      table_column[c] = static_cast<int>(it - table->channels.begin());
    }
  } else {
    model_lines = std::make_unique<StaticAxleResponse>(*prepared, record);
  }
  struct StaticAxle {
    const VehicleConfig* v;
    AxleLines lines;
    bool seen = false;
  };
  std::vector<StaticAxle> axles;
  for (size_t v = 0; v < config.vehicles.size(); ++v)
    for (const AxleLines& lines : AxlesOf(config.vehicles[v], config.bridge)) {
      axles.push_back({&config.vehicles[v], lines});
      res.axle_columns.push_back("axle:" + std::to_string(v) + ":" + std::to_string(lines.number));
    }
  const int na = static_cast<int>(axles.size());
  const double span = config.bridge.span, approach = config.road.approach;
  Matrix a_mat = Matrix::Zero(nt * nc, na);
  Vector y(nt * nc), line(nc);
  res.forces = Matrix::Constant(nt, na, NAN);
  for (int k = 0; k < nt; ++k) {
    for (int c = 0; c < nc; ++c) y(k * nc + c) = weight(c) * record.values(k, c);
    for (int i = 0; i < na; ++i) {
      StaticAxle& ax = axles[i];
      const double x = -approach + ax.v->speed * std::max(0.0, record.time[k] - ax.v->entry_time) - ax.lines.offset;
      if (x <= 0 || x >= span) continue;
      ax.seen = true;
      res.forces(k, i) = 0;  // marks "on the span"; filled below
      line.setZero();
      if (table) {
        for (int c = 0; c < nc; ++c) line(c) = TableAt(*table, table_column[c], x);
      } else {
        model_lines->add(ax.lines, x, line);
      }
      a_mat.block(k * nc, i, nc, 1) = weight.cwiseProduct(line);
    }
  }
  for (int i = 0; i < na; ++i)
    if (!axles[i].seen) throw InputError(config.source_file + ": " + res.axle_columns[i] + " is never on the span during the record");
  if (nc * nt < na) throw InputError(record.file + ": fewer samples than axles");
  const Vector wts = a_mat.colPivHouseholderQr().solve(y);
  {
    // Axles whose influence-line columns are nearly dependent (e.g. a tandem
    // spaced closer than the lines can resolve) cannot be weighed separately.
    const Eigen::JacobiSVD<Matrix> svd(a_mat);
    const Vector sv = svd.singularValues();
    const double cond = sv(0) / std::max(sv(sv.size() - 1), 1e-300);
    // Measured on Ma Tau Wai: 3.3 at 4.6 m spacing, 7 at 2 m, 14 at 1 m, 45 at
    // 0.3 m (weights there off by a factor 10); the split errors grow with it.
    res.condition_number = cond;
    if (cond > 30) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "ill-conditioned: the axle weights are poorly separable from these records (condition number "
                    "%.3g); the gross weight is reliable, the split is not",
                    cond);
      res.warning = text;
    }
  }
  const Vector fit = a_mat * wts;
  res.residual_norm = (fit - y).norm();
  for (int i = 0; i < na; ++i) {
    res.static_weights.push_back(wts(i));
    res.gross_weight += wts(i);
    for (int k = 0; k < nt; ++k)
      if (!std::isnan(res.forces(k, i))) res.forces(k, i) = wts(i);
  }
  res.time = record.time;
  res.measured = record.values;
  res.fit.resize(nt, nc);
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) res.fit(k, c) = fit(k * nc + c) / weight(c);
  res.unknowns = na;
  res.equations = nt * nc;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

// Nelder-Mead simplex minimisation of f over R^n from x0 with initial steps
// `step` (Lagarias et al. 1998 coefficients), to a relative spread `tol` in
// f or `max_evals` evaluations.
template <class F>
Vector NelderMead(F&& f, Vector x0, const Vector& step, double tol, int max_evals, int* evals) {
  const int n = static_cast<int>(x0.size());
  std::vector<Vector> x(n + 1, x0);
  std::vector<double> fx(n + 1);
  for (int i = 0; i < n; ++i) x[i + 1](i) += step(i);
  for (int i = 0; i <= n; ++i) fx[i] = f(x[i]);
  *evals += n + 1;
  std::vector<int> order(n + 1);
  while (*evals < max_evals) {
    for (int i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[n], second = order[n - 1];
    if (std::abs(fx[worst] - fx[best]) <= tol * (std::abs(fx[best]) + 1e-300)) break;
    Vector centroid = Vector::Zero(n);
    for (int i = 0; i < n; ++i) centroid += x[order[i]] / n;
    const Vector xr = centroid + (centroid - x[worst]);
    const double fr = f(xr);
    ++*evals;
    if (fr < fx[best]) {
      const Vector xe = centroid + 2.0 * (centroid - x[worst]);
      const double fe = f(xe);
      ++*evals;
      if (fe < fr) {
        x[worst] = xe, fx[worst] = fe;
      } else {
        x[worst] = xr, fx[worst] = fr;
      }
    } else if (fr < fx[second]) {
      x[worst] = xr, fx[worst] = fr;
    } else {
      const bool outside = fr < fx[worst];
      const Vector xc = outside ? Vector(centroid + 0.5 * (xr - centroid)) : Vector(centroid + 0.5 * (x[worst] - centroid));
      const double fc = f(xc);
      ++*evals;
      if (fc < (outside ? fr : fx[worst])) {
        x[worst] = xc, fx[worst] = fc;
      } else {
        for (int i = 1; i <= n; ++i) {
          x[order[i]] = x[best] + 0.5 * (x[order[i]] - x[best]);
          fx[order[i]] = f(x[order[i]]);
        }
        *evals += n;
      }
    }
  }
  int best = 0;
  for (int i = 1; i <= n; ++i)
    if (fx[i] < fx[best]) best = i;
  return x[best];
}

}  // namespace

KinematicsResult EstimateAxleKinematics(const Config& config, const MeasuredRecord& record,
                                        const KinematicsEstimate& what, Config* updated) {
  const auto start = std::chrono::steady_clock::now();
  if (config.vehicles.size() != 1)
    throw InputError(config.source_file + ": identification.estimate needs exactly one vehicle (got " +
                     std::to_string(config.vehicles.size()) + ")");
  const VehicleConfig& vehicle = config.vehicles[0];
  if (AxlesOf(vehicle, config.bridge).size() < 2 && what.spacing)
    throw InputError(config.source_file + ": identification.estimate: spacing needs a vehicle with two or more axles");
  const auto prepared = PrepareBridge(config);
  const StaticAxleResponse lines(*prepared, record);
  const int nc = lines.channels();
  const std::vector<AxleLines> axles = AxlesOf(vehicle, config.bridge);
  const int na = static_cast<int>(axles.size());

  // Axle influence lines tabulated on a fine grid (exact at the grid points;
  // linear in between): IL[a](j, c) for a unit axle load at x_j.
  const double span = config.bridge.span;
  const int grid = 2000;
  const double dx = span / grid;
  std::vector<Matrix> il(na, Matrix::Zero(grid + 1, nc));
  Vector line(nc);
  for (int a = 0; a < na; ++a)
    for (int j = 0; j <= grid; ++j) {
      line.setZero();
      lines.add(axles[a], std::min(j * dx, span), line);
      il[a].row(j) = line.transpose();
    }

  // The record, weighted by channel, thinned to at most ~4000 samples (the
  // static response is smooth; the fit needs its shape, not every sample).
  const int nr = static_cast<int>(record.time.size());
  const int stride = std::max(1, nr / 4000);
  std::vector<double> t;
  std::vector<Vector> yk;
  const Vector weight = StaticChannelWeights(record);
  double yy = 0;
  for (int k = 0; k < nr; k += stride) {
    t.push_back(record.time[k]);
    yk.push_back(record.values.row(k).transpose().cwiseProduct(weight));
    yy += yk.back().squaredNorm();
  }

  // Parameters: speed v, the time t_front the front axle reaches x = 0, and
  // the offsets of axles 2..na. Residual with the weights projected out.
  const double approach = config.road.approach;
  const double v0 = vehicle.speed, t_front0 = vehicle.entry_time + approach / v0;
  std::vector<double> offsets0;
  for (const auto& a : axles) offsets0.push_back(a.offset);
  Matrix ata(na, na);
  Vector atb(na);
  Matrix row(nc, na);
  auto residual = [&](double v, double t_front, const std::vector<double>& offsets) {
    if (!(v > 0)) return std::sqrt(yy);
    ata.setZero();
    atb.setZero();
    for (size_t k = 0; k < t.size(); ++k) {
      bool any = false;
      for (int a = 0; a < na; ++a) {
        const double x = v * (t[k] - t_front) - offsets[a];
        if (x <= 0 || x >= span) {
          row.col(a).setZero();
          continue;
        }
        const double u = x / dx;
        const int j = std::min(grid - 1, static_cast<int>(u));
        const double f = u - j;
        row.col(a) = ((1 - f) * il[a].row(j) + f * il[a].row(j + 1)).transpose().cwiseProduct(weight);
        any = true;
      }
      if (!any) continue;
      ata.noalias() += row.transpose() * row;
      atb.noalias() += row.transpose() * yk[k];
    }
    // Axles never on the span during the record contribute nothing.
    for (int a = 0; a < na; ++a)
      if (ata(a, a) <= 0) ata(a, a) = 1;
    const Vector w = ata.ldlt().solve(atb);
    return std::sqrt(std::max(0.0, yy - atb.dot(w)));
  };

  KinematicsResult res;
  res.residual_initial = residual(v0, t_front0, offsets0);
  double v = v0, t_front = t_front0;
  std::vector<double> offsets = offsets0;
  const double crossing = span / v0;  // s
  // Coarse grid over speed (+-40%), arrival time (+-half a crossing) and a
  // common scale of the spacings (+-30%), each only when it is free.
  double spacing_scale = 1.0;
  {
    double best = res.residual_initial;
    const int nv = what.speed ? 41 : 1, nt = what.entry_time ? 41 : 1, ns = what.spacing && na > 1 ? 13 : 1;
    if (nv * nt * ns > 1) {
      const int cv = nv > 1 && nt > 1 && ns > 1 ? 21 : nv, ct = nv > 1 && nt > 1 && ns > 1 ? 21 : nt;
      std::vector<double> off(offsets0.size());
      for (int i = 0; i < cv; ++i)
        for (int j = 0; j < ct; ++j)
          for (int m = 0; m < ns; ++m) {
            const double vi = cv > 1 ? v0 * (0.6 + 0.8 * i / (cv - 1)) : v0;
            const double tj = ct > 1 ? t_front0 + crossing * (-0.5 + 1.0 * j / (ct - 1)) : t_front0;
            const double sm = ns > 1 ? 0.7 + 0.6 * m / (ns - 1) : 1.0;
            for (size_t a = 0; a < off.size(); ++a) off[a] = offsets0[a] * sm;
            const double r = residual(vi, tj, off);
            ++res.evaluations;
            if (r < best) best = r, v = vi, t_front = tj, spacing_scale = sm;
          }
    }
  }
  for (size_t a = 0; a < offsets.size(); ++a) offsets[a] = offsets0[a] * spacing_scale;
  // Refinement over everything asked for, scaled to O(1).
  std::vector<int> free_offsets;
  if (what.spacing)
    for (int a = 1; a < na; ++a) free_offsets.push_back(a);
  const int dim = (what.speed ? 1 : 0) + (what.entry_time ? 1 : 0) + static_cast<int>(free_offsets.size());
  // Nelder-Mead, restarted from its own result until it stops improving (a
  // collapsed simplex in a curved valley is the usual failure).
  for (int restart = 0; dim > 0 && restart < 4; ++restart) {
    const double v_start = v, t_start = t_front, before = residual(v, t_front, offsets);
    const std::vector<double> off_start = offsets;
    auto unpack = [&](const Vector& p, double* vv, double* tt, std::vector<double>* off) {
      int k = 0;
      *vv = what.speed ? v_start * (1 + 0.1 * p(k++)) : v0;
      *tt = what.entry_time ? t_start + 0.05 * crossing * p(k++) : t_front0;
      *off = off_start;
      for (int a : free_offsets) (*off)[a] = off_start[a] * (1 + 0.1 * p(k++));
    };
    auto objective = [&](const Vector& p) {
      double vv, tt;
      std::vector<double> off;
      unpack(p, &vv, &tt, &off);
      return residual(vv, tt, off);
    };
    const Vector p = NelderMead(objective, Vector::Zero(dim), Vector::Constant(dim, restart == 0 ? 0.2 : 0.05), 1e-12,
                                400 * dim, &res.evaluations);
    unpack(p, &v, &t_front, &offsets);
    if (residual(v, t_front, offsets) > before * (1 - 1e-9)) break;
  }
  res.residual_final = residual(v, t_front, offsets);
  res.speed = v;
  res.entry_time = t_front - approach / v;
  res.axle_offsets = offsets;
  if (updated) {
    *updated = config;
    VehicleConfig& u = updated->vehicles[0];
    u.speed = v;
    u.entry_time = res.entry_time;
    if (auto* t = u.get<RigidTruckParameters>()) t->axle_offsets = offsets;
    if (auto* m = u.get<MovingForceParameters>()) m->axle_offsets = offsets;
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace brvean
