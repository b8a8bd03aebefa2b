// CHOLMOD wrapper; the only translation unit that includes CHOLMOD headers.
// The factor is analysed and computed once; solves reuse CHOLMOD's
// workspaces (cholmod_solve2), so a solve in the time loop allocates nothing.
// Below 20000 dofs the factorization is simplicial (LDL^T): for bridge decks
// of a few thousand dofs its solves are ~25% faster than supernodal ones
// (0.089 vs 0.114 ms for the 1933-dof Ma Tau Wai deck); above, CHOLMOD's own
// choice (CHOLMOD_AUTO).
#include "brvean/sparse_solver.h"

#include <cholmod.h>

#include <algorithm>
#include <cstring>
#include <mutex>

#include "brvean/errors.h"
#include "brvean/thread_pool.h"

namespace brvean {

struct SparseSpdSolver::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  cholmod_dense* x = nullptr;  // solve2 workspaces, kept between calls
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
  int n = 0;
  bool ok = false;
  std::mutex mutex;  // solves may come from several threads (a shared factor)

  Impl() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Impl() {
    release();
    cholmod_finish(&common);
  }
  void release() {
    if (factor) cholmod_free_factor(&factor, &common);
    if (x) cholmod_free_dense(&x, &common);
    if (y) cholmod_free_dense(&y, &common);
    if (e) cholmod_free_dense(&e, &common);
  }
  // A dense view of caller memory (no copy).
  static cholmod_dense View(const double* data, int rows, int cols) {
    cholmod_dense d;
    std::memset(&d, 0, sizeof d);
    d.nrow = rows;
    d.ncol = cols;
    d.nzmax = static_cast<size_t>(rows) * cols;
    d.d = rows;
    d.x = const_cast<double*>(data);
    d.xtype = CHOLMOD_REAL;
    d.dtype = CHOLMOD_DOUBLE;
    return d;
  }
  void solve_into(const double* b, double* out, int cols) {
    if (cols > 1) return solve_block(b, out, cols);
    std::lock_guard<std::mutex> lock(mutex);
    cholmod_dense rhs = View(b, n, 1);
    const int status = cholmod_solve2(CHOLMOD_A, factor, &rhs, nullptr, &x, nullptr, &y, &e, &common);
    BRVEAN_CHECK(status == 1 && x, "CHOLMOD solve failed");
    std::memcpy(out, x->x, sizeof(double) * static_cast<size_t>(n));
  }
  // Several columns: with a Common of the call's own (CHOLMOD's rule: one
  // per thread; the factor is only read), so that blocks of columns may be
  // solved on several threads at once. Each column's arithmetic is the same
  // whatever block it is solved in.
  void solve_block(const double* b, double* out, int cols) const {
    cholmod_common local;
    cholmod_start(&local);
    local.print = 0;
    local.error_handler = nullptr;
    cholmod_dense rhs = View(b, n, cols);
    cholmod_dense* x_local = nullptr;
    cholmod_dense* y_local = nullptr;
    cholmod_dense* e_local = nullptr;
    const int status =
        cholmod_solve2(CHOLMOD_A, factor, &rhs, nullptr, &x_local, nullptr, &y_local, &e_local, &local);
    const bool ok = status == 1 && x_local;
    if (ok) std::memcpy(out, x_local->x, sizeof(double) * static_cast<size_t>(n) * cols);
    cholmod_free_dense(&x_local, &local);
    cholmod_free_dense(&y_local, &local);
    cholmod_free_dense(&e_local, &local);
    cholmod_finish(&local);
    BRVEAN_CHECK(ok, "CHOLMOD solve failed");
  }
};

SparseSpdSolver::SparseSpdSolver() : impl_(std::make_unique<Impl>()) {}
SparseSpdSolver::~SparseSpdSolver() = default;

bool SparseSpdSolver::factor(const SparseMatrix& a_in) {
  Impl& s = *impl_;
  s.release();
  s.ok = false;
  SparseMatrix a = a_in;
  a.makeCompressed();
  s.n = static_cast<int>(a.rows());
  cholmod_sparse m;
  std::memset(&m, 0, sizeof m);
  m.nrow = a.rows();
  m.ncol = a.cols();
  m.nzmax = a.nonZeros();
  m.p = a.outerIndexPtr();
  m.i = a.innerIndexPtr();
  m.x = a.valuePtr();
  m.stype = -1;  // symmetric, lower triangle used
  m.itype = CHOLMOD_INT;
  m.xtype = CHOLMOD_REAL;
  m.dtype = CHOLMOD_DOUBLE;
  m.sorted = 1;
  m.packed = 1;
  s.common.supernodal = s.n <= 20000 ? CHOLMOD_SIMPLICIAL : CHOLMOD_AUTO;
  s.factor = cholmod_analyze(&m, &s.common);
  if (!s.factor) return false;
  cholmod_factorize(&m, s.factor, &s.common);
  s.ok = s.common.status == CHOLMOD_OK && s.factor->minor == s.factor->n;
  return s.ok;
}

Vector SparseSpdSolver::solve(const Vector& b) const {
  BRVEAN_CHECK(impl_->ok, "solve before a successful factorization");
  Vector x(b.size());
  impl_->solve_into(b.data(), x.data(), 1);
  return x;
}

Matrix SparseSpdSolver::solve(const Matrix& b) const {
  BRVEAN_CHECK(impl_->ok, "solve before a successful factorization");
  Matrix x(b.rows(), b.cols());
  if (b.cols() > 0) impl_->solve_into(b.data(), x.data(), static_cast<int>(b.cols()));
  return x;
}

void SparseSpdSolver::solve(const double* b, double* x) const {
  BRVEAN_CHECK(impl_->ok, "solve before a successful factorization");
  impl_->solve_into(b, x, 1);
}

// Measured on Ma Tau Wai 56 x 20 (224 columns): 0.29 s in one block, 0.18 s
// in blocks of 8 on one thread, 0.09 s on two; on 84 x 30 (336): 1.0, 0.7,
// 0.4 s.
Matrix SparseSpdSolver::solve_unit_columns(const std::vector<int>& rows) const {
  BRVEAN_CHECK(impl_->ok, "solve before a successful factorization");
  const int n = impl_->n, nw = static_cast<int>(rows.size());
  Matrix x(n, nw);
  constexpr int kColumns = 8;
  const int blocks = (nw + kColumns - 1) / kColumns;
  ParallelFor(static_cast<size_t>(blocks), HardwareThreads(), [&](size_t b) {
    const int j0 = static_cast<int>(b) * kColumns, j1 = std::min(nw, j0 + kColumns);
    Matrix unit = Matrix::Zero(n, j1 - j0);
    for (int j = j0; j < j1; ++j) unit(rows[j], j - j0) = 1.0;
    impl_->solve_into(unit.data(), x.col(j0).data(), j1 - j0);
  });
  return x;
}

int SparseSpdSolver::rows() const { return impl_->n; }

}  // namespace brvean
