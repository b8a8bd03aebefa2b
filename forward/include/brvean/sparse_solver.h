// Sparse symmetric positive-definite solver: CHOLMOD (SuiteSparse) LDL^T
// (simplicial below 20000 dofs, CHOLMOD's choice above). Factor once, solve
// many times. Single-vector solves reuse the instance's CHOLMOD workspace
// and are serialised by a mutex (uncontended in a time loop); solves of
// several columns use a workspace of their own and may run on several
// threads at once.
#pragma once

#include <memory>
#include <vector>

#include "brvean/linear_algebra.h"

namespace brvean {

class SparseSpdSolver {
 public:
  SparseSpdSolver();
  ~SparseSpdSolver();
  SparseSpdSolver(const SparseSpdSolver&) = delete;
  SparseSpdSolver& operator=(const SparseSpdSolver&) = delete;

  // Analyse and factor A (symmetric; both triangles stored). Returns false if
  // A is not positive definite.
  bool factor(const SparseMatrix& a);
  Vector solve(const Vector& b) const;
  Matrix solve(const Matrix& b) const;
  // In-place on raw memory, for the eigen solver's inner loop.
  void solve(const double* b, double* x) const;
  // A^-1 E_rows (n x rows.size(), E_rows the unit columns at `rows`): in
  // blocks of 8 columns on the hardware threads, each column as alone.
  Matrix solve_unit_columns(const std::vector<int>& rows) const;
  int rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace brvean
