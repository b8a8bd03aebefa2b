// Eigen type aliases and a small sparse row vector used for output recovery
// (every response brvean reports is a linear functional of the bridge dofs).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace brvean {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major
using Triplet = Eigen::Triplet<double>;

// A sparse linear functional r over the free dofs: value = sum_k value[k] * d[index[k]].
struct SparseRow {
  std::vector<int> index;
  std::vector<double> value;

  void add(int i, double v) {
    if (i < 0 || v == 0.0) return;  // constrained dofs (index -1) carry no displacement
    index.push_back(i);
    value.push_back(v);
  }
  void add_scaled(const SparseRow& other, double scale) {
    for (size_t k = 0; k < other.index.size(); ++k) add(other.index[k], scale * other.value[k]);
  }
  template <typename Derived>
  double dot(const Eigen::MatrixBase<Derived>& d) const {
    double s = 0.0;
    for (size_t k = 0; k < index.size(); ++k) s += value[k] * d(index[k]);
    return s;
  }
  // Dense copy of length n.
  Vector dense(int n) const {
    Vector r = Vector::Zero(n);
    for (size_t k = 0; k < index.size(); ++k) r(index[k]) += value[k];
    return r;
  }
};

// values += a * x for an x that is zero outside the ascending column indices
// `nonzero`, with the bits of Eigen 3.4's `values = y + a * x` for values = y
// (which adds the product's kernel into the destination; `values += a * x`
// would first form the product in a temporary: other bits) (the kernel,
// column-major kernel, GeneralMatrixVector.h: the columns in blocks of 16
// once there are 128 or more, 4 if a column exceeds 32000 bytes, all in one
// block otherwise; each row's block sum formed in column order from zero,
// then added; a zero column adds an exact zero) at the cost of the nonzero
// columns only. Test: Dynamics.SparseColumnsAsDenseProduct.
template <typename Values>
void AddNonzeroColumns(const Matrix& a, const std::vector<int>& nonzero, const Vector& x, Values&& values) {
  const Eigen::Index cols = a.cols(), rows = a.rows();
  const Eigen::Index block = cols < 128 ? cols : (rows * static_cast<Eigen::Index>(sizeof(double)) < 32000 ? 16 : 4);
  for (size_t first = 0; first < nonzero.size();) {
    size_t end = first + 1;
    while (end < nonzero.size() && nonzero[end] / block == nonzero[first] / block) ++end;
    for (Eigen::Index r = 0; r < rows; ++r) {
      double c = 0.0;
      for (size_t t = first; t < end; ++t) c += a(r, nonzero[t]) * x(nonzero[t]);
      values(r) += c;
    }
    first = end;
  }
}

}  // namespace brvean
