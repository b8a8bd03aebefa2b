// Minimisation over a box with gradients: a projected quasi-Newton method
// (the vehicle prior's hyperparameters, vehicle_prior.cpp). Internal to
// inverse/.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "brvean/interrupt.h"
#include "brvean/linear_algebra.h"

namespace brvean::identification {

// A step is halved at most 12 times (to 1/4096): where f is undefined
// beyond a point the search stops within that of it, not after 30 halvings
// each.
constexpr int kHalvings = 12;

// Minimises f over lo <= x <= hi from x0 (clamped into the box). fg(x, &g)
// returns f(x) (+inf where f is undefined) and its gradient g. Each
// iteration: the variables at a bound whose gradient points out of the box
// are held; the others step along -B^-1 g, B a BFGS approximation of the
// Hessian (Powell-damped, so it stays positive definite without a Wolfe
// line search; the first update rescales it from the identity by
// y^T y / s^T y), the step at most `max_step` in every coordinate and
// projected onto the box, halved (at most kHalvings times) until it
// decreases f by 1e-4 of the gradient's prediction (Armijo); B starts again
// from the identity if it stops giving a descent direction or a decrease.
// Stops when a step's
// predicted decrease (g^T B^-1 g / 2 over the free variables) and its
// actual decrease are both below `ftol`, when no step along the gradient
// decreases f, or after `max_evals` evaluations (counted in *evals). The
// minimum's value in *f_min.
template <class FG>
Vector BoundedBfgs(FG&& fg, Vector x0, const Vector& lo, const Vector& hi, double max_step, double ftol,
                   int max_evals, int* evals, double* f_min) {
  const int n = static_cast<int>(x0.size());
  Vector x = x0.cwiseMax(lo).cwiseMin(hi), g(n), gt(n);
  double f = fg(x, &g);
  ++*evals;
  *f_min = f;
  if (!std::isfinite(f)) return x;
  Matrix b = Matrix::Identity(n, n);
  bool scaled = false, fresh = true;  // fresh: B is the identity
  while (*evals < max_evals) {
    PollInterrupt();  // a stop asked from outside (Python's Ctrl-C)
    std::vector<int> free;
    for (int i = 0; i < n; ++i)
      if (!((x(i) <= lo(i) && g(i) > 0) || (x(i) >= hi(i) && g(i) < 0))) free.push_back(i);
    if (free.empty()) break;
    const int m = static_cast<int>(free.size());
    Matrix bf(m, m);
    Vector gf(m);
    for (int i = 0; i < m; ++i) {
      gf(i) = g(free[i]);
      for (int j = 0; j < m; ++j) bf(i, j) = b(free[i], free[j]);
    }
    Vector df = -Eigen::LLT<Matrix>(bf).solve(gf);
    if (!df.allFinite() || !(gf.dot(df) < 0)) {  // B lost its definiteness to round-off: start it again
      b.setIdentity();
      scaled = false, fresh = true;
      df = -gf;
    }
    const double predicted = -0.5 * gf.dot(df);
    Vector d = Vector::Zero(n);
    for (int i = 0; i < m; ++i) d(free[i]) = df(i);
    const double longest = d.cwiseAbs().maxCoeff();
    if (longest > max_step) d *= max_step / longest;
    double t = 1, ft = INFINITY;
    Vector xt(n);
    for (int tries = 0; tries < kHalvings && *evals < max_evals; ++tries, t *= 0.5) {
      xt = (x + t * d).cwiseMax(lo).cwiseMin(hi);
      ft = fg(xt, &gt);
      ++*evals;
      if (std::isfinite(ft) && ft <= f + 1e-4 * g.dot(xt - x)) break;
    }
    if (!(std::isfinite(ft) && ft <= f + 1e-4 * g.dot(xt - x))) {  // no decrease along the step
      if (fresh) break;
      b.setIdentity();  // once more along the gradient
      scaled = false, fresh = true;
      continue;
    }
    const Vector s = xt - x, y = gt - g;
    const double decrease = f - ft;
    x = xt, f = ft, g = gt;
    if (s.squaredNorm() > 0) {
      if (!scaled && s.dot(y) > 0) {
        b *= y.squaredNorm() / s.dot(y);
        scaled = true;
      }
      const Vector bs = b * s;
      const double sbs = s.dot(bs), sy = s.dot(y);
      if (sbs > 0) {
        const double theta = sy >= 0.2 * sbs ? 1.0 : 0.8 * sbs / (sbs - sy);  // Powell's damping
        const Vector r = theta * y + (1 - theta) * bs;
        b += r * r.transpose() / s.dot(r) - bs * bs.transpose() / sbs;
        fresh = false;
      }
    }
    if (predicted < ftol && decrease < ftol) break;
  }
  *f_min = f;
  return x;
}

// exp(x^2) erfc(x) for x >= 0, without the overflow of the product: the
// asymptotic series beyond x = 20 (its first omitted term 105 / (16 x^8),
// below 3e-10 there).
inline double ScaledErfc(double x) {
  if (x < 20) return std::exp(x * x) * std::erfc(x);
  const double r = 1 / (x * x);
  return (1 - r / 2 + 3 * r * r / 4 - 15 * r * r * r / 8) / (x * std::sqrt(M_PI));
}

// Laplace's approximation of log( integral over the box lo <= x <= hi of
// exp(l(x)) dx / prod(hi - lo) ), l's maximum over the box at x (value
// `best`, gradient g, negative Hessian h). The variables strictly inside
// the box (F) are Gaussian about x; those at a bound (A: within 1e-9 of
// the box's width) are integrated over the half-line into the box, where l
// falls as -a t - s t^2 / 2 with a >= 0 the outward slope at the bound and
// s the diagonal of the Schur complement h_AA - h_AF h_FF^-1 h_FA (the
// variables of F integrated out first):
//   log I = best + |F|/2 log(2 pi) - log|h_FF| / 2
//           + sum_A log( sqrt(pi / (2 s)) ScaledErfc(a / sqrt(2 s)) ) - sum log(hi - lo).
// Exact for a quadratic l with at most one variable at a bound (and the box
// far wider than the peak); with several at bounds their couplings in S are
// dropped. A variable at a bound with a steep slope contributes about 1/a
// instead of the Gaussian's sqrt(2 pi / s) it would at an interior
// maximum. The eigenvalues of h_FF and the entries of s are floored at
// `floor` (a direction the data do not determine contributes at most
// sqrt(2 pi / floor)).
inline double LogBoxLaplace(double best, const Vector& x, const Vector& g, const Matrix& h, const Vector& lo,
                            const Vector& hi, double floor) {
  const int n = static_cast<int>(x.size());
  std::vector<int> free, bound;
  Vector slope(n);
  double log_width = 0;
  for (int i = 0; i < n; ++i) {
    const double width = hi(i) - lo(i), tol = 1e-9 * width;
    log_width += std::log(width);
    if (x(i) <= lo(i) + tol) {
      bound.push_back(i), slope(i) = std::max(0.0, -g(i));
    } else if (x(i) >= hi(i) - tol) {
      bound.push_back(i), slope(i) = std::max(0.0, g(i));
    } else {
      free.push_back(i);
    }
  }
  const int nf = static_cast<int>(free.size()), na = static_cast<int>(bound.size());
  Matrix hff(nf, nf), hfa(nf, na);
  for (int i = 0; i < nf; ++i) {
    for (int j = 0; j < nf; ++j) hff(i, j) = h(free[i], free[j]);
    for (int j = 0; j < na; ++j) hfa(i, j) = h(free[i], bound[j]);
  }
  double log_i = best + 0.5 * nf * std::log(2 * M_PI) - log_width;
  Matrix hff_inv_hfa = Matrix::Zero(nf, na);
  if (nf > 0) {
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(hff);
    const Vector lam = eig.eigenvalues().cwiseMax(floor);
    log_i -= 0.5 * lam.array().log().sum();
    hff_inv_hfa = eig.eigenvectors() * lam.cwiseInverse().asDiagonal() * (eig.eigenvectors().transpose() * hfa);
  }
  for (int j = 0; j < na; ++j) {
    const double s = std::max(floor, h(bound[j], bound[j]) - hfa.col(j).dot(hff_inv_hfa.col(j)));
    log_i += std::log(std::sqrt(M_PI / (2 * s)) * ScaledErfc(slope(bound[j]) / std::sqrt(2 * s)));
  }
  return log_i;
}

}  // namespace brvean::identification
