// The vehicle prior (ForcePrior::kVehicle, see force_identification.h): each
// axle's force f_i = m_i 1 + d_i, the mean m_i free (flat) and the dynamic
// part d_i ~ N(0, C_i / beta), C_i = (rho w s_i)^2 R(theta) with R the
// autocorrelation of a linear quarter car's tyre force on a road of white
// vertical velocity (the physics of a vehicle on an ISO 8608 road), w the
// mean static weight, s_i the axle's scale, beta the noise precision scale.
// theta = (body and hop frequencies, suspension damping, unsprung mass
// ratio) and rho maximise the log evidence (Nelder-Mead in their logs, the
// noise scale in closed form); the criterion of prior: auto integrates them
// out by Laplace's approximation over log-uniform hyperpriors on the ranges
// below. The forces are the posterior mean.
//
// Evidence (the same constants as the smooth and spectral priors': the
// means flat with density 1 in N): with G = N + sum_i Q_i, Q_i = C_i^-1 -
// C_i^-1 1 1^T C_i^-1 / (1^T C_i^-1 1) (the precision of d_i with the mean
// integrated out), E = ||W y||^2 - b^T G^-1 b and n the number of axles,
//   log p = -beta E / 2 + (neq - n) log(beta) / 2 - neq log(2 pi) / 2
//           - log|G| / 2 + sum_i [ -log|C_i| - log(1^T C_i^-1 1) + log(2 pi) ] / 2,
// maximised by beta = (neq - n) / E. Cost per evaluation: one Cholesky of
// each axle's Toeplitz R (its inverse) and one of G (unknowns^3 / 3).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/thread_pool.h"
#include "identification.h"
#include "nelder_mead.h"

namespace brvean {

namespace {

using Matrix4 = Eigen::Matrix4d;

// exp(a) by scaling and squaring of a 12-term Taylor series (|a| / 2^s <=
// 0.05: the truncation is below 1e-19 of 1).
Matrix4 Exponential(const Matrix4& a) {
  int s = 0;
  double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.05) norm /= 2, ++s;
  const Matrix4 b = a / std::ldexp(1.0, s);
  Matrix4 term = Matrix4::Identity(), sum = Matrix4::Identity();
  for (int k = 1; k <= 12; ++k) {
    term = term * b / k;
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

}  // namespace

// State x = (z_s - z_u, z_u - z_r, v_s, v_u) of the quarter car (body mass 1,
// axle mass mu), input the road's white vertical velocity w: dx/dt = F x +
// l w, l = (0, -1, 0, 0). The tyre force is k_t (z_u - z_r), so its
// autocovariance is k_t^2 [exp(F tau) P]_22, P the stationary covariance
// (F P + P F^T + l l^T = 0, solved as a 16 x 16 linear system).
std::vector<double> QuarterCarForceAutocorrelation(const QuarterCarSpectrum& car, double dt, int lags) {
  const double mu = car.mass_ratio, ks = std::pow(2 * M_PI * car.body_hz, 2);
  const double kt = mu * std::pow(2 * M_PI * car.hop_hz, 2) - ks, cs = 2 * car.damping * std::sqrt(ks);
  if (!(mu > 0) || !(ks > 0) || !(kt > 0) || !(cs > 0) || !(dt > 0) || lags < 1) return {};
  Matrix4 f;
  f << 0, 0, 1, -1,                    // d(z_s - z_u)/dt
      0, 0, 0, 1,                      // d(z_u - z_r)/dt (+ the road's -w)
      -ks, 0, -cs, cs,                 // body
      ks / mu, -kt / mu, cs / mu, -cs / mu;  // axle
  Eigen::Matrix<double, 16, 16> lyap;
  const Matrix4 eye = Matrix4::Identity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      lyap.block<4, 4>(4 * i, 4 * j) = f(i, j) * eye + (i == j ? f : Matrix4::Zero().eval());
  // vec(F P + P F^T) = (I kron F + F kron I) vec(P), column-major vec; the
  // block (i, j) above is F(i, j) I + delta_ij F, i.e. F kron I + I kron F.
  Eigen::Matrix<double, 16, 1> rhs = Eigen::Matrix<double, 16, 1>::Zero();
  rhs(1 * 4 + 1) = -1.0;  // -vec(l l^T): only (2, 2)
  const Eigen::Matrix<double, 16, 1> p = lyap.fullPivLu().solve(rhs);
  Matrix4 cov = Eigen::Map<const Matrix4>(p.data());
  if (!(cov(1, 1) > 0) || !cov.allFinite()) return {};
  const Matrix4 step = Exponential(f * dt);
  std::vector<double> r(lags);
  const double c0 = cov(1, 1);
  for (int k = 0; k < lags; ++k) {
    r[k] = cov(1, 1) / c0;
    cov = step * cov;
  }
  return r;
}

namespace identification {
namespace {

// The hyperparameters searched, in their logs, and the ranges of their
// log-uniform hyperpriors. ASSUMPTIONS, chosen to hold road vehicles: body
// bounce 0.5-6 Hz, axle hop 4-40 Hz (leaf-spring trucks 8-15 Hz, stiff
// tyres higher), suspension damping ratio 0.05-1 (dampers 0.1-0.4; dry
// friction acts as heavy damping at small amplitudes; the benchmark's
// trucks fitted 0.18-0.99), unsprung mass 3-50% of the sprung,
// dynamic amplitude rho 1e-4 to 1 of the mean static weight (the spectral
// prior's line amplitudes span 1e-6 to 10).
struct Range {
  double lo, hi;
};
constexpr Range kRanges[5] = {{1e-4, 1.0}, {0.5, 6.0}, {4.0, 40.0}, {0.05, 1.0}, {0.03, 0.5}};
constexpr int kDims = 5;
// Starting point: a leaf-spring truck (body 2 Hz, hop 12 Hz, damping 0.2,
// unsprung 12%); the amplitude by a scan.
const double kStart[kDims] = {0.05, 2.0, 12.0, 0.2, 0.12};

struct Hyper {
  double amplitude;
  QuarterCarSpectrum car;
};

Hyper FromLogs(const Vector& z) {
  return {std::exp(z(0)), {std::exp(z(1)), std::exp(z(2)), std::exp(z(3)), std::exp(z(4))}};
}

bool Inside(const Vector& z) {
  for (int j = 0; j < kDims; ++j)
    if (!(z(j) >= std::log(kRanges[j].lo) && z(j) <= std::log(kRanges[j].hi))) return false;
  return true;
}

struct Posterior {
  Vector f;
  double beta = 1.0, log_evidence = -INFINITY, e = 0.0;
};

// The log evidence at h (the noise scale maximised), and optionally the
// posterior mean; -inf where the car is infeasible or a factorisation fails.
double LogEvidence(const NormalEquations& ne, const Hyper& h, Posterior* out) {
  int longest = 0;
  for (const AxleBlock& b : ne.blocks) longest = std::max(longest, b.length);
  const std::vector<double> corr = QuarterCarForceAutocorrelation(h.car, ne.dt, longest);
  if (corr.empty()) return -INFINITY;
  Matrix g = ne.normal;
  double prior_terms = 0;
  for (const AxleBlock& b : ne.blocks) {
    const int n = b.length;
    Matrix r(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) r(i, j) = corr[std::abs(i - j)];
    r.diagonal().array() += 1e-9;  // jitter (the correlation is smooth: R is near-singular at fine steps)
    const Eigen::LLT<Matrix> llt(r);
    if (llt.info() != Eigen::Success) return -INFINITY;
    const Matrix rinv = llt.solve(Matrix::Identity(n, n));
    const Vector g1 = rinv.rowwise().sum();
    const double one_g = g1.sum(), var = std::pow(h.amplitude * ne.weight_mean * b.scale, 2);
    g.block(b.column, b.column, n, n) += (rinv - g1 * g1.transpose() / one_g) / var;
    const double log_det_r = 2 * llt.matrixLLT().diagonal().array().log().sum();
    prior_terms += -0.5 * (n * std::log(var) + log_det_r) - 0.5 * std::log(one_g / var) + 0.5 * std::log(2 * M_PI);
  }
  const Eigen::LLT<Matrix> lg(g);
  if (lg.info() != Eigen::Success) return -INFINITY;
  Vector f = lg.solve(ne.rhs);
  const double e = ne.wy2 - ne.rhs.dot(f);
  const int free = ne.equations - static_cast<int>(ne.blocks.size());
  if (!(e > 0) || free <= 0) return -INFINITY;
  const double beta = free / e;
  const double log_p = -0.5 * free + 0.5 * free * std::log(beta) - 0.5 * ne.equations * std::log(2 * M_PI) -
                       lg.matrixLLT().diagonal().array().log().sum() + prior_terms;
  if (out) *out = {std::move(f), beta, log_p, e};
  return log_p;
}

// Laplace's approximation of the log evidence integrated over the
// log-uniform hyperpriors: log p* + (d/2) log 2 pi - log|H| / 2 - sum log
// range_j, H the negative Hessian in the logs by central differences (step
// 0.05, on the hardware threads). Eigenvalues of H are floored at 2 pi /
// G^2, G the geometric mean of the ranges (a flat direction contributes at
// most a whole range: hyperparameters the records do not determine cost
// nothing, and gain nothing).
double Laplace(const NormalEquations& ne, const Vector& z, double best) {
  constexpr double h = 0.05;
  std::vector<Vector> points;
  for (int i = 0; i < kDims; ++i)
    for (int j = i; j < kDims; ++j)
      for (int si : {1, -1})
        for (int sj : {1, -1}) {
          if (i == j && si != sj) continue;  // the diagonal needs z +- 2h e_i only
          Vector p = z;
          p(i) += si * h;
          p(j) += sj * h;
          points.push_back(p);
        }
  std::vector<double> value(points.size());
  ParallelFor(points.size(), HardwareThreads(), [&](size_t k) {
    value[k] = Inside(points[k]) ? LogEvidence(ne, FromLogs(points[k]), nullptr) : -INFINITY;
  });
  Eigen::Matrix<double, kDims, kDims> hess;
  size_t k = 0;
  for (int i = 0; i < kDims; ++i)
    for (int j = i; j < kDims; ++j) {
      if (i == j) {
        hess(i, i) = -(value[k] - 2 * best + value[k + 1]) / (4 * h * h);
        k += 2;
      } else {
        hess(i, j) = hess(j, i) = -(value[k] - value[k + 1] - value[k + 2] + value[k + 3]) / (4 * h * h);
        k += 4;
      }
    }
  double log_range = 0;
  for (const Range& r : kRanges) log_range += std::log(std::log(r.hi / r.lo));
  if (!hess.allFinite()) return best - log_range;  // at a bound: no curvature, the point estimate
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kDims, kDims>> eig(hess);
  const double floor = 2 * M_PI / std::exp(2 * log_range / kDims);
  const double log_det = eig.eigenvalues().cwiseMax(floor).array().log().sum();
  return best + 0.5 * kDims * std::log(2 * M_PI) - 0.5 * log_det - log_range;
}

// The problem restricted to forces linear between every `factor`-th sample
// of each axle (f = P f_c, P linear interpolation; the last coarse node may
// lie past the axle's last sample): N_c = P^T N P, b_c = P^T b, the coarse
// samples factor x dt apart. The hyperparameters are searched on it (cost /
// factor^3 per evaluation); the forces and the evidence reported come from
// the whole problem at the hyperparameters found.
NormalEquations Coarsen(const NormalEquations& ne, int factor) {
  NormalEquations c = ne;
  c.dt = ne.dt * factor;
  const int fine = static_cast<int>(ne.rhs.size());
  std::vector<Eigen::Triplet<double>> entries;
  int cols = 0;
  c.blocks.clear();
  for (const AxleBlock& b : ne.blocks) {
    const int nodes = (b.length - 1 + factor - 1) / factor + 1;
    c.blocks.push_back({cols, nodes, b.scale});
    for (int k = 0; k < b.length; ++k) {
      const int j = k / factor;
      const double w = static_cast<double>(k % factor) / factor;
      entries.emplace_back(b.column + k, cols + j, 1 - w);
      if (w > 0) entries.emplace_back(b.column + k, cols + j + 1, w);
    }
    cols += nodes;
  }
  Eigen::SparseMatrix<double> p(fine, cols);
  p.setFromTriplets(entries.begin(), entries.end());
  const Matrix np = ne.normal * p;
  c.normal = Matrix(p.transpose() * np);
  c.rhs = p.transpose() * ne.rhs;
  return c;
}

// ASSUMPTION: the search runs on every k-th sample, k the smallest of 1, 2,
// 4 that leaves at most 400 coarse unknowns (an evaluation then costs
// ~10 ms here) and the largest that keeps the coarse rate at 50 Hz or more
// (Nyquist 25 Hz, above the axle hop of trucks, 8-15 Hz). Measured on
// bench_dynamic_loads' beam (12 road x speed cases, ~270 unknowns a truck
// at 15 m/s; mean dynamic error of the two- / three-axle truck): k = 2
// 0.239 / 0.491 at 0.6 / 1.2 s per identification, k = 4 0.245 / 0.519 at
// 0.16 / 0.33 s; Ma Tau Wai Test 3 (1400 unknowns) 67 s at k = 2, 3.5 s at
// k = 4.
int Coarsening(int unknowns, double dt) {
  const int by_rate = std::clamp(static_cast<int>(std::floor(1.0 / (50.0 * dt) + 1e-9)), 1, 4);
  int k = 1;
  while (k < by_rate && unknowns > 400 * k) k *= 2;
  return std::min(k, by_rate);
}
// ASSUMPTION: the simplex is converged when its log evidences agree within
// 0.02 nats (the priors auto compares differ by nats to hundreds).
constexpr double kNelderMeadNats = 0.02;

}  // namespace

double VehicleLogEvidence(const NormalEquations& ne, double amplitude, const QuarterCarSpectrum& car, Vector* mean,
                          double* beta) {
  Posterior post;
  const double v = LogEvidence(ne, {amplitude, car}, mean || beta ? &post : nullptr);
  if (mean) *mean = post.f;
  if (beta) *beta = post.beta;
  return v;
}

namespace {

class VehiclePrior : public Prior {
 public:
  ForcePrior kind() const override { return ForcePrior::kVehicle; }
  Vector solve(const NormalEquations& fine, IdentificationResult* res) const override {
    int evals = 0;
    const NormalEquations ne = Coarsen(fine, Coarsening(static_cast<int>(fine.rhs.size()), fine.dt));
    Vector z(kDims);
    for (int j = 0; j < kDims; ++j) z(j) = std::log(kStart[j]);
    // The amplitude first, the car held: a scan every half decade.
    double best = -INFINITY, best_amp = z(0);
    for (double la = std::log(kRanges[0].lo); la <= std::log(kRanges[0].hi) + 1e-9; la += 0.5 * std::log(10.0)) {
      z(0) = la;
      const double v = LogEvidence(ne, FromLogs(z), nullptr);
      ++evals;
      if (v > best) best = v, best_amp = la;
    }
    z(0) = best_amp;
    // Then everything, Nelder-Mead on -log p, to a spread of kNelderMeadNats
    // (the tolerance is relative to |log p|).
    auto objective = [&](const Vector& x) {
      return Inside(x) ? -LogEvidence(ne, FromLogs(x), nullptr) : INFINITY;
    };
    const double tol = kNelderMeadNats / std::max(1.0, std::abs(best));
    z = NelderMead(objective, z, Vector::Constant(kDims, 0.3), tol, 300, &evals);
    const double coarse_best = LogEvidence(ne, FromLogs(z), nullptr);
    Posterior post;
    LogEvidence(fine, FromLogs(z), &post);
    evals += 2;
    if (!std::isfinite(post.log_evidence) || !std::isfinite(coarse_best))
      throw RunError("identification: the vehicle prior's evidence could not be evaluated at any hyperparameters");
    // The integration's correction (the Hessian's and the ranges' terms)
    // from the coarse problem, added to the whole problem's evidence.
    res->criterion_vehicle = post.log_evidence + Laplace(ne, z, coarse_best) - coarse_best;
    evals += 2 * kDims + 2 * kDims * (kDims - 1);
    const Hyper h = FromLogs(z);
    res->prior = ForcePrior::kVehicle;
    res->evidence_vehicle = post.log_evidence;
    res->vehicle_spectrum = h.car;
    res->noise_scale = 1 / std::sqrt(post.beta);
    res->dynamic_load_coefficient = h.amplitude / std::sqrt(post.beta);
    res->evidence_evaluations = evals;
    res->residual_norm = std::sqrt(std::max(0.0, ne.wy2 - 2 * ne.rhs.dot(post.f) + post.f.dot(ne.normal * post.f)));
    double dynamic2 = 0;
    for (const AxleBlock& b : ne.blocks) {
      const auto seg = post.f.segment(b.column, b.length);
      dynamic2 += (seg.array() - seg.mean()).square().sum();
    }
    res->solution_norm = std::sqrt(dynamic2);
    res->lambda = 0;
    return post.f;
  }
  double criterion(const IdentificationResult& r) const override { return r.criterion_vehicle; }
  void copy_evidence(const IdentificationResult& from, IdentificationResult* to) const override {
    to->evidence_vehicle = from.evidence_vehicle;
    to->criterion_vehicle = from.criterion_vehicle;
  }
};

}  // namespace

std::unique_ptr<Prior> MakeVehiclePrior() { return std::make_unique<VehiclePrior>(); }

}  // namespace identification
}  // namespace brvean
