// Nelder-Mead simplex minimisation (the kinematics estimate,
// kinematics.cpp). Internal to inverse/.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "brvean/interrupt.h"
#include "brvean/linear_algebra.h"

namespace brvean::identification {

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
    PollInterrupt();  // a stop asked from outside (Python's Ctrl-C)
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

}  // namespace brvean::identification
