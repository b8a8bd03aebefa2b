// Minimisation over a box with gradients: a projected quasi-Newton method
// (the vehicle prior's hyperparameters, vehicle_prior.cpp). Internal to
// inverse/.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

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

}  // namespace brvean::identification
