// The normal equations of identification from the moving-force operator's
// state-space form (identification.h, MovingForceOperator).
//
// Column c (the force sample of step j_c) has its near rows `near_c` in
// step j_c and, from step j_c + 1 on, the free vibration output X_c(k) of
// its modal state X_c(k) = S^(k - j_c - 1) z_c. For two columns with j_c <
// j_d = t:
//   N(c, d) = X_c(t)^T output^T W^2 near_d + X_c(t + 1)^T P(t + 1) z_d
//           = X_c(t)^T (u_d + S^T v_d),
// with u_d = output^T W^2 near_d, v_d = P(t + 1) z_d and P the free
// vibration's Gram from a step to the record's end,
//   P(k) = Q + S^T P(k + 1) S,  P(steps) = 0,  Q = output^T W^2 output
// (one backward sweep); for j_c = j_d = t, N(c, d) = near_c^T W^2 near_d +
// z_c^T v_d. The states X_c(t) of the older columns come by blocks of
// kBlock steps: X_c(b) = S^(b - 1 - j_c) z_c at the block's first step b
// for the columns begun before it (one product of their states with
// (S^(t - b))^T y_d per column d of the block), S^(t - 1 - j_c) z_c for
// those begun inside it. The same for b = A^T W^2 y: r(k) = output^T W^2
// y(k) + S^T r(k + 1), b_c = near_c^T W^2 y(j_c) + z_c^T r(j_c + 1).
// Flops: ~columns^2 x 3 modes / 2 + steps x 2 (3 modes)^2 x 3, where the
// dense product costs ~columns^2 x rows / 2 (the Ma Tau Wai record: 0.06 +
// 0.05 against 3.2 GFlop).
#include <Eigen/Dense>
#include <algorithm>
#include <numeric>

#include "brvean/errors.h"
#include "brvean/impulse_response.h"
#include "brvean/thread_pool.h"
#include "identification.h"

namespace brvean::identification {

namespace {

constexpr int kBlock = 32;

// P <- S^T P S for the per-mode maps S (3 x 3 per mode).
void Congruence(const Matrix& s, Matrix* p) {
  const Eigen::Index nm = s.cols() / 3;
  for (Eigen::Index m = 0; m < nm; ++m)
    p->middleCols<3>(3 * m) = (p->middleCols<3>(3 * m) * s.middleCols<3>(3 * m)).eval();
  for (Eigen::Index m = 0; m < nm; ++m)
    p->middleRows<3>(3 * m) = (s.middleCols<3>(3 * m).transpose() * p->middleRows<3>(3 * m)).eval();
}

// p_m^T x_m mode by mode.
Vector AdvanceTransposed(const Matrix& p, const Vector& x) {
  Vector y(x.size());
  for (Eigen::Index m = 0; m < p.cols() / 3; ++m)
    y.segment<3>(3 * m) = p.middleCols<3>(3 * m).transpose() * x.segment<3>(3 * m);
  return y;
}

}  // namespace

Matrix MovingForceGram(const MovingForceOperator& a, const Vector& weight, const Matrix& values,
                       Vector* rhs, int threads) {
  const int n = a.columns(), nt = a.steps, nc = a.channels, ns = static_cast<int>(a.step.cols());
  if (weight.size() != nc || values.rows() != nt || values.cols() != nc)
    throw InternalError("MovingForceGram: weights or record do not match the operator");
  const Vector w2 = weight.cwiseAbs2();
  const Matrix wout = w2.asDiagonal() * a.output;  // W^2 output
  const Matrix q = a.output.transpose() * wout;
  // The columns in order of their steps (then index), and each step's.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return a.sample[x] < a.sample[y]; });
  std::vector<int> rank(n);
  for (int p = 0; p < n; ++p) rank[order[p]] = p;
  std::vector<std::vector<int>> at(nt);
  for (int c : order) at[a.sample[c]].push_back(c);
  // Backward sweep: v_c = P(j_c + 1) z_c and b.
  Matrix v(ns, n);
  rhs->resize(n);
  {
    Matrix p = Matrix::Zero(ns, ns);
    Vector r = Vector::Zero(ns);
    const int first = n > 0 ? a.sample[order[0]] : nt;
    for (int k = nt - 1; k >= first; --k) {
      for (int c : at[k]) {
        v.col(c).noalias() = p * a.state.col(c);
        (*rhs)(c) =
            a.near.col(c).dot(w2.cwiseProduct(values.row(k).transpose())) + a.state.col(c).dot(r);
      }
      Congruence(a.step, &p);
      p += q;
      r = AdvanceTransposed(a.step, r);
      r.noalias() += wout.transpose() * values.row(k).transpose();
    }
  }
  // y_d = u_d + S^T v_d: what an older column's state at step j_d meets.
  Matrix y(ns, n);
  for (int c = 0; c < n; ++c)
    y.col(c) = wout.transpose() * a.near.col(c) + AdvanceTransposed(a.step, v.col(c));
  // S^k for k = 0 .. steps.
  const std::vector<Matrix> power = StepPowers(a.step, nt);
  Matrix normal = Matrix::Zero(n, n);
  // Column d's entries N(c, d) for every c up to d in the order; one job a
  // block of steps.
  const int blocks = (nt + kBlock - 1) / kBlock;
  ParallelFor(blocks, threads, [&](size_t blk) {
    const int b = static_cast<int>(blk) * kBlock, end = std::min(nt, b + kBlock);
    int old = 0;  // the columns begun before step b: order[0 .. old)
    while (old < n && a.sample[order[old]] < b) ++old;
    if (old == n || a.sample[order[old]] >= end) return;
    Matrix z(ns, old);  // their states at step b
    for (int p = 0; p < old; ++p) {
      const int c = order[p];
      z.col(p) = AdvanceModes(power[b - 1 - a.sample[c]], Vector(a.state.col(c)));
    }
    for (int p = old; p < n && a.sample[order[p]] < end; ++p) {
      const int d = order[p], t = a.sample[d];
      if (old > 0) {
        const Vector g = AdvanceTransposed(power[t - b], y.col(d));
        const Vector col = z.transpose() * g;
        for (int i = 0; i < old; ++i) normal(order[i], d) = col(i);
      }
      for (int i = old; i < p; ++i) {
        const int c = order[i], jc = a.sample[c];
        normal(c, d) =
            jc < t
                ? AdvanceModes(power[t - 1 - jc], Vector(a.state.col(c))).dot(y.col(d))
                : a.near.col(c).dot(w2.cwiseProduct(a.near.col(d))) + a.state.col(c).dot(v.col(d));
      }
      normal(d, d) =
          a.near.col(d).dot(w2.cwiseProduct(a.near.col(d))) + a.state.col(d).dot(v.col(d));
    }
  });
  for (int d = 0; d < n; ++d)
    for (int c = 0; c < n; ++c)
      if (rank[c] < rank[d]) normal(d, c) = normal(c, d);
  return normal;
}

}  // namespace brvean::identification
