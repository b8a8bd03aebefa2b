// The vehicle prior (ForcePrior::kVehicle, see force_identification.h): each
// axle's force f_i = m_i 1 + d_i, the mean m_i free (flat) and the dynamic
// parts jointly Gaussian, d ~ N(0, C / beta), beta the noise precision
// scale. Each vehicle a linear rigid body with bounce and pitch on a
// suspension, an unsprung mass and a tyre per axle, every axle on the same
// road a delay (spacing over speed) behind the first (rigid_vehicle.h; one
// axle: a quarter car), its shares of the body the axles' scales s_i, w the
// mean static weight:
//   cov(d_i(t), d_j(t')) = (rho w)^2 / g0 sigma_i sigma_j [kappa G_ij(t - t') + (1 - kappa) delta_ij G_ii(t - t')],
// G its tyre forces' covariances, g0 the mean of G_ii(0) / s_i^2 (rho the
// dynamic load coefficient), a fraction 1 - kappa of each axle's dynamic
// load its own (the two wheel tracks, friction, what the linear body does
// not hold), sigma_i the axle's dynamic scale (1 for a vehicle's first
// axle: real axles' dynamic loads are not in proportion to their static
// shares; the benchmark's three-axle truck 0.328 -> 0.281 with them). Measured on brvean's trucks: the rear axles' dynamic forces
// correlate 0.72-0.76 with the front axle's delayed by the spacing, 0.06-0.22
// without the delay; the three-axle truck's tandem axles only 0.30 at their
// delay and -0.61 at 0.175 s, the body's bounce and pitch (2-5 Hz) carrying
// half their dynamic power: what a body with pitch can hold and independent
// quarter cars on one road could not (bench_dynamic_loads, 12 road x speed
// cases on the 20 m beam: mean dynamic error 0.393 -> 0.331 for the
// three-axle truck, 0.202 -> 0.189 for the two-axle one; 0.328 and 0.166
// with the gradient search below). The car (body and
// hop frequencies, suspension damping, unsprung mass ratio), rho, kappa and
// the pitch ratio maximise the log evidence (a quasi-Newton search with the
// evidence's gradient, LogEvidenceGradient; the noise scale in closed
// form); the criterion integrates them out by Laplace's approximation over
// the hyperpriors below. The forces are the posterior mean.
//
// Evidence (the same constants as the smooth and spectral priors': the
// means flat with density 1 in N): with M the axles' indicator columns,
// S = M^T C^-1 M, Q = C^-1 - C^-1 M S^-1 M^T C^-1 (the precision of the
// forces with the means integrated out), G = N + Q, E = ||W y||^2 - b^T G^-1 b
// and n the number of axles,
//   log p = -beta E / 2 + (neq - n) log(beta) / 2 - neq log(2 pi) / 2
//           - log|G| / 2 - log|C| / 2 - log|S| / 2 + n log(2 pi) / 2,
// maximised by beta = (neq - n) / E. Cost per evaluation: a Cholesky of C
// and its inverse, and one of G (about 2 unknowns^3 flops); with the
// gradient a triangular solve and a symmetric product more (about 2
// unknowns^3) and C~ at the coordinates' central differences.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "brvean/errors.h"
#include "brvean/interrupt.h"
#include "brvean/thread_pool.h"
#include "bounded_bfgs.h"
#include "identification.h"
#include "rigid_vehicle.h"

namespace brvean {
namespace identification {
namespace {

// The hyperparameters searched and the ranges of their hyperpriors
// (log-uniform; the coherence uniform). ASSUMPTIONS, chosen to hold road
// vehicles: dynamic amplitude rho 1e-4 to 1 of the mean static weight (the
// spectral prior's line amplitudes span 1e-6 to 10), body bounce 0.5-6 Hz,
// axle hop 4-40 Hz (leaf-spring trucks 8-15 Hz, stiff tyres higher),
// suspension damping ratio 0.05-3 (dampers 0.1-0.4; dry friction acts as
// heavy damping at small amplitudes: with an upper bound of 1 the
// benchmark's leaf-spring trucks fitted up to it; with 3, 0.19-3.0, mean
// dynamic error 0.207 -> 0.202), unsprung mass 3-50% of the sprung,
// coherence 0-0.95 (1 would make two axles crossing the same road point the
// same force; 0.99 gained nothing measurable), pitch 0.4-2.5 x the bounce
// frequency (trucks 1-1.5; an upper bound of 4 instead: mean dynamic error
// 0.189 / 0.331 -> 0.191 / 0.331, the same); each axle after the first of
// its vehicle its dynamic scale, 0.3-3 x its static share's (kScaleRange).
// Searched in the logs of all but the coherence.
struct Range {
  double lo, hi;
  bool log;
  double width() const { return log ? std::log(hi / lo) : hi - lo; }
  double coordinate(double v) const { return log ? std::log(v) : v; }
  double value(double x) const { return log ? std::exp(x) : x; }
  double lo_coordinate() const { return coordinate(lo); }
  double hi_coordinate() const { return coordinate(hi); }
};
constexpr Range kRanges[7] = {{1e-4, 1.0, true}, {0.5, 6.0, true},  {4.0, 40.0, true}, {0.05, 3.0, true},
                              {0.03, 0.5, true}, {0.0, 0.95, false}, {0.4, 2.5, true}};
constexpr Range kScaleRange{0.3, 3.0, true};
const Range& RangeOf(int j) { return j < 7 ? kRanges[j] : kScaleRange; }
// Starting point: a leaf-spring truck (body 2 Hz, hop 12 Hz, damping 0.2,
// unsprung 12%), half its dynamic load the road's, pitch at the bounce
// frequency, every axle's dynamic load in proportion to its static share;
// the amplitude by a scan.
constexpr double kStart[7] = {0.05, 2.0, 12.0, 0.2, 0.12, 0.5, 1.0};

struct Hyper {
  double amplitude;
  QuarterCarSpectrum car;
  double coherence = 0.0;
  double pitch_ratio = 1.0;
  std::vector<double> axle_scales;  // per block (1 for each vehicle's first axle); empty: all 1
  double axle_scale(size_t block) const { return block < axle_scales.size() ? axle_scales[block] : 1.0; }
};

// The search coordinates of a problem: 0 the amplitude, 1-4 the car, 5 the
// coherence and 6 the pitch ratio (those two only when a vehicle has two
// axles or more), then each axle's dynamic scale, the blocks after the
// first of their vehicle in order.
struct Layout {
  int dims = 5;
  std::vector<int> scale_coordinate;  // per block: its coordinate, -1 for a vehicle's first axle
};
Layout LayoutOf(const NormalEquations& ne) {
  Layout l;
  l.scale_coordinate.assign(ne.blocks.size(), -1);
  int extra = 0;
  for (size_t b = 0; b < ne.blocks.size(); ++b)
    for (size_t first = 0; first < b; ++first)
      if (ne.blocks[first].vehicle == ne.blocks[b].vehicle) {
        l.scale_coordinate[b] = 7 + extra++;
        break;
      }
  l.dims = extra > 0 ? 7 + extra : 5;
  return l;
}

Hyper FromCoordinates(const Vector& z, const Layout& layout) {
  auto v = [&](int j, double absent) { return j < z.size() ? kRanges[j].value(z(j)) : absent; };
  Hyper h{v(0, 0.0), {v(1, 0.0), v(2, 0.0), v(3, 0.0), v(4, 0.0)}, v(5, 0.0), v(6, 1.0), {}};
  for (int c : layout.scale_coordinate) h.axle_scales.push_back(c >= 0 && c < z.size() ? kScaleRange.value(z(c)) : 1.0);
  return h;
}

bool Inside(const Vector& z) {
  for (int j = 0; j < z.size(); ++j)
    if (!(z(j) >= RangeOf(j).lo_coordinate() && z(j) <= RangeOf(j).hi_coordinate()))
      return false;
  return true;
}

// The search box of `dims` coordinates: each one's range in its coordinate.
void SearchBox(int dims, Vector* lo, Vector* hi) {
  lo->resize(dims), hi->resize(dims);
  for (int j = 0; j < dims; ++j) (*lo)(j) = RangeOf(j).lo_coordinate(), (*hi)(j) = RangeOf(j).hi_coordinate();
}

struct Posterior {
  Vector f;
  double beta = 1.0, log_evidence = -INFINITY, e = 0.0;
  Matrix c, dc;  // with the gradient: C~ and d log p / d C~
};

// C / (rho w)^2: per vehicle the rigid-body vehicle's covariances G
// (rigid_vehicle.h) over the mean of G_ii(0) / s_i^2, its axles' blocks
// sigma_i sigma_j [kappa G_ij + (1 - kappa) delta_ij G_ii] (the share 1 -
// kappa of each axle's dynamic load its own, sigma_i its dynamic scale; one
// axle: s_i^2 G(t - t') / G(0)). A jitter of 1e-9 x (sigma_i s_i)^2 on the
// diagonal (G is smooth: near-singular at fine steps). Empty if a vehicle's
// covariances cannot be formed.
Matrix PriorCorrelation(const NormalEquations& ne, const Hyper& h) {
  const int u = static_cast<int>(ne.rhs.size());
  Matrix c = Matrix::Zero(u, u);
  // Block (bi, bj) from covariances r at lags (k - l) dt, k - l from
  // -(bj.length - 1) to bi.length - 1.
  auto fill = [&](const AxleBlock& bi, const AxleBlock& bj, const std::vector<double>& r, double scale) {
    for (int l = 0; l < bj.length; ++l)
      for (int k = 0; k < bi.length; ++k) c(bi.column + k, bj.column + l) = scale * r[k - l + bj.length - 1];
  };
  std::vector<bool> done(ne.blocks.size(), false);
  for (size_t first = 0; first < ne.blocks.size(); ++first) {
    if (done[first]) continue;
    std::vector<int> members;
    std::vector<double> delays, shares;
    for (size_t b = first; b < ne.blocks.size(); ++b)
      if (ne.blocks[b].vehicle == ne.blocks[first].vehicle) {
        members.push_back(static_cast<int>(b));
        delays.push_back(ne.blocks[b].delay);
        shares.push_back(ne.blocks[b].scale);
        done[b] = true;
      }
    const int na = static_cast<int>(members.size());
    const RigidVehicleCovariance g(h.car, h.pitch_ratio, delays, shares, ne.dt);
    if (!g.valid()) return Matrix();
    double norm = 0;
    for (int a = 0; a < na; ++a) norm += g.at(a, a, 0.0, 0, 0)[0] / (shares[a] * shares[a]) / na;
    for (int ia = 0; ia < na; ++ia)
      for (int ja = 0; ja <= ia; ++ja) {
        if (ia != ja && h.coherence == 0) continue;
        const AxleBlock& bi = ne.blocks[members[ia]];
        const AxleBlock& bj = ne.blocks[members[ja]];
        const double scale = (ia == ja ? 1.0 : h.coherence) / norm * h.axle_scale(members[ia]) *
                             h.axle_scale(members[ja]);
        fill(bi, bj, g.at(ia, ja, bi.start - bj.start, -(bj.length - 1), bi.length - 1), scale);
        if (ia != ja) c.block(bj.column, bi.column, bj.length, bi.length) = c.block(bi.column, bj.column, bi.length, bj.length).transpose();
      }
  }
  for (size_t k = 0; k < ne.blocks.size(); ++k) {
    const AxleBlock& b = ne.blocks[k];
    c.diagonal().segment(b.column, b.length).array() += 1e-9 * std::pow(b.scale * h.axle_scale(k), 2);
  }
  return c;
}

// The log evidence at h (the noise scale maximised), and optionally the
// posterior mean; -inf where the car is infeasible or a factorisation fails.
// With `gradient` also C~ = C / (rho w)^2 and d log p / d C~ =
// (rho w)^2 Gamma / 2, Gamma = beta q q^T - Q + Q G^-1 Q, q = Q f: the
// derivative of the data-space marginal log N(y; 0, (A P A^T + I) / beta)
// in P = (rho w)^2 C~ is tr[(beta A^T B y y^T B A - A^T B A) dP] / 2,
// B = (A P A^T + I)^-1, where A^T B y = P^-1 f and A^T B A = P^-1 -
// P^-1 G^-1 P^-1 (Woodbury), and P^-1 -> Q as the means' prior widens. The
// noise scale, at its maximum, moves nothing to first order.
double LogEvidence(const NormalEquations& ne, const Hyper& h, Posterior* out, bool gradient = false) {
  PollInterrupt();  // one evaluation is a few dense factorizations: a stop asked from outside is seen here
  const int u = static_cast<int>(ne.rhs.size()), n = static_cast<int>(ne.blocks.size());
  const double var = std::pow(h.amplitude * ne.weight_mean, 2);
  const Matrix c = PriorCorrelation(ne, h);
  if (c.size() == 0) return -INFINITY;
  const Eigen::LLT<Matrix> lc(c);
  if (lc.info() != Eigen::Success) return -INFINITY;
  // C^-1 = L^-T L^-1 (a blocked triangular inverse and a symmetric product,
  // 2 u^3 / 3 flops; a solve against the identity took 2 u^3).
  const Matrix linv = LowerInverse(lc.matrixLLT());
  Matrix cinv = Matrix::Zero(u, u);
  cinv.selfadjointView<Eigen::Lower>().rankUpdate(linv.transpose(), 1.0 / var);
  cinv = cinv.selfadjointView<Eigen::Lower>();
  Matrix cm(u, n);  // C^-1 M
  for (int i = 0; i < n; ++i) cm.col(i) = cinv.middleCols(ne.blocks[i].column, ne.blocks[i].length).rowwise().sum();
  Matrix smat(n, n);  // M^T C^-1 M
  for (int i = 0; i < n; ++i) smat.row(i) = cm.middleRows(ne.blocks[i].column, ne.blocks[i].length).colwise().sum();
  const Eigen::LLT<Matrix> ls(smat);
  if (ls.info() != Eigen::Success) return -INFINITY;
  const Matrix q = cinv - cm * ls.solve(cm.transpose());
  const Eigen::LLT<Matrix> lg(ne.normal + q);
  if (lg.info() != Eigen::Success) return -INFINITY;
  Vector f = lg.solve(ne.rhs);
  const double e = ne.wy2 - ne.rhs.dot(f);
  const int free = ne.equations - n;
  if (!(e > 0) || free <= 0) return -INFINITY;
  const double beta = free / e;
  auto log_det = [](const Eigen::LLT<Matrix>& l) { return 2 * l.matrixLLT().diagonal().array().log().sum(); };
  const double log_det_c = log_det(lc) + u * std::log(var);
  const double log_p = -0.5 * free + 0.5 * free * std::log(beta) - 0.5 * ne.equations * std::log(2 * M_PI) -
                       0.5 * log_det(lg) - 0.5 * log_det_c - 0.5 * log_det(ls) + 0.5 * n * std::log(2 * M_PI);
  if (out) *out = {std::move(f), beta, log_p, e, Matrix(), Matrix()};
  if (out && gradient) {
    const Matrix z = lg.matrixL().solve(q);  // L_G^-1 Q
    Matrix dc = Matrix::Zero(u, u);
    dc.selfadjointView<Eigen::Lower>().rankUpdate(z.transpose(), 0.5 * var);  // Q G^-1 Q
    dc = dc.selfadjointView<Eigen::Lower>();
    const Vector qf = q * out->f;
    dc += 0.5 * var * (beta * qf * qf.transpose() - q);
    out->dc = std::move(dc);
    out->c = c;
  }
  return log_p;
}

// The log evidence at the search coordinates z and its gradient there:
// d log p / d z_j = sum(d log p / d C~ .* d C~ / d z_j) (LogEvidence), the
// amplitude's log contributing 2 C~ (P = (rho w)^2 C~) and axle b's scale's
// log the rows and columns of C~ in its block (C~ = D C0 D, D the scales),
// the others by central differences of C~ (step kGradientStep in z:
// truncation ~1e-8 of the derivative; one-sided where the car on one side
// is infeasible, 0 where on both). -inf where LogEvidence is.
constexpr double kGradientStep = 1e-4;
double LogEvidenceGradient(const NormalEquations& ne, const Vector& z, Vector* grad) {
  const Layout layout = LayoutOf(ne);
  Posterior post;
  const double log_p = LogEvidence(ne, FromCoordinates(z, layout), &post, true);
  grad->setZero(z.size());
  if (!std::isfinite(log_p)) return log_p;
  (*grad)(0) = 2 * post.dc.cwiseProduct(post.c).sum();
  for (size_t b = 0; b < ne.blocks.size(); ++b) {
    const int j = layout.scale_coordinate[b];
    if (j < 0 || j >= z.size()) continue;
    const AxleBlock& bl = ne.blocks[b];
    (*grad)(j) = 2 * post.dc.middleRows(bl.column, bl.length).cwiseProduct(post.c.middleRows(bl.column, bl.length)).sum();
  }
  auto correlation = [&](const Vector& x, Matrix* c) {
    *c = PriorCorrelation(ne, FromCoordinates(x, layout));
    return c->size() > 0;
  };
  for (int j = 1; j < std::min<int>(static_cast<int>(z.size()), 7); ++j) {
    Vector zp = z, zm = z;
    zp(j) += kGradientStep;
    zm(j) -= kGradientStep;
    Matrix cp, cm;
    const bool up = correlation(zp, &cp), down = correlation(zm, &cm);
    if (up || down)
      (*grad)(j) = post.dc.cwiseProduct((up ? cp : post.c) - (down ? cm : post.c)).sum() /
                   ((up + down) * kGradientStep);
  }
  return log_p;
}

// Laplace's approximation of the log evidence integrated over the
// hyperpriors (LogBoxLaplace, bounded_bfgs.h), H the negative Hessian in the
// search coordinates by differences of the gradient (step 0.05, central;
// one-sided from z where a step leaves the box or the evidence is -inf
// there; symmetrised; on the hardware threads). The hyperparameters at a
// bound of their range (the search's maximum on the box's face, as on loads
// that are not a vehicle's: body, damping, unsprung mass and coherence at
// their upper bounds on the sinusoidal benchmark) are integrated over the
// half-line into the box; before, any coordinate within a step of a bound
// gave the point estimate log p* - sum log width_j, as though each
// coordinate held a whole unit of its log range: 9-12 nats too high on that
// benchmark at 5 and 10% noise, where it made the evidence pick this prior
// for the line spectrum's loads. Eigenvalues of H are floored at 2 pi / G^2, G the
// geometric mean of the widths (a flat direction contributes at most a
// whole width: hyperparameters the records do not determine cost nothing,
// and gain nothing).
// `beside` runs as the first of the same jobs (the whole problem's
// posterior, 0.3 s on the 7-channel record against the gradients' 0.19).
double Laplace(const NormalEquations& ne, const Vector& z, double best, const std::function<void()>& beside) {
  constexpr double h = 0.05;
  const int d = static_cast<int>(z.size());
  std::vector<Vector> grads(2 * d + 1);
  std::vector<char> ok(grads.size(), 0);
  ParallelFor(grads.size() + 1, HardwareThreads(), [&](size_t job) {
    if (job == 0) return beside();
    const size_t k = job - 1;
    Vector p = z;
    if (k < 2 * static_cast<size_t>(d)) p(k / 2) += k % 2 ? -h : h;
    ok[k] = Inside(p) && std::isfinite(LogEvidenceGradient(ne, p, &grads[k])) && grads[k].allFinite();
  });
  const Vector& g0 = grads[2 * d];
  Vector lo, hi;
  SearchBox(d, &lo, &hi);
  double log_width = 0;
  for (int j = 0; j < d; ++j) log_width += std::log(RangeOf(j).width());
  if (!ok[2 * d]) return best - log_width;  // no gradient at the maximum: the point estimate
  Matrix hess(d, d);
  for (int j = 0; j < d; ++j) {
    const bool up = ok[2 * j], down = ok[2 * j + 1];
    if (!up && !down) return best - log_width;
    hess.col(j) = -((up ? grads[2 * j] : g0) - (down ? grads[2 * j + 1] : g0)) / ((up + down) * h);
  }
  hess = (0.5 * (hess + hess.transpose())).eval();
  return LogBoxLaplace(best, z, g0, hess, lo, hi, 2 * M_PI / std::exp(2 * log_width / d));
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
    AxleBlock cb = b;
    cb.column = cols;
    cb.length = nodes;
    c.blocks.push_back(cb);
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
// at 15 m/s; mean dynamic error of the two- / three-axle truck, measured
// before the coherence was added): k = 2
// 0.239 / 0.491 at 0.6 / 1.2 s per identification, k = 4 0.245 / 0.519 at
// 0.16 / 0.33 s; Ma Tau Wai Test 3 (1400 unknowns) 67 s at k = 2, 3.5 s at
// k = 4.
int Coarsening(int unknowns, double dt) {
  const int by_rate = std::clamp(static_cast<int>(std::floor(1.0 / (50.0 * dt) + 1e-9)), 1, 4);
  int k = 1;
  while (k < by_rate && unknowns > 400 * k) k *= 2;
  return std::min(k, by_rate);
}
// ASSUMPTIONS: the search is converged when a step's predicted and actual
// gains are both below kNats (the priors auto compares differ by nats to
// hundreds); a step moves no coordinate by more than kMaxStep (a factor e
// in the logs: the evidence is -inf beyond feasible cars); at most
// kMaxEvaluations of the evidence and its gradient.
constexpr double kNats = 0.002, kMaxStep = 1.0;
constexpr int kMaxEvaluations = 150;

// Hyper with each vehicle's first axle's scale 1 (the layout's).
Hyper MakeHyper(const NormalEquations& ne, double amplitude, const QuarterCarSpectrum& car, double coherence,
                double pitch_ratio, const std::vector<double>& axle_scales) {
  const Layout layout = LayoutOf(ne);
  Hyper h{amplitude, car, coherence, pitch_ratio, {}};
  for (size_t b = 0; b < ne.blocks.size(); ++b)
    h.axle_scales.push_back(layout.scale_coordinate[b] >= 0 && b < axle_scales.size() ? axle_scales[b] : 1.0);
  return h;
}

}  // namespace

double VehicleLogEvidence(const NormalEquations& ne, double amplitude, const QuarterCarSpectrum& car,
                          double coherence, double pitch_ratio, const std::vector<double>& axle_scales, Vector* mean,
                          double* beta) {
  Posterior post;
  const double v = LogEvidence(ne, MakeHyper(ne, amplitude, car, coherence, pitch_ratio, axle_scales),
                               mean || beta ? &post : nullptr);
  if (mean) *mean = post.f;
  if (beta) *beta = post.beta;
  return v;
}

double VehicleLogEvidenceGradient(const NormalEquations& ne, double amplitude, const QuarterCarSpectrum& car,
                                  double coherence, double pitch_ratio, const std::vector<double>& axle_scales,
                                  Vector* grad) {
  const Layout layout = LayoutOf(ne);
  const Hyper h = MakeHyper(ne, amplitude, car, coherence, pitch_ratio, axle_scales);
  const double v[7] = {amplitude, car.body_hz, car.hop_hz, car.damping, car.mass_ratio, coherence, pitch_ratio};
  Vector z(layout.dims);
  for (int j = 0; j < std::min(layout.dims, 7); ++j) z(j) = kRanges[j].coordinate(v[j]);
  for (size_t b = 0; b < ne.blocks.size(); ++b)
    if (layout.scale_coordinate[b] >= 0) z(layout.scale_coordinate[b]) = kScaleRange.coordinate(h.axle_scales[b]);
  return LogEvidenceGradient(ne, z, grad);
}

namespace {

class VehiclePrior : public Prior {
 public:
  ForcePrior kind() const override { return ForcePrior::kVehicle; }
  Vector solve(const NormalEquations& fine, IdentificationResult* res) const override {
    int evals = 0;
    const NormalEquations ne = Coarsen(fine, Coarsening(static_cast<int>(fine.rhs.size()), fine.dt));
    // The coherence, pitch and axle scales only where a vehicle has two axles
    // or more.
    const Layout layout = LayoutOf(ne);
    const int dims = layout.dims;
    Vector z = Vector::Zero(dims);  // the scales' logs 0
    for (int j = 0; j < std::min(dims, 7); ++j) z(j) = kRanges[j].coordinate(kStart[j]);
    // The amplitude first, the rest held: a scan every half decade.
    double best = -INFINITY, best_amp = z(0);
    for (double la = kRanges[0].lo_coordinate(); la <= kRanges[0].hi_coordinate() + 1e-9; la += 0.5 * std::log(10.0)) {
      z(0) = la;
      const double v = LogEvidence(ne, FromCoordinates(z, layout), nullptr);
      ++evals;
      if (v > best) best = v, best_amp = la;
    }
    z(0) = best_amp;
    // Then the body frequency and damping on a 3 x 3 grid, the search
    // starting from the best. ASSUMPTION (measured): the evidence has
    // several maxima, resonant and overdamped bodies; from the leaf-spring
    // start alone the search ended 24 nats lower on the Ma Tau Wai record
    // (body 4.0 Hz, damping 0.44, log evidence -10203.2 against
    // -10179.4 from the grid's start: body 1.7 Hz, damping 1.7).
    {
      Vector start = z;
      for (double body : {1.0, 2.0, 4.0})
        for (double damping : {0.2, 0.6, 2.0}) {
          Vector x = z;
          x(1) = std::log(body), x(3) = std::log(damping);
          const double v = LogEvidence(ne, FromCoordinates(x, layout), nullptr);
          ++evals;
          if (v > best) best = v, start = x;
        }
      z = start;
    }
    // Then everything: -log p by a quasi-Newton method within the ranges,
    // with its gradient.
    Vector lo, hi;
    SearchBox(dims, &lo, &hi);
    auto objective = [&](const Vector& x, Vector* g) {
      const double v = LogEvidenceGradient(ne, x, g);
      *g = -*g;
      return std::isfinite(v) ? -v : INFINITY;
    };
    double coarse_best = 0;
    z = BoundedBfgs(objective, z, lo, hi, kMaxStep, kNats, kMaxEvaluations, &evals, &coarse_best);
    coarse_best = -coarse_best;
    // The whole problem's posterior at the hyperparameters found, beside the
    // integration's correction (the Hessian's and the widths' terms) from
    // the coarse problem, which is added to its evidence.
    Posterior post;
    const double laplace = Laplace(ne, z, coarse_best, [&] { LogEvidence(fine, FromCoordinates(z, layout), &post); });
    ++evals;
    if (!std::isfinite(post.log_evidence) || !std::isfinite(coarse_best))
      throw RunError("identification: the vehicle prior's evidence could not be evaluated at any hyperparameters");
    res->criterion_vehicle = post.log_evidence + laplace - coarse_best;
    evals += 2 * dims + 1;
    const Hyper h = FromCoordinates(z, layout);
    res->prior = ForcePrior::kVehicle;
    res->evidence_vehicle = post.log_evidence;
    res->vehicle_spectrum = h.car;
    res->road_coherence = h.coherence;
    res->vehicle_pitch_ratio = h.pitch_ratio;
    res->vehicle_axle_scales = h.axle_scales;
    res->noise_scale = 1 / std::sqrt(post.beta);
    res->dynamic_load_coefficient = h.amplitude / std::sqrt(post.beta);
    res->evidence_evaluations = evals;
    res->residual_norm =
        std::sqrt(std::max(0.0, fine.wy2 - 2 * fine.rhs.dot(post.f) + post.f.dot(fine.normal * post.f)));
    double dynamic2 = 0;
    for (const AxleBlock& b : fine.blocks) {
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
