// The vehicle prior of identification (ForcePrior::kVehicle,
// inverse/src/vehicle_prior.cpp): its quarter-car autocorrelation against
// the frequency-domain integral of the car's transfer function, and its log
// evidence (computed in the unknowns' space, with the means integrated out
// in closed form) against the marginal likelihood of the records computed
// directly in the records' space. Also the normal equations every prior
// works from, from the moving-force operator's state-space form, against
// the dense product.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/impulse_response.h"
#include "bounded_bfgs.h"
#include "identification.h"
#include "rigid_vehicle.h"

namespace brvean {
namespace {

// The tyre deflection z_u - z_r of the quarter car of QuarterCarSpectrum
// (body mass 1, axle mass mu) for a road of vertical velocity w = e^{i w t}:
// from the equations of motion in the frequency domain, not the state-space
// form the library uses. The road's displacement follows z_r' = -a_r z_r +
// w (its corner a_r = 2 pi kRoadCornerHz, rigid_vehicle.h: 0.05 Hz), so
// z_r = w / (i omega + a_r) (a white velocity without it: the corner moves
// the autocorrelation by up to 2.9e-4 for these cars):
//   (-omega^2 + i omega c + k_s) z_s - (i omega c + k_s) z_u = 0
//   -(i omega c + k_s) z_s + (-mu omega^2 + i omega c + k_s + k_t) z_u = k_t z_r
std::complex<double> TyreDeflection(const QuarterCarSpectrum& q, double omega) {
  using C = std::complex<double>;
  const double ks = std::pow(2 * M_PI * q.body_hz, 2), mu = q.mass_ratio;
  const double kt = mu * std::pow(2 * M_PI * q.hop_hz, 2) - ks, c = 2 * q.damping * std::sqrt(ks);
  const C iw(0, omega), zr = 1.0 / (iw + 2 * M_PI * identification::kRoadCornerHz);
  const C a11 = -omega * omega + iw * c + ks, a12 = -(iw * c + ks);
  const C a22 = -mu * omega * omega + iw * c + ks + kt;
  const C zu = kt * zr * a11 / (a11 * a22 - a12 * a12);
  return zu - zr;
}

// The autocovariance of a stationary response to unit white noise is
// C(tau) = (1 / pi) int_0^inf |H(omega)|^2 cos(omega tau) d omega. At high
// frequency the tyre cannot follow the road and |H|^2 -> 1 / omega^2, whose
// tail converges slowly; it is taken out with g = 1 / (omega^2 + a^2)
// (a = 2 pi x 50 Hz), whose transform is exp(-a tau) / (2 a) exactly:
// C = (1 / pi) int (|H|^2 - g) cos + exp(-a tau) / (2 a), the remainder
// falling as omega^-4 and integrated by the trapezoidal rule on 0 .. 2 pi x
// 800 Hz in steps of 0.02 rad/s (resolves cos(omega tau) to tau = 0.5 s and
// the peaks, 2 zeta omega >= 3.5 rad/s wide). Its truncation falls as
// Omega^-3 (measured: 1.7e-4 of C(0) at 200 Hz, 3.4e-6 at 800 Hz): the
// tolerance 2e-5. Three cars: a leaf-spring truck, a soft car, a stiff
// lightly damped one.
TEST(VehiclePrior, QuarterCarAutocorrelationMatchesTheSpectrumIntegral) {
  const QuarterCarSpectrum cars[] = {{2.0, 12.0, 0.2, 0.12}, {1.1, 9.0, 0.35, 0.15}, {3.5, 25.0, 0.08, 0.05}};
  const double dt = 0.005, a = 2 * M_PI * 50;
  const int lags = 101;
  for (const QuarterCarSpectrum& q : cars) {
    const std::vector<double> r = QuarterCarForceAutocorrelation(q, dt, lags);
    ASSERT_EQ(static_cast<int>(r.size()), lags);
    const double top = 2 * M_PI * 800, step = 0.02;
    const int n = static_cast<int>(top / step);
    std::vector<double> cov(lags);
    for (int l = 0; l < lags; ++l) cov[l] = std::exp(-a * l * dt) / (2 * a);
    for (int k = 0; k <= n; ++k) {
      const double w = k * step, weight = (k == 0 || k == n) ? 0.5 : 1.0;
      const double h2 = k == 0 ? 0.0 : std::norm(TyreDeflection(q, w));  // the tyre deflection vanishes at DC
      const double rem = h2 - 1 / (w * w + a * a);
      for (int l = 0; l < lags; ++l) cov[l] += weight * step * rem * std::cos(w * l * dt) / M_PI;
    }
    double worst = 0;
    for (int l = 0; l < lags; ++l) worst = std::max(worst, std::abs(r[l] - cov[l] / cov[0]));
    std::printf("quarter car %.1f / %.1f Hz, damping %.2f: autocorrelation within %.2e of the spectrum integral; "
                "r(5 ms) %.4f, r(50 ms) %.4f, r(0.5 s) %.4f\n",
                q.body_hz, q.hop_hz, q.damping, worst, r[1], r[10], r[100]);
    EXPECT_LT(worst, 2e-5);
  }
  // Infeasible cars: no tyre stiffness left (hop below what the suspension
  // alone gives the axle), no damping.
  EXPECT_TRUE(QuarterCarForceAutocorrelation({3.0, 5.0, 0.2, 0.12}, dt, 10).empty());
  EXPECT_TRUE(QuarterCarForceAutocorrelation({2.0, 12.0, 0.0, 0.12}, dt, 10).empty());
}

// The evidence tests' problem: 150 equations y = A f + e, A random
// (entries N(0, 1e-6)), e ~ N(0, 0.25), forces of two axles (40 and 30
// samples at 20 ms) with means 5 and 12 kN, a sinusoid of 400 N and white
// noise of `force_noise` N; the normal equations with W = I, the mean
// weight 8 kN, no blocks yet.
constexpr int kEquations = 150, kFirstAxle = 40, kSecondAxle = 30;
struct RandomProblem {
  Matrix a;
  Vector y;
  identification::NormalEquations ne;
  RandomProblem(unsigned seed, double force_noise) {
    const int u = kFirstAxle + kSecondAxle;
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> normal;
    a.resize(kEquations, u);
    for (int i = 0; i < kEquations; ++i)
      for (int j = 0; j < u; ++j) a(i, j) = normal(gen) * 1e-3;
    Vector f(u);
    for (int j = 0; j < u; ++j)
      f(j) = (j < kFirstAxle ? 5e3 : 12e3) + 400 * std::sin(0.3 * j) + (force_noise > 0 ? force_noise * normal(gen) : 0.0);
    y = a * f;
    for (int i = 0; i < kEquations; ++i) y(i) += 0.5 * normal(gen);
    ne.normal = a.transpose() * a;
    ne.rhs = a.transpose() * y;
    ne.wy2 = y.squaredNorm();
    ne.equations = kEquations;
    ne.dt = 0.02;
    ne.weight_mean = 8e3;
  }
};

// The evidence. A small problem: two axles, 40 and 30 samples at 20 ms,
// the second starting 5 steps after the first; 150 equations y = A f + e
// with a random A (W = I), forces with means 5 and 12 kN. Directly in the
// records' space: with the dynamic parts N(0, C / beta), C built here
// sample by sample plus the library's 1e-9 jitter, y ~ N(B m, S), B = A M
// the records of unit means, S = (A C A^T + I) / beta; the means m flat
// with density 1 integrate out exactly (restricted likelihood): with m^ the
// generalised least-squares means and r = y - B m^,
//   log p = -r^T S^-1 r / 2 - log|S| / 2 - (neq - n) log(2 pi) / 2 - log|B^T S^-1 B| / 2.
// The library computes it in the unknowns' space instead (vehicle_prior.cpp):
// the two must agree to 1e-9 of |log p| (the round-off of two Cholesky
// routes through 150 x 150 systems), at the library's beta (its maximiser;
// also checked: the data-space value is smaller at 0.9 beta and 1.1 beta).
// Three priors:
//   - the axles on two vehicles: each its quarter car's (rho w)^2 s_i^2
//     R(t - t'), from the public autocorrelation, no cross terms;
//   - one vehicle, the second axle 0.3067 s behind the first, its axles
//     independent (kappa = 0) and sharing 60% of their road (kappa = 0.6,
//     pitch at 1.3 x the bounce): (rho w)^2 / g0 [kappa G_ij(t - t') +
//     (1 - kappa) delta_ij G_ii(t - t')], G the rigid-body vehicle's
//     covariances (rigid_vehicle.h, tested against the spectrum integral
//     there) taken one sample pair at a time, g0 the mean of G_ii(0) / s_i^2;
//   - the same with the second axle's dynamic scale sigma = 1.3 (its
//     rows and columns of C times sigma, the first axle's 1).
TEST(VehiclePrior, LogEvidenceEqualsTheDataSpaceMarginalLikelihood) {
  using identification::AxleBlock;
  const int m = kEquations, l0 = kFirstAxle, l1 = kSecondAxle, u = l0 + l1, late = 5;
  const double dt = 0.02, weight_mean = 8e3, amplitude = 0.07, delay = (15 + 1.0 / 3) * dt;
  const QuarterCarSpectrum car{2.2, 11.0, 0.25, 0.14};
  const RandomProblem problem(7, 0.0);
  const Matrix& a = problem.a;
  const Vector& y = problem.y;
  identification::NormalEquations ne = problem.ne;
  const double scale[2] = {0.6, 1.4}, start[2] = {0.0, late * dt};
  const std::vector<double> r = QuarterCarForceAutocorrelation(car, dt, u + late);
  struct Prior {
    bool one_vehicle;
    double kappa, pitch, sigma;
  };
  for (const Prior& pr :
       {Prior{false, 0.0, 1.0, 1.0}, Prior{true, 0.0, 1.0, 1.0}, Prior{true, 0.6, 1.3, 1.0}, Prior{true, 0.6, 1.3, 1.3}}) {
    ne.blocks = {AxleBlock{0, l0, scale[0], 0, start[0], 0.0},
                 AxleBlock{l0, l1, scale[1], pr.one_vehicle ? 0 : 1, start[1], pr.one_vehicle ? delay : 0.0}};
    const identification::RigidVehicleCovariance g(car, pr.pitch, {0.0, delay}, {scale[0], scale[1]}, dt);
    ASSERT_TRUE(g.valid());
    const double g0 = (g.at(0, 0, 0, 0, 0)[0] / (scale[0] * scale[0]) + g.at(1, 1, 0, 0, 0)[0] / (scale[1] * scale[1])) / 2;
    double beta = 0;
    Vector mean;
    const double log_p =
        identification::VehicleLogEvidence(ne, amplitude, car, pr.kappa, pr.pitch, {1.0, pr.sigma}, &mean, &beta);
    ASSERT_TRUE(std::isfinite(log_p));
    auto direct = [&](double b) {
      Matrix c(u, u);
      for (int i = 0; i < u; ++i)
        for (int j = 0; j < u; ++j) {
          const int ai = i < l0 ? 0 : 1, aj = j < l0 ? 0 : 1, ki = i - (ai ? l0 : 0), kj = j - (aj ? l0 : 0);
          double cov = 0;
          if (!pr.one_vehicle) {
            cov = ai == aj ? scale[ai] * scale[ai] * r[std::abs(ki - kj)] : 0.0;
          } else if (ai == aj || pr.kappa > 0) {
            const double lag = start[ai] - start[aj] + (ki - kj) * dt;
            cov = (ai == aj ? 1.0 : pr.kappa) * g.at(ai, aj, lag, 0, 0)[0] / g0;
          }
          const double si = ai == 1 ? pr.sigma : 1.0, sj = aj == 1 ? pr.sigma : 1.0;
          c(i, j) = std::pow(amplitude * weight_mean, 2) * si * sj * (cov + (i == j ? 1e-9 * scale[ai] * scale[ai] : 0.0));
        }
      const Matrix s0 = (a * c * a.transpose() + Matrix::Identity(m, m)) / b;
      Matrix bm = Matrix::Zero(m, 2);  // A M: the records of unit means
      bm.col(0) = a.leftCols(l0).rowwise().sum();
      bm.col(1) = a.rightCols(l1).rowwise().sum();
      const Eigen::LLT<Matrix> llt(s0);
      const Matrix sb = llt.solve(bm);
      const Eigen::LLT<Matrix> lm(bm.transpose() * sb);
      const Vector mhat = lm.solve(sb.transpose() * y);
      const Vector res = y - bm * mhat;
      auto log_det = [](const Eigen::LLT<Matrix>& l) { return 2 * l.matrixLLT().diagonal().array().log().sum(); };
      return -0.5 * res.dot(llt.solve(res)) - 0.5 * log_det(llt) - 0.5 * (m - 2) * std::log(2 * M_PI) -
             0.5 * log_det(lm);
    };
    const double d = direct(beta);
    std::printf("%s, coherence %.1f, pitch x%.1f, second axle's scale %.1f: vehicle prior log evidence %.10f, "
                "data-space %.10f (beta %.4f); at 0.9 / 1.1 beta %.4f / %.4f\n",
                pr.one_vehicle ? "one vehicle" : "two vehicles", pr.kappa, pr.pitch, pr.sigma, log_p, d, beta,
                direct(0.9 * beta), direct(1.1 * beta));
    EXPECT_NEAR(log_p, d, 1e-9 * std::abs(d)) << pr.kappa;
    EXPECT_LT(direct(0.9 * beta), d) << pr.kappa;
    EXPECT_LT(direct(1.1 * beta), d) << pr.kappa;
    // The posterior mean solves (N + Q) f = b with Q 1_i = 0 (the means are
    // not penalised, the data alone fix them): 1_i^T A^T (y - A f) = 0.
    const Vector res = a.transpose() * (y - a * mean);
    EXPECT_LT(std::abs(res.head(l0).sum()), 1e-8 * (a.transpose() * y).head(l0).cwiseAbs().sum()) << pr.kappa;
    EXPECT_LT(std::abs(res.tail(l1).sum()), 1e-8 * (a.transpose() * y).tail(l1).cwiseAbs().sum()) << pr.kappa;
  }
}

// The gradient of the vehicle prior's log evidence in its search
// coordinates (the logs of the amplitude, the car's four parameters, the
// pitch ratio and the second axle's scale; the coherence itself), computed
// by the library from the
// derivative of the Gaussian marginal likelihood in the prior covariance,
// against central differences of the evidence itself
// (VehicleLogEvidence, step h = 1e-3 in each coordinate: error h^2 / 6 x
// the third derivative, measured within 5e-6 of the largest component; the
// tolerance 1e-4 of it, plus 1e-6 nats; with the sign of Gamma's beta q q^T
// term flipped the test fails). RandomProblem with white force noise of
// 150 N: one two-axle vehicle sharing 60% of its road (pitch 1.3 x the
// bounce, the second axle's dynamic scale 1.25), and two single-axle
// vehicles (no coherence, pitch or scale searched).
TEST(VehiclePrior, EvidenceGradientEqualsItsFiniteDifferences) {
  using identification::AxleBlock;
  const int l0 = kFirstAxle, l1 = kSecondAxle;
  const double dt = 0.02;
  identification::NormalEquations ne = RandomProblem(11, 150.0).ne;
  for (const bool coupled : {true, false}) {
    ne.blocks = {AxleBlock{0, l0, 0.6, 0, 0.0, 0.0},
                 AxleBlock{l0, l1, 1.4, coupled ? 0 : 1, 5 * dt, coupled ? (15 + 1.0 / 3) * dt : 0.0}};
    // The coordinates' values: amplitude, body, hop, damping, mass ratio,
    // coherence, pitch, the second axle's scale (logs but for the
    // coherence).
    const double v[8] = {0.04, 2.2, 11.0, 0.35, 0.14, 0.6, 1.3, 1.25};
    const int dims = coupled ? 8 : 5;
    auto evidence = [&](const double* x) {
      return identification::VehicleLogEvidence(ne, x[0], {x[1], x[2], x[3], x[4]}, coupled ? x[5] : 0.0,
                                                coupled ? x[6] : 1.0, {1.0, coupled ? x[7] : 1.0}, nullptr, nullptr);
    };
    Vector grad;
    const double log_p = identification::VehicleLogEvidenceGradient(ne, v[0], {v[1], v[2], v[3], v[4]}, v[5], v[6],
                                                                    {1.0, v[7]}, &grad);
    ASSERT_EQ(grad.size(), dims);
    EXPECT_NEAR(log_p, evidence(v), 1e-9 * std::abs(log_p));
    Vector fd(dims);
    constexpr double h = 1e-3;
    for (int j = 0; j < dims; ++j) {
      double up[8], down[8];
      std::copy(v, v + 8, up);
      std::copy(v, v + 8, down);
      if (j == 5) {
        up[j] += h, down[j] -= h;
      } else {
        up[j] *= std::exp(h), down[j] *= std::exp(-h);
      }
      fd(j) = (evidence(up) - evidence(down)) / (2 * h);
    }
    const double tol = 1e-4 * fd.cwiseAbs().maxCoeff() + 1e-6;
    for (int j = 0; j < dims; ++j) {
      std::printf("%s: d log p / d z_%d = %.8f, central differences %.8f\n", coupled ? "one vehicle" : "two vehicles",
                  j, grad(j), fd(j));
      EXPECT_NEAR(grad(j), fd(j), tol) << j;
    }
  }
}

// The vehicle prior's search (BoundedBfgs) on problems with known minima
// over a box: a quadratic 1/2 (x - c)^T A (x - c), A = [4 1 0; 1 3 1;
// 0 1 2], c = (0.5, 2, -0.3) on [0, 1]^3: by the KKT conditions x2 = 1 (its
// gradient there -2.25 < 0, pushing out), x1 = 0.5 + (2 - x2) / 4 = 0.75,
// x3 = -0.3 + (2 - x2) / 2 = 0.2 (both inside). The Rosenbrock function
// (1 - x)^2 + 100 (y - x^2)^2 from (-1.2, 1): on [-2, 2]^2 its minimum
// (1, 1); with x <= 0.5, at x = 0.5 (df/dx = -2 (1 - x) = -1 < 0 there)
// and y = x^2 = 0.25. And a function undefined beyond a point inside the
// box (below).
TEST(VehiclePriorSearch, BoundedBfgsFindsTheMinimaOverABox) {
  struct Case {
    const char* name;
    Vector x0, lo, hi, expected;
    std::function<double(const Vector&, Vector*)> fg;
  };
  Matrix qa(3, 3);
  qa << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Vector qc = (Vector(3) << 0.5, 2.0, -0.3).finished();
  auto quadratic = [&](const Vector& x, Vector* g) {
    *g = qa * (x - qc);
    return 0.5 * (x - qc).dot(*g);
  };
  auto rosenbrock = [](const Vector& x, Vector* g) {
    g->resize(2);
    (*g)(0) = -2 * (1 - x(0)) - 400 * x(0) * (x(1) - x(0) * x(0));
    (*g)(1) = 200 * (x(1) - x(0) * x(0));
    return std::pow(1 - x(0), 2) + 100 * std::pow(x(1) - x(0) * x(0), 2);
  };
  auto v = [](std::initializer_list<double> l) { return Vector(Eigen::Map<const Vector>(l.begin(), l.size())); };
  const Case cases[] = {
      {"quadratic", v({0, 0, 1}), v({0, 0, 0}), v({1, 1, 1}), v({0.75, 1, 0.2}), quadratic},
      {"Rosenbrock", v({-1.2, 1}), v({-2, -2}), v({2, 2}), v({1, 1}), rosenbrock},
      {"Rosenbrock, x <= 0.5", v({-1.2, 1}), v({-2, -2}), v({0.5, 2}), v({0.5, 0.25}), rosenbrock},
  };
  for (const Case& c : cases) {
    int evals = 0;
    double f_min = 0;
    const Vector x = identification::BoundedBfgs(c.fg, c.x0, c.lo, c.hi, 1.0, 1e-14, 500, &evals, &f_min);
    Vector g;
    EXPECT_EQ(f_min, c.fg(x, &g)) << c.name;
    std::printf("%s: minimum at (%s), %d evaluations\n", c.name,
                [&] { std::string s; for (int i = 0; i < x.size(); ++i) s += (i ? ", " : "") + std::to_string(x(i)); return s; }().c_str(),
                evals);
    EXPECT_LT((x - c.expected).cwiseAbs().maxCoeff(), 1e-5) << c.name;
    EXPECT_LT(evals, 200) << c.name;
  }
  // Where f is undefined (+inf, as the evidence beyond feasible cars): (x -
  // 1)^2 on x < 0.7 only, over [0, 2] from 0. The infimum is at the edge
  // 0.7, approached from below: the search must stop there (every longer
  // step fails; then the gradient step fails too) with a finite value.
  auto edge = [](const Vector& x, Vector* g) {
    *g = Vector::Constant(1, 2 * (x(0) - 1));
    return x(0) < 0.7 ? std::pow(x(0) - 1, 2) : INFINITY;
  };
  int evals = 0;
  double f_min = 0;
  const Vector x = identification::BoundedBfgs(edge, Vector::Zero(1), Vector::Zero(1), Vector::Constant(1, 2.0), 1.0,
                                               1e-14, 500, &evals, &f_min);
  std::printf("edge of the defined region: stopped at %.9f (f %.9f), %d evaluations\n", x(0), f_min, evals);
  EXPECT_LT(x(0), 0.7);
  EXPECT_GT(x(0), 0.7 - 1e-4);
  EXPECT_EQ(f_min, std::pow(x(0) - 1, 2));
  EXPECT_LT(evals, 500);
}

// Laplace's approximation over a box with the maximum on its faces
// (identification::LogBoxLaplace, the vehicle prior's criterion where a
// hyperparameter ends at a bound of its range). l(x) = g^T d - d^T H d / 2,
// d = x - x*, over a box far wider than the peak; the reference is the
// integral by quadrature written here: a 121-point trapezoid rule per free
// coordinate over x* +- 9 sigma (spectrally accurate for a Gaussian's tails),
// 20-point Gauss-Legendre panels of 0.5 into the box along a bound
// coordinate (the integrand's cut at the face) out to 9 sigma, normalised by
// the box's volume.
//  - every coordinate inside: the Gaussian integral, asserted to 1e-6 nats;
//  - one coordinate at its upper bound with an outward slope, H coupled: exact
//    for a quadratic (the Schur complement, then the half-line integral), to
//    1e-6 nats; the same with a zero slope (half the Gaussian) and with a
//    steep one (the integral ~1/a);
//  - two coordinates at bounds, coupled: their couplings are dropped, so
//    approximate; asserted within 0.1 nats (measured 0.086), where the
//    former point estimate (l* - sum log width, as if each coordinate held
//    one unit) was off by 1.14.
TEST(VehiclePriorSearch, BoxLaplaceEqualsTheIntegralOfAQuadratic) {
  Matrix h(3, 3);
  h << 4, 1, 0.5, 1, 3, 0.8, 0.5, 0.8, 2;
  const Matrix hinv = h.inverse();
  const Vector lo = Vector::Constant(3, -10.0), hi = Vector::Constant(3, 10.0);
  // Gauss-Legendre nodes on [-1, 1] (20 points) by Newton on P_20.
  std::vector<double> gl_x(20), gl_w(20);
  for (int i = 0; i < 20; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / 20.5), dp = 0;
    for (int it = 0; it < 50; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= 20; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = 20 * (x * p1 - p0) / (x * x - 1);
      x -= p1 / dp;
    }
    gl_x[i] = x, gl_w[i] = 2 / ((1 - x * x) * dp * dp);
  }
  // Nodes and weights along one coordinate: into the box from x*(j) when it
  // is at a bound (panels of 0.25 out to 9 widths of the half-line), else the
  // trapezoid over +- 9 sigma.
  auto nodes = [&](const Vector& xs, int j, bool at_bound, std::vector<double>* x, std::vector<double>* w) {
    const double sigma = std::sqrt(hinv(j, j));
    x->clear(), w->clear();
    if (at_bound) {
      const double dir = xs(j) >= hi(j) ? -1 : 1;
      for (double a = 0; a < 9 * sigma; a += 0.5)
        for (int i = 0; i < 20; ++i) {
          x->push_back(xs(j) + dir * (a + 0.25 * (1 + gl_x[i])));
          w->push_back(0.25 * gl_w[i]);
        }
    } else {
      const int m = 121;
      const double span = 9 * sigma, step = 2 * span / (m - 1);
      for (int i = 0; i < m; ++i) x->push_back(xs(j) - span + i * step), w->push_back(step);
    }
  };
  auto quadrature = [&](const Vector& xs, const Vector& g, const std::vector<bool>& at_bound) {
    std::vector<double> x[3], w[3];
    for (int j = 0; j < 3; ++j) nodes(xs, j, at_bound[j], &x[j], &w[j]);
    long double sum = 0;
    double d[3];  // x - x*, written out (no Eigen 3-vectors in the 2.6 million points)
    for (size_t a = 0; a < x[0].size(); ++a)
      for (size_t b = 0; b < x[1].size(); ++b)
        for (size_t c = 0; c < x[2].size(); ++c) {
          d[0] = x[0][a] - xs(0), d[1] = x[1][b] - xs(1), d[2] = x[2][c] - xs(2);
          double l = 0;
          for (int i = 0; i < 3; ++i) {
            l += g(i) * d[i];
            for (int j = 0; j < 3; ++j) l -= 0.5 * h(i, j) * d[i] * d[j];
          }
          sum += w[0][a] * w[1][b] * w[2][c] * std::exp(l);
        }
    return std::log(static_cast<double>(sum)) - 3 * std::log(20.0);
  };
  struct Case {
    const char* name;
    Vector xs, g;
    std::vector<bool> at_bound;
    double tolerance;
  };
  auto v = [](double a, double b, double c) { return Vector((Vector(3) << a, b, c).finished()); };
  const Case cases[] = {
      {"interior", v(1, -2, 0.5), v(0, 0, 0), {false, false, false}, 1e-6},
      {"upper bound, slope 2", v(10, 1, -2), v(2, 0, 0), {true, false, false}, 1e-6},
      {"lower bound, slope 0", v(1, -10, -2), v(0, 0, 0), {false, true, false}, 1e-6},
      {"upper bound, slope 40", v(1, -2, 10), v(0, 0, 40), {false, false, true}, 1e-6},
      {"two bounds, slopes 2 and 1", v(10, -10, 0.5), v(2, -1, 0), {true, true, false}, 0.1},
  };
  for (const Case& c : cases) {
    const double got = identification::LogBoxLaplace(0.0, c.xs, c.g, h, lo, hi, 1e-12);
    const double want = quadrature(c.xs, c.g, c.at_bound);
    std::printf("%s: LogBoxLaplace %.7f, quadrature %.7f (difference %.2e); the point estimate %.4f\n", c.name, got,
                want, got - want, -3 * std::log(20.0));
    EXPECT_NEAR(got, want, c.tolerance) << c.name;
  }
}

// The modal oscillators' state-space form (forward/impulse_response.h)
// against the impulse responses marched step by step with the crossing's
// Newmark bank (as the modal crossing steps: the unit load in step 0, then
// free steps): q, q' and q'' of three modes (a slow lightly damped one, a
// fast heavily damped one, Rayleigh damping) after 0 .. 3000 steps from the
// powers of the step, to 1e-10 of each component's largest value (exact in
// exact arithmetic: the step is linear; round-off grows with the power, most
// for the slow mode, whose step mixes q ~ 1e-5 with a0 q ~ 40: measured
// 1.7e-11 there, 5e-14 and 2e-15 for the others).
// The coarse step S^5 of StepPowers against five products of the step.
TEST(IdentificationNormalEquations, ModalStateSpaceEqualsTheMarchedImpulseResponse) {
  NaturalModes modes;
  modes.omega = Vector(3);
  modes.omega << 2 * M_PI * 2.1, 2 * M_PI * 17.0, 2 * M_PI * 140.0;
  const RayleighCoefficients damping = RayleighDamping(0.02, modes.omega(0), modes.omega(1));
  const NewmarkParameters newmark{1e-3, 0.25, 0.5};
  const ModalStateSpace ss = ModalImpulseStateSpace(modes, 3, damping, newmark);
  Vector two_zeta_omega(3);
  for (int m = 0; m < 3; ++m) two_zeta_omega(m) = damping.alpha + damping.beta * modes.omega(m) * modes.omega(m);
  const ModalNewmark bank(newmark, modes.omega, two_zeta_omega);
  Vector q = Vector::Zero(3), qd = Vector::Zero(3), qdd = Vector::Zero(3), next(3), work(3);
  next = bank.effective_stiffness().cwiseInverse();
  bank.commit(next, q, qd, qdd, work);
  const int steps = 3000;
  Matrix marched(steps, 9), powered(steps, 9);
  Vector x = ss.initial;
  for (int l = 0; l < steps; ++l) {
    if (l > 0) {
      bank.history(q, qd, qdd, next);
      bank.commit(next, q, qd, qdd, work);
      x = AdvanceModes(ss.step, x);
    }
    for (int m = 0; m < 3; ++m) marched.row(l).segment<3>(3 * m) << q(m), qd(m), qdd(m);
    powered.row(l) = x.transpose();
  }
  for (int c = 0; c < 9; ++c) {
    const double err = (marched.col(c) - powered.col(c)).cwiseAbs().maxCoeff() / marched.col(c).cwiseAbs().maxCoeff();
    std::printf("mode %d component %d: relative difference %.2e\n", c / 3, c % 3, err);
    EXPECT_LT(err, 1e-10) << "mode " << c / 3 << " component " << c % 3;
  }
  // The slow mode is still ringing after 3 s (2% damping: e^-0.8), the test is not of zeros.
  EXPECT_GT(marched.col(0).tail(200).cwiseAbs().maxCoeff(), 0.2 * marched.col(0).cwiseAbs().maxCoeff());
  const std::vector<Matrix> powers = StepPowers(ss.step, 5);
  Vector y5 = ss.initial, x5 = AdvanceModes(powers[5], Vector(ss.initial));
  for (int k = 0; k < 5; ++k) y5 = AdvanceModes(ss.step, y5);
  EXPECT_LT((x5 - y5).cwiseAbs().maxCoeff(), 1e-14 * y5.cwiseAbs().maxCoeff());
}

// The normal equations from the moving-force operator's state-space form
// (identification::MovingForceGram) against the dense product A^T W^2 A
// and A^T W^2 y of the same operator expanded (MovingForceOperator::dense,
// itself checked against A's definition here: zero before its step, `near`
// in it, output S^(k-j-1) state after): 5 modes of real Newmark steps with
// the coarse step S = s^4, 4 channels, 170 steps (six of the Gram's 32-step
// blocks, the last one partial), 130 columns of three axles whose samples
// overlap in time, several columns in one step, one in step 0 and one in the
// last step. Exact in exact arithmetic: equal to 1e-12 of the largest entry
// (measured 1.5e-15; shifting one power of S for the last steps of a block
// fails it by 1e10).
// The same bits on 1, 2 and 3 threads. And A f by the state recursion
// (MovingForceOperator::apply) against dense() f.
TEST(IdentificationNormalEquations, StateSpaceGramEqualsTheDenseProduct) {
  const int nm = 5, nc = 4, nt = 170;
  NaturalModes modes;
  modes.omega = Vector(nm);
  modes.omega << 9, 30, 75, 160, 400;
  const ModalStateSpace fine =
      ModalImpulseStateSpace(modes, nm, RayleighDamping(0.03, modes.omega(0), modes.omega(1)), {1.25e-3, 0.25, 0.5});
  std::mt19937_64 gen(7);
  std::normal_distribution<double> normal;
  identification::MovingForceOperator a;
  a.steps = nt;
  a.channels = nc;
  a.step = StepPowers(fine.step, 4).back();
  a.output = Matrix::NullaryExpr(nc, 3 * nm, [&] { return normal(gen); });
  for (int j = 0; j < 60; ++j) a.sample.push_back(j);             // axle 1, steps 0 .. 59
  for (int j = 25; j < 95; ++j) a.sample.push_back(j);            // axle 2, overlapping
  a.sample.push_back(nt - 1);                                     // a sample in the last step
  const int n = a.columns();
  a.near = Matrix::NullaryExpr(nc, n, [&] { return normal(gen); });
  a.state = Matrix::NullaryExpr(3 * nm, n, [&] { return normal(gen); });
  // A by its definition, step by step.
  const Matrix dense = a.dense();
  ASSERT_EQ(dense.rows(), nt * nc);
  for (int i : {0, 40, 100, n - 1}) {
    const int j = a.sample[i];
    EXPECT_EQ(dense.col(i).head(j * nc).squaredNorm(), 0.0);
    EXPECT_EQ((dense.col(i).segment(j * nc, nc) - a.near.col(i)).squaredNorm(), 0.0);
    Vector x = a.state.col(i);
    for (int k = j + 1; k < nt; ++k, x = AdvanceModes(a.step, x))
      ASSERT_LT((dense.col(i).segment(k * nc, nc) - a.output * x).cwiseAbs().maxCoeff(), 1e-13);
  }
  Vector weight(nc);
  for (int c = 0; c < nc; ++c) weight(c) = 0.5 + c;
  const Matrix values = Matrix::NullaryExpr(nt, nc, [&] { return normal(gen); });
  Vector wvec(nt * nc), wy(nt * nc);
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) wvec(k * nc + c) = weight(c), wy(k * nc + c) = weight(c) * values(k, c);
  const Matrix wa = wvec.asDiagonal() * dense;
  const Matrix expect = wa.transpose() * wa;
  const Vector expect_rhs = wa.transpose() * wy;
  Vector rhs;
  const Matrix g = identification::MovingForceGram(a, weight, values, &rhs, 1);
  std::printf("Gram: %.2e of the largest entry, rhs %.2e\n",
              (g - expect).cwiseAbs().maxCoeff() / expect.cwiseAbs().maxCoeff(),
              (rhs - expect_rhs).cwiseAbs().maxCoeff() / expect_rhs.cwiseAbs().maxCoeff());
  EXPECT_LT((g - expect).cwiseAbs().maxCoeff(), 1e-12 * expect.cwiseAbs().maxCoeff());
  EXPECT_LT((rhs - expect_rhs).cwiseAbs().maxCoeff(), 1e-12 * expect_rhs.cwiseAbs().maxCoeff());
  EXPECT_EQ((g - g.transpose()).cwiseAbs().maxCoeff(), 0.0);
  for (int threads : {2, 3}) {
    Vector rhs_t;
    const Matrix g_t = identification::MovingForceGram(a, weight, values, &rhs_t, threads);
    EXPECT_EQ((g_t - g).cwiseAbs().maxCoeff(), 0.0) << threads;
    EXPECT_EQ((rhs_t - rhs).cwiseAbs().maxCoeff(), 0.0) << threads;
  }
  const Vector f = Vector::NullaryExpr(n, [&] { return normal(gen); });
  const Vector af = dense * f;
  EXPECT_LT((a.apply(f) - af).cwiseAbs().maxCoeff(), 1e-12 * af.cwiseAbs().maxCoeff());
}

// A known-vehicle prior's covariance for two axles of `len` samples each: a
// squared-exponential dynamic part of unit variance and correlation length
// `width` samples, the two axles' cross-covariance half of it at equal
// sample index, each axle's mean of variance `mean_variance`, and 0.01 on
// the diagonal (positive definite).
Matrix TwoAxleCovariance(int len, double width, double mean_variance) {
  const int n = 2 * len;
  Matrix c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double d = (i % len) - (j % len);
      const bool same = i / len == j / len;
      c(i, j) = (same ? 1.0 : 0.5) * std::exp(-0.5 * d * d / (width * width)) + (same ? mean_variance : 0.0) +
                (i == j ? 0.01 : 0.0);
    }
  return c;
}

// The known-vehicle prior's arithmetic (identification::MakeKnownVehiclePrior)
// against the formulas evaluated directly: N = A^T A from a random 300 x 60
// A, b = A^T y, a smooth covariance C (squared-exponential, 8 samples long,
// on two axles of 30 samples with a cross-covariance of 0.5 between them,
// 1% white, plus a wide mean per axle: positive definite, so the prior adds
// no jitter). The forces must be the posterior mean s^2 C (I + s^2 N C)^-1 b
// at the scale it reports (LU in the test, not its Cholesky of L^T N L and
// spectrum: to 1e-6); its log
// evidence the profile -(m/2) log E - log|I + s^2 N C| / 2, E = ||y||^2 -
// b^T f, evaluated here the same way (to 1e-8), and that profile no higher
// 5% either side of its scale (its maximum); the noise scale sqrt(E / m).
TEST(IdentificationKnownVehicle, PosteriorMeanAndEvidenceEqualTheFormulas) {
  const int m = 300, len = 30, n = 2 * len;
  std::mt19937_64 gen(5);
  std::normal_distribution<double> normal;
  const Matrix a = Matrix::NullaryExpr(m, n, [&] { return normal(gen); });
  Vector f_true(n);
  for (int i = 0; i < n; ++i) f_true(i) = 3.0 * std::sin(0.2 * (i % len)) + (i < len ? 10 : 20);
  const Vector y = a * f_true + 2.0 * Vector::NullaryExpr(m, [&] { return normal(gen); });
  identification::NormalEquations ne;
  ne.normal = a.transpose() * a;
  ne.rhs = a.transpose() * y;
  ne.wy2 = y.squaredNorm();
  ne.equations = m;
  ne.dt = 0.005;
  const Matrix c = TwoAxleCovariance(len, 8.0, 1e4);
  IdentificationResult res;
  const Vector f = identification::MakeKnownVehiclePrior(c, 4)->solve(ne, &res);
  const double s = res.known_vehicle_scale;
  ASSERT_GT(s, 0.01);
  ASSERT_LT(s, 100);
  auto direct = [&](double scale, Vector* fs) {
    const Matrix h = Matrix::Identity(n, n) + scale * scale * ne.normal * c;
    const Eigen::FullPivLU<Matrix> lu(h);
    *fs = scale * scale * c * lu.solve(ne.rhs);
    const double e = ne.wy2 - ne.rhs.dot(*fs);
    return -0.5 * m * std::log(e) - 0.5 * std::log(std::abs(lu.determinant()));
  };
  Vector fd;
  const double at = direct(s, &fd);
  EXPECT_LT((f - fd).norm(), 1e-6 * fd.norm());
  EXPECT_NEAR(res.evidence_known_vehicle, at, 1e-8 * std::abs(at));
  Vector unused;
  EXPECT_LE(direct(1.05 * s, &unused), at);
  EXPECT_LE(direct(s / 1.05, &unused), at);
  EXPECT_NEAR(res.noise_scale, std::sqrt((ne.wy2 - ne.rhs.dot(fd)) / m), 1e-8);
  EXPECT_EQ(res.prior, ForcePrior::kKnownVehicle);
  EXPECT_EQ(res.known_vehicle_roads, 4);
  EXPECT_TRUE(res.warning.empty()) << res.warning;
  // Without axle blocks no expected errors; with them (below) the
  // posterior's, against the dense inverse (beta (N + (s^2 C)^-1))^-1.
  EXPECT_TRUE(res.static_weight_std.empty());
  ne.blocks = {{0, len}, {len, len}};
  IdentificationResult with_blocks;
  const Vector fb = identification::MakeKnownVehiclePrior(c, 4)->solve(ne, &with_blocks);
  ASSERT_EQ(with_blocks.static_weight_std.size(), 2u);
  const double beta = 1 / (with_blocks.noise_scale * with_blocks.noise_scale);
  const Matrix post = (beta * (ne.normal + (s * s * c).inverse())).inverse();
  for (int ax = 0; ax < 2; ++ax) {
    const Matrix p = post.block(ax * len, ax * len, len, len);
    const Vector d = fb.segment(ax * len, len).array() - fb.segment(ax * len, len).mean();
    const double e2 = (p.trace() - p.sum() / len) / len;
    EXPECT_NEAR(with_blocks.static_weight_std[ax], std::sqrt(p.sum()) / len, 1e-6 * std::sqrt(p.sum()) / len);
    const double rel = std::sqrt(e2 / (d.squaredNorm() / len + e2));
    EXPECT_NEAR(with_blocks.dynamic_error_expected[ax], rel, 1e-6 * rel);
  }
  // A record of noise alone (no force at all): the evidence wants the
  // smallest prior, the scale ends at the lower end of its range, and the
  // result says so.
  const Vector noise_only = 2.0 * Vector::NullaryExpr(m, [&] { return normal(gen); });
  ne.rhs = a.transpose() * noise_only;
  ne.wy2 = noise_only.squaredNorm();
  IdentificationResult quiet;
  identification::MakeKnownVehiclePrior(c, 4, "B")->solve(ne, &quiet);
  EXPECT_LT(quiet.known_vehicle_scale, 0.0101);
  EXPECT_NE(quiet.warning.find("at the lower end of its range"), std::string::npos) << quiet.warning;
  EXPECT_EQ(quiet.known_vehicle_class, "B");
  ASSERT_EQ(quiet.known_vehicle_class_evidence.size(), 1u);
  EXPECT_EQ(quiet.known_vehicle_class_evidence[0].second, quiet.evidence_known_vehicle);
}

// The known-vehicle prior's expected errors are honest where its
// assumptions hold: 300 problems with forces drawn from N(0, s0^2 C) (C
// from TwoAxleCovariance: two axles, cross-correlated, each mean wide) and
// Gaussian noise, each solved with its own scale and noise fitted by the
// evidence. The mean
// squared error of the dynamic parts over the draws should equal the mean
// of the predicted e2 (ratio 1; its sampling spread over 600 axle draws of
// ~20 effective degrees of freedom each is ~1-2%, the fitted scale's
// scatter adds more: asserted within 10%), and the static weights' errors
// in units of their std dev should have mean square 1 (a chi-square mean of
// 600: spread 0.06; asserted within 0.2). Measured: printed.
TEST(IdentificationKnownVehicle, ExpectedErrorsAreHonest) {
  const int m = 200, len = 30, n = 2 * len;
  std::mt19937_64 gen(11);
  std::normal_distribution<double> normal;
  const Matrix a = Matrix::NullaryExpr(m, n, [&] { return normal(gen); });
  const Matrix c = TwoAxleCovariance(len, 4.0, 1e2);
  const Matrix root = Eigen::LLT<Matrix>(c).matrixL();
  identification::NormalEquations ne;
  ne.normal = a.transpose() * a;
  ne.equations = m;
  ne.dt = 0.005;
  ne.blocks = {{0, len}, {len, len}};
  const auto prior = identification::MakeKnownVehiclePrior(c, 4);
  double actual = 0, predicted = 0, z2 = 0;
  int draws = 0;
  for (int k = 0; k < 300; ++k) {
    const Vector f = 1.5 * (root * Vector::NullaryExpr(n, [&] { return normal(gen); }));
    const Vector y = a * f + 3.0 * Vector::NullaryExpr(m, [&] { return normal(gen); });
    ne.rhs = a.transpose() * y;
    ne.wy2 = y.squaredNorm();
    IdentificationResult res;
    const Vector fh = prior->solve(ne, &res);
    for (int ax = 0; ax < 2; ++ax) {
      const Vector t = f.segment(ax * len, len), e = fh.segment(ax * len, len) - t;
      const Vector de = e.array() - e.mean();
      const Vector dh = fh.segment(ax * len, len).array() - fh.segment(ax * len, len).mean();
      const double rel = res.dynamic_error_expected[ax];
      // e2 from the relative error: rel^2 = e2 / (rms_hat^2 + e2).
      const double rms2 = dh.squaredNorm() / len;
      predicted += rel * rel * rms2 / (1 - rel * rel);
      actual += de.squaredNorm() / len;
      z2 += std::pow(e.mean() / res.static_weight_std[ax], 2);
      ++draws;
    }
  }
  std::printf("dynamic parts: mean squared error %.4f, predicted %.4f (ratio %.3f); static z^2 %.3f\n",
              actual / draws, predicted / draws, actual / predicted, z2 / draws);
  EXPECT_NEAR(actual / predicted, 1.0, 0.10);
  EXPECT_NEAR(z2 / draws, 1.0, 0.2);
}

// The known-vehicle prior's bad input, as a C++ caller meets it (the
// InputErrors IdentifyForces throws before any work): no roads, too many, a
// road without a random roughness, a vehicle without dynamics.
TEST(IdentificationKnownVehicle, RefusesWhatItCannotSimulate) {
  Config c;
  c.source_file = "c.yaml";
  c.road.roughness.model = RoughnessModel::kIso8608;
  VehicleConfig v;
  v.model = "two_axle_3d";
  c.vehicles = {v};
  EXPECT_NO_THROW(identification::CheckKnownVehicle(c, 8));
  EXPECT_THROW(identification::CheckKnownVehicle(c, 0), InputError);
  EXPECT_THROW(identification::CheckKnownVehicle(c, 65), InputError);
  // Road classes: ISO 8608's, each once, on an ISO 8608 road.
  EXPECT_NO_THROW(identification::CheckKnownVehicle(c, 8, {"A", "B", "H"}));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"I"}, {"b"}, {"AB"}, {""}, {"B", "C", "B"}})
    EXPECT_THROW(identification::CheckKnownVehicle(c, 8, bad), InputError) << bad.back();
  c.road.roughness.model = RoughnessModel::kPsd;
  EXPECT_THROW(identification::CheckKnownVehicle(c, 8, {"B"}), InputError);
  c.road.roughness.model = RoughnessModel::kNone;
  try {
    identification::CheckKnownVehicle(c, 8);
    ADD_FAILURE() << "a road without roughness accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("road.roughness"), std::string::npos) << e.what();
  }
  c.road.roughness.model = RoughnessModel::kPsd;
  c.vehicles[0].model = "moving_force";
  try {
    identification::CheckKnownVehicle(c, 8);
    ADD_FAILURE() << "a moving_force vehicle accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dynamics"), std::string::npos) << e.what();
  }
}

// The smooth prior's spectrum without eigenvectors
// (identification::GeneralisedSpectrum) on a problem shaped like the real
// one: N = X^T X from a random 500 x 300 X with columns scaled over 4
// decades (ill-conditioned), B block-diagonal as the smooth prior builds it
// for two axles of 180 and 120 samples: a second-difference penalty, its
// mean reversion kappa (I - 1 1^T / len) per axle and 1e-6 I (condition
// ~1e7; the axles' means, where B is 1e-6, give the largest eigenvalues);
// the function factors B block by block. Checked against independent
// references:
//  - the eigenvalues against Eigen's GeneralizedSelfAdjointEigenSolver in
//    long double on the dense B: within 5e-9 of the largest and 1e-8 of
//    each (measured 1.5e-9 and 1.7e-9). Factoring B's banded part and
//    correcting for the mean reversion's rank one afterwards fails this
//    (3.7e-8 of its own: the correction spreads the means' huge
//    eigenvalues over all of C);
//  - c enters only through sums over the spectrum: S1(l) = sum c_i^2 /
//    (lam_i + l) and S2(l) = sum c_i^2 / (lam_i + l)^2, equal to rhs . u and
//    u^T B u for (N + l B) u = rhs, u from a long-double Cholesky of
//    N + l B: 1e-8 relative (measured at most 9.0e-10 at l = 1e-6, 1e-4,
//    1e-2, 1, 1e2 x trace(N) / trace(B)), and the same sums from Eigen's
//    double eigenvectors (c = V^T rhs): 1e-6 relative.
// The forces at the chosen weight come from a double Cholesky solve of
// (N + l B) f = rhs (SmoothPrior::solve), not from V c / (lam + l): against
// the long-double solution asserted < 1e-9 relative, and nearer than
// V c / (lam + l) at the weights up to 1e-2, where GCV picks on the records
// (0.04 on the 7-channel one).
TEST(IdentificationSmoothPrior, SpectrumWithoutEigenvectors) {
  using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int m = 500, n = 300;
  std::mt19937_64 gen(5);
  std::normal_distribution<double> normal;
  Matrix x(m, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) x(i, j) = normal(gen) * std::pow(10.0, -4.0 * j / n);
  const Matrix nmat = x.transpose() * x;
  // B written out entry by entry, and the same as the two blocks the
  // function takes.
  Matrix b = 1e-6 * Matrix::Identity(n, n);
  identification::BlockDiagonal bs;
  for (int a = 0, o = 0; a < 2; o += (a == 0 ? 180 : 120), ++a) {
    const int len = a == 0 ? 180 : 120;
    for (int r = o; r + 2 < o + len; ++r) {
      const double st[3] = {1, -2, 1};
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) b(r + p, r + q) += st[p] * st[q];
    }
    for (int i = o; i < o + len; ++i)
      for (int j = o; j < o + len; ++j) b(i, j) += 0.03 * ((i == j) - 1.0 / len);
    bs.start.push_back(o);
    bs.block.push_back(b.block(o, o, len, len));
  }
  ASSERT_EQ((bs.dense() - b).cwiseAbs().maxCoeff(), 0.0);
  Vector rhs(n);
  for (int i = 0; i < n; ++i) rhs(i) = normal(gen);
  Vector lam, c;
  identification::GeneralisedSpectrum(nmat, bs, rhs, &lam, &c);
  const MatL nl = nmat.cast<long double>(), bl = b.cast<long double>();
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatL> gesl(nl, bl, Eigen::EigenvaluesOnly);
  ASSERT_EQ(lam.size(), n);
  const Vector ref = gesl.eigenvalues().cast<double>();
  const double lam_err = (lam - ref).cwiseAbs().maxCoeff() / ref.maxCoeff();
  const double lam_rel = ((lam - ref).array() / ref.array()).abs().maxCoeff();
  std::printf("eigenvalues: largest error %.2e of the largest, %.2e of its own\n", lam_err, lam_rel);
  EXPECT_LT(lam_err, 5e-9);
  EXPECT_LT(lam_rel, 1e-8);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> ges(nmat, b);
  const Vector ce = ges.eigenvectors().transpose() * rhs;
  const VecL rhsl = rhs.cast<long double>();
  const double scale = nmat.trace() / b.trace();
  for (double rel : {1e-6, 1e-4, 1e-2, 1.0, 1e2}) {
    const double l = rel * scale;
    const Vector d = (lam.array() + l).inverse();
    const double s1 = (c.array().square() * d.array()).sum(), s2 = (c.array().square() * d.array().square()).sum();
    const MatL hl = nl + static_cast<long double>(l) * bl;
    const VecL ul = hl.llt().solve(rhsl);
    const double r1 = static_cast<double>(rhsl.dot(ul)), r2 = static_cast<double>(ul.dot(bl * ul));
    std::printf("l = %g: S1 %.2e, S2 %.2e relative to the long-double reference\n", rel, std::abs(s1 - r1) / r1,
                std::abs(s2 - r2) / r2);
    EXPECT_NEAR(s1, r1, 1e-8 * r1) << rel;
    EXPECT_NEAR(s2, r2, 1e-8 * r2) << rel;
    EXPECT_NEAR(s1, (ce.array().square() * d.array()).sum(), 1e-6 * s1) << rel;
    EXPECT_NEAR(s2, (ce.array().square() * d.array().square()).sum(), 1e-6 * s2) << rel;
    const Vector u_direct = (nmat + l * b).llt().solve(rhs);
    const Vector u_spectral = ges.eigenvectors() * ce.cwiseProduct(d);
    const Vector u_ref = ul.cast<double>();
    EXPECT_LT((u_direct - u_ref).norm(), 1e-9 * u_ref.norm()) << rel;
    if (rel <= 1e-2) {
      EXPECT_LT((u_direct - u_ref).norm(), (u_spectral - u_ref).norm()) << rel;
    }
  }
}

// The priors' names, both ways (the config's, identification.yaml's and
// Python's spelling): every prior round-trips; another spelling is refused.
TEST(IdentificationPriorNames, RoundTrip) {
  for (ForcePrior p : {ForcePrior::kAuto, ForcePrior::kSmooth, ForcePrior::kSpectral, ForcePrior::kVehicle}) {
    ForcePrior back = p == ForcePrior::kAuto ? ForcePrior::kSmooth : ForcePrior::kAuto;
    EXPECT_TRUE(ParseForcePrior(ForcePriorName(p), &back)) << ForcePriorName(p);
    EXPECT_EQ(back, p);
  }
  EXPECT_STREQ(ForcePriorName(ForcePrior::kVehicle), "vehicle");
  ForcePrior untouched = ForcePrior::kSpectral;
  EXPECT_FALSE(ParseForcePrior("Smooth", &untouched));
  EXPECT_FALSE(ParseForcePrior("", &untouched));
  EXPECT_EQ(untouched, ForcePrior::kSpectral);
}

}  // namespace
}  // namespace brvean
