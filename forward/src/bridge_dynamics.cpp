// Full-FE and modal Newmark operators for the bridge. See bridge_dynamics.h.
#include "bridge_dynamics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "brvean/interaction_solver.h"
#include "brvean/errors.h"

namespace brvean {
namespace {

// y = M x1 + K x2 for symmetric M and K in one pass over the union of their
// patterns (one index read for two products; each row's sum gathered, no
// scatter: column j of a symmetric matrix is its row j).
class PairedSymmetricProduct {
 public:
  PairedSymmetricProduct() = default;
  PairedSymmetricProduct(const SparseMatrix& m, const SparseMatrix& k) {
    const int n = static_cast<int>(m.cols());
    start_.assign(1, 0);
    for (int j = 0; j < n; ++j) {
      SparseMatrix::InnerIterator a(m, j), b(k, j);
      while (a || b) {
        const int ia = a ? static_cast<int>(a.row()) : n, ib = b ? static_cast<int>(b.row()) : n;
        const int i = std::min(ia, ib);
        index_.push_back(i);
        m_.push_back(ia == i ? a.value() : 0.0);
        k_.push_back(ib == i ? b.value() : 0.0);
        if (ia == i) ++a;
        if (ib == i) ++b;
      }
      start_.push_back(static_cast<int>(index_.size()));
    }
  }
  void apply(const Vector& x1, const Vector& x2, Vector& y) const {
    const int n = static_cast<int>(start_.size()) - 1;
    // Four partial sums: one running sum is a chain of dependent additions
    // (its latency, not the memory, set the pace: 60 us of the Ma Tau Wai
    // step's 190).
    for (int j = 0; j < n; ++j) {
      double s[4] = {0, 0, 0, 0};
      int p = start_[j];
      const int end = start_[j + 1];
      for (; p + 3 < end; p += 4)
        for (int q = 0; q < 4; ++q) s[q] += m_[p + q] * x1(index_[p + q]) + k_[p + q] * x2(index_[p + q]);
      for (; p < end; ++p) s[0] += m_[p] * x1(index_[p]) + k_[p] * x2(index_[p]);
      y(j) = (s[0] + s[1]) + (s[2] + s[3]);
    }
  }

 private:
  std::vector<int> start_, index_;
  std::vector<double> m_, k_;
};

// g_jl = sum over the two sites' W entries of val_j val_l flex(w_j, w_l).
void SiteFlexibility(const std::vector<const WheelSite*>& sites, const Matrix& flex,
                     Eigen::Ref<Matrix> g) {
  const int n = static_cast<int>(sites.size());
  for (int j = 0; j < n; ++j) {
    for (int l = 0; l < n; ++l) {
      double s = 0;
      if (sites[j]->on_bridge && sites[l]->on_bridge)
        for (size_t a = 0; a < sites[j]->w.size(); ++a)
          for (size_t b = 0; b < sites[l]->w.size(); ++b)
            s += sites[j]->val[a] * sites[l]->val[b] * flex(sites[j]->w[a], sites[l]->w[b]);
      g(j, l) = s;
    }
  }
}

class FullDynamics : public BridgeDynamics {
 public:
  explicit FullDynamics(const DynamicsSetup& s) : c_(s.newmark), outputs_(s.outputs), w_(s.w_dofs) {
    const BridgeModel& model = *s.model;
    const SparseMatrix& m = model.mass();
    const SparseMatrix& k = model.stiffness();
    alpha_ = s.damping.alpha;
    beta_r_ = s.damping.beta;
    const SparseMatrix k_eff = (1 + c_.a1 * beta_r_) * k + (c_.a0 + c_.a1 * alpha_) * m;
    if (!solver_.factor(k_eff))
      throw RunError("effective stiffness is not positive definite (check supports)");
    const int n = model.dof_count();
    const int nw = static_cast<int>(w_.size());
    h_ = solver_.solve_unit_columns(w_);  // K_eff^-1 E_W
    flex_.resize(nw, nw);
    for (int j = 0; j < nw; ++j) flex_.row(j) = h_.row(w_[j]);
    d_ = Vector::Zero(n);
    v_ = Vector::Zero(n);
    a_ = Vector::Zero(n);
    d_hist_ = Vector::Zero(n);
    work_ = Vector::Zero(n);
    rhs_ = Vector::Zero(n);
    work2_ = Vector::Zero(n);
    mk_ = PairedSymmetricProduct(m, k);
  }

  void predict(const std::vector<const WheelSite*>& sites, Eigen::Ref<Vector> b_hist,
               Eigen::Ref<Matrix> g) override {
    // Eq. (19) without this step's wheel forces, C = alpha M + beta K, in
    // increments: K_eff (d_new - d) = F + M w1 + K w2 with
    // w1 = (a2 + alpha a4) v + (a3 + alpha a5) a, w2 = beta (a4 v + a5 a) - d
    // (Eq. (19) minus K_eff d), M and K applied in one pass. The total
    // form's r = M (a0 d + ...) is ~a0 / w1^2 (10^4) times the wheel forces
    // and its rounding acts as a force error every step: 1.05e-9 of the peak
    // deflection after 10^5 steps against a long-double reference, 1.2e-12
    // in increments (test Dynamics.FullStepWithoutDrift, which also shows why
    // r is not carried from step to step to save a product).
    work_ = (c_.a2 + alpha_ * c_.a4) * v_ + (c_.a3 + alpha_ * c_.a5) * a_;
    work2_ = beta_r_ * (c_.a4 * v_ + c_.a5 * a_) - d_;
    mk_.apply(work_, work2_, rhs_);
    solver_.solve(rhs_.data(), d_hist_.data());
    d_hist_ += d_;
    for (size_t j = 0; j < sites.size(); ++j) {
      double b = 0;
      if (sites[j]->on_bridge)
        for (size_t a = 0; a < sites[j]->w.size(); ++a) b += sites[j]->val[a] * d_hist_(w_[sites[j]->w[a]]);
      b_hist(j) = b;
    }
    SiteFlexibility(sites, flex_, g);
  }

  void commit(const std::vector<const WheelSite*>& sites, const Eigen::Ref<const Vector>& p) override {
    for (size_t j = 0; j < sites.size(); ++j) {
      if (!sites[j]->on_bridge || p(j) == 0.0) continue;
      for (size_t a = 0; a < sites[j]->w.size(); ++a)
        d_hist_.noalias() += (p(j) * sites[j]->val[a]) * h_.col(sites[j]->w[a]);
    }
    // Eqs. (23), (24).
    work_ = c_.a0 * (d_hist_ - d_) - c_.a2 * v_ - c_.a3 * a_;  // new acceleration
    v_ += c_.a6 * a_ + c_.a7 * work_;
    a_ = work_;
    d_ = d_hist_;
  }

  void outputs(Eigen::Ref<Vector> values) const override {
    for (size_t o = 0; o < outputs_->size(); ++o) {
      const ResponseFunctional& f = (*outputs_)[o].functional;
      values(o) = f.row.dot(d_);
      if (f.reads_motion()) values(o) += f.row_velocity.dot(v_) + f.row_acceleration.dot(a_);
    }
  }

 private:
  NewmarkConstants c_;
  const std::vector<CompiledOutput>* outputs_;
  std::vector<int> w_;
  double alpha_ = 0, beta_r_ = 0;
  SparseSpdSolver solver_;
  Matrix h_, flex_;
  PairedSymmetricProduct mk_;
  Vector d_, v_, a_, d_hist_, work_, work2_, rhs_;
};

class ModalDynamics : public BridgeDynamics {
 public:
  explicit ModalDynamics(const DynamicsSetup& s) : c_(s.newmark) {
    const int m = s.mode_count;
    BRVEAN_CHECK(s.modes && s.modes->omega.size() >= m, "not enough modes");
    const int nw = static_cast<int>(s.w_dofs.size());
    const int nout = static_cast<int>(s.outputs->size());
    omega_ = s.modes->omega.head(m);
    phi_w_.resize(nw, m);
    for (int j = 0; j < nw; ++j) phi_w_.row(j) = s.modes->shapes.row(s.w_dofs[j]).head(m);
    phi_w_t_ = phi_w_.transpose();  // a W dof's modal row contiguous (predict's sums)
    two_zeta_omega_.resize(m);
    for (int k = 0; k < m; ++k) {
      const double w = omega_(k);
      two_zeta_omega_(k) = s.damping.alpha + s.damping.beta * w * w;  // 2 zeta_k w_k
    }
    oscillators_ = ModalNewmark(s.newmark, omega_, two_zeta_omega_);
    k_hat_ = oscillators_.effective_stiffness();
    out_modal_.resize(nout, m);
    for (int o = 0; o < nout; ++o)
      for (int k = 0; k < m; ++k)
        out_modal_(o, k) = (*s.outputs)[o].functional.row.dot(s.modes->shapes.col(k));
    // Outputs that read the velocity and acceleration (accelerations, support
    // reactions): from the retained modes (the truncated modes respond
    // quasi-statically, their velocity and acceleration are neglected).
    for (int o = 0; o < nout; ++o) motion_ = motion_ || (*s.outputs)[o].functional.reads_motion();
    if (motion_) {
      out_velocity_.resize(nout, m);
      out_acceleration_.resize(nout, m);
      for (int o = 0; o < nout; ++o)
        for (int k = 0; k < m; ++k) {
          const ResponseFunctional& f = (*s.outputs)[o].functional;
          out_velocity_(o, k) = f.row_velocity.dot(s.modes->shapes.col(k));
          out_acceleration_(o, k) = f.row_acceleration.dot(s.modes->shapes.col(k));
        }
    }
    // Quasi-static response of the truncated modes on W and at the outputs:
    // K^-1 - Phi W^-2 Phi^T restricted to W (mode-acceleration method).
    residual_w_ = Matrix::Zero(nw, nw);
    residual_out_ = Matrix::Zero(nout, nw);
    if (s.static_correction) {
      const Matrix scaled = phi_w_ * omega_.cwiseInverse().cwiseAbs2().asDiagonal();
      residual_w_ = s.static_flexibility->at_w;
      residual_w_ -= scaled * phi_w_.transpose();
      residual_out_ = s.static_flexibility->at_outputs;
      residual_out_ -= out_modal_ * omega_.cwiseInverse().cwiseAbs2().asDiagonal() * phi_w_.transpose();
    }
    q_ = Vector::Zero(m);
    qd_ = Vector::Zero(m);
    qdd_ = Vector::Zero(m);
    q_hist_ = Vector::Zero(m);
    q_new_ = Vector::Zero(m);
    qdd_new_ = Vector::Zero(m);
    load_w_ = Vector::Zero(nw);
    static_correction_ = s.static_correction;
    site_modal_.resize(m, s.max_sites);
    site_residual_.resize(s.max_sites, s.max_sites);
    loaded_w_.reserve(64);
  }

  void predict(const std::vector<const WheelSite*>& sites, Eigen::Ref<Vector> b_hist,
               Eigen::Ref<Matrix> g) override {
    oscillators_.history(q_, qd_, qdd_, q_hist_);
    const int ns = static_cast<int>(sites.size());
    BRVEAN_CHECK(ns <= site_modal_.cols(), "more wheel sites than set up for");
    for (int j = 0; j < ns; ++j) {
      site_modal_.col(j).setZero();
      if (sites[j]->on_bridge)
        for (size_t a = 0; a < sites[j]->w.size(); ++a)
          site_modal_.col(j) += sites[j]->val[a] * phi_w_t_.col(sites[j]->w[a]);
      b_hist(j) = site_modal_.col(j).dot(q_hist_);
    }
    // g is symmetric to the bit ((a b) / k = (b a) / k, the same sum): one triangle, mirrored.
    for (int j = 0; j < ns; ++j)
      for (int l = j; l < ns; ++l)
        g(l, j) = g(j, l) = site_modal_.col(j).cwiseProduct(site_modal_.col(l)).cwiseQuotient(k_hat_).sum();
    if (static_correction_) {  // static residual flexibility between the sites
      auto add = site_residual_.topLeftCorner(ns, ns);
      SiteFlexibility(sites, residual_w_, add);
      g += add;
    }
  }

  void commit(const std::vector<const WheelSite*>& sites, const Eigen::Ref<const Vector>& p) override {
    const int ns = static_cast<int>(sites.size());
    q_new_ = q_hist_;
    for (int i : loaded_w_) load_w_(i) = 0.0;
    loaded_w_.clear();
    for (int j = 0; j < ns; ++j) {
      if (!sites[j]->on_bridge) continue;
      q_new_ += p(j) * site_modal_.col(j).cwiseQuotient(k_hat_);
      for (size_t a = 0; a < sites[j]->w.size(); ++a) {
        const int i = sites[j]->w[a];
        if (std::find(loaded_w_.begin(), loaded_w_.end(), i) == loaded_w_.end()) loaded_w_.push_back(i);
        load_w_(i) += p(j) * sites[j]->val[a];
      }
    }
    std::sort(loaded_w_.begin(), loaded_w_.end());
    oscillators_.commit(q_new_, q_, qd_, qdd_, qdd_new_);
  }

  void outputs(Eigen::Ref<Vector> values) const override {
    // The truncated modes' quasi-static part from the few W dofs loaded,
    // with the bits of the dense residual_out_ * load_w_ over all of W.
    values.noalias() = out_modal_ * q_;
    if (static_correction_) AddNonzeroColumns(residual_out_, loaded_w_, load_w_, values);
    if (motion_) values += out_velocity_ * qd_ + out_acceleration_ * qdd_;
  }

  bool supports_tangent() const override { return true; }
  void tangent_reset(int columns) override {
    const int m = static_cast<int>(omega_.size());
    for (Matrix* x : {&tq_, &tqd_, &tqdd_, &tq_hist_, &tq_new_}) x->setZero(m, columns);
    t_out_.setZero(out_modal_.rows(), columns);
    site_out_.setZero(out_modal_.rows());
    inv_k_hat_ = k_hat_.cwiseInverse();
    site_col_.setZero(m);
  }
  // Only the first db_hist.cols() / dp.cols() columns are advanced: the
  // caller passes the columns the road has excited so far (the others are
  // zero and stay zero).
  void tangent_predict(const std::vector<const WheelSite*>& sites, Eigen::Ref<Matrix> db_hist) override {
    const int nc = static_cast<int>(db_hist.cols());
    auto hist = tq_hist_.leftCols(nc);
    const auto q = tq_.leftCols(nc).array(), qd = tqd_.leftCols(nc).array(), qdd = tqdd_.leftCols(nc).array();
    hist.array() = ((c_.a0 * q + c_.a2 * qd + c_.a3 * qdd) +
                    (c_.a1 * q + c_.a4 * qd + c_.a5 * qdd).colwise() * two_zeta_omega_.array())
                       .colwise() *
                   inv_k_hat_.array();
    const int ns = static_cast<int>(sites.size());
    for (int j = 0; j < ns; ++j) db_hist.row(j).noalias() = site_modal_.col(j).transpose() * hist;
  }
  void tangent_commit(const std::vector<const WheelSite*>& sites, const Eigen::Ref<const Matrix>& dp) override {
    const int ns = static_cast<int>(sites.size()), nc = static_cast<int>(dp.cols());
    auto q = tq_.leftCols(nc), qd = tqd_.leftCols(nc), qdd = tqdd_.leftCols(nc), hist = tq_hist_.leftCols(nc),
         q_new = tq_new_.leftCols(nc), out = t_out_.leftCols(nc);
    q_new = hist;
    out.setZero();
    for (int j = 0; j < ns; ++j) {
      if (!sites[j]->on_bridge) continue;
      site_col_ = site_modal_.col(j).cwiseProduct(inv_k_hat_);
      q_new.noalias() += site_col_ * dp.row(j);
      // Quasi-static part of the truncated modes at the outputs.
      if (static_correction_) {
        site_out_.setZero();
        for (size_t a = 0; a < sites[j]->w.size(); ++a)
          site_out_ += sites[j]->val[a] * residual_out_.col(sites[j]->w[a]);
        out.noalias() += site_out_ * dp.row(j);
      }
    }
    // q'' = a0 (q_new - q) - a2 q' - a3 q''; q' += a6 q'' + a7 q''_new.
    hist = c_.a0 * (q_new - q) - c_.a2 * qd - c_.a3 * qdd;  // reused as q''_new
    qd += c_.a6 * qdd + c_.a7 * hist;
    qdd = hist;
    q = q_new;
    out.noalias() += out_modal_ * q;
    if (motion_) {
      out.noalias() += out_velocity_ * qd;
      out.noalias() += out_acceleration_ * qdd;
    }
  }
  void tangent_outputs(Eigen::Ref<Matrix> values) const override { values = t_out_.leftCols(values.cols()); }

 private:
  NewmarkConstants c_;
  ModalNewmark oscillators_;
  Vector omega_, k_hat_, two_zeta_omega_;
  Matrix phi_w_, phi_w_t_, out_modal_, residual_w_, residual_out_, site_modal_, site_residual_;
  Matrix out_velocity_, out_acceleration_;  // outputs x modes, when an output reads the motion
  bool motion_ = false;
  Vector q_, qd_, qdd_, q_hist_, q_new_, qdd_new_, load_w_;
  std::vector<int> loaded_w_;  // the W dofs load_w_ holds nonzeros at (this step's sites)
  Matrix tq_, tqd_, tqdd_, tq_hist_, tq_new_, t_out_;  // tangent-linear state (modes x columns)
  Vector site_out_, site_col_, inv_k_hat_;
  bool static_correction_ = true;
};

}  // namespace

std::unique_ptr<BridgeDynamics> MakeFullDynamics(const DynamicsSetup& s) {
  return std::make_unique<FullDynamics>(s);
}
std::unique_ptr<BridgeDynamics> MakeModalDynamics(const DynamicsSetup& s) {
  return std::make_unique<ModalDynamics>(s);
}

}  // namespace brvean
