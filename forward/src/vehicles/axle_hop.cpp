// Axle hop for the rigid-body trucks: each wheel's unsprung mass m on its own
// vertical dof z_a between the tyre and the suspension. See rigid_truck.h and
// docs/vehicle.md ("Axle hop").
//
// Downward positive, about static equilibrium, per wheel i with body node
// z_b = A q:
//   suspension compression d = z_b - z_a, force S = S_st + L(d) + c_s d'
//     (L: the leaf's hysteretic law, stick slope kLeafStick k_s, skeleton
//     k_s, friction band mu S_st; S >= 0)
//   tyre compression e = z_a - u, force P = max(0, P_st + k_t e + c_t e')
//   body   M_b q'' = -A^T (S - S_st) + g_a a_long
//   axle   m z_a'' = (S - S_st) - (P - P_st)
// with S_st = P_st - m g (the leaf carries the sprung share). Newmark on
// x = (q, z_a): x'' = a0 (x - x*), x' = x'* + a1 (x - x*); each step's state is
// found by Newton on the residual of the equations above (the laws are
// piecewise linear: exact once the branches settle). The contact rate is the
// road's exact rate plus the bridge's part by BDF2, as the damped units do.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/rigid_truck.h"

namespace brvean {

template <int M>
void RigidBodyVehicle<M>::hop_setup() {
  BRVEAN_CHECK(static_cast<int>(hop_.size()) == n_, "axle hop: one wheel per unit");
  body_mass_ = mass_;
  for (int i = 0; i < n_; ++i) body_mass_ -= hop_[i].m * a_.row(i).transpose() * a_.row(i);
  const int ns = M + n_;
  for (State* v : {&x_, &xd_, &xdd_, &x_pred_, &xd_pred_, &x_trial_}) v->setZero(ns);
  hop_p_ = p_static_;
  for (WheelVector* v : {&hop_tyre_slope_, &hop_leaf_slope_, &hop_rate_base_, &hop_e_}) v->setZero(n_);
}

template <int M>
void RigidBodyVehicle<M>::hop_predict() {
  x_pred_ = x_ + nm_.dt * xd_ + c_.predict_d * xdd_;
  xd_pred_ = xd_ + c_.a6 * xdd_;
  x_trial_ = x_pred_ + c_.correct_d * xdd_;  // the last acceleration held: a close start
  // u' = r' + w_part + ku (u - r): its part that does not depend on the trial u.
  const double ku = steps_ == 0 ? 1 / nm_.dt : 3 / (2 * nm_.dt);
  for (int i = 0; i < n_; ++i) {
    const double w_part = steps_ == 0 ? -w_(i) / nm_.dt : (-4 * w_(i) + w_previous_(i)) / (2 * nm_.dt);
    hop_rate_base_(i) = road_rate_(i) + w_part - ku * road_(i);
  }
}

template <int M>
void RigidBodyVehicle<M>::hop_solve(const Eigen::Ref<const Eigen::VectorXd>& u) {
  const int ns = M + n_;
  const double ku = steps_ == 0 ? 1 / nm_.dt : 3 / (2 * nm_.dt);
  const double tolerance = 1e-10 * p_static_.maxCoeff();
  State r(ns);
  for (int it = 0; it < 60; ++it) {
    const State xdd = c_.a0 * (x_trial_ - x_pred_);
    const State xd = xd_pred_ + c_.a7 * xdd;
    const Coordinates q = x_trial_.head(M), qd = xd.head(M);
    const WheelVector zb = a_ * q, zbd = a_ * qd;
    WheelVector s_dyn(n_);
    for (int i = 0; i < n_; ++i) {
      const HopWheel& w = hop_[i];
      const double za = x_trial_(M + i), zad = xd(M + i);
      const TireSuspensionUnit::Trial leaf = w.leaf.trial(zb(i) - za);
      s_dyn(i) = leaf.force + w.c_s * (zbd(i) - zad) - w.s_static;
      hop_leaf_slope_(i) = leaf.slope + w.c_s * c_.a1;
      const double e = za - u(i), ed = zad - (hop_rate_base_(i) + ku * u(i));
      const double p = w.p_static + w.k_t * e + w.c_t * ed;
      hop_p_(i) = std::max(0.0, p);
      hop_tyre_slope_(i) = p > 0 ? w.k_t + w.c_t * c_.a1 : 0.0;
      hop_e_(i) = e;
    }
    r.head(M) = body_mass_ * xdd.head(M) + a_.transpose() * s_dyn - accel_force_ * acceleration_;
    for (int i = 0; i < n_; ++i) r(M + i) = hop_[i].m * xdd(M + i) - s_dyn(i) + (hop_p_(i) - hop_[i].p_static);
    // The Jacobian on the current branches.
    hop_jacobian_.setZero(ns, ns);
    hop_jacobian_.topLeftCorner(M, M) = c_.a0 * body_mass_ + a_.transpose() * hop_leaf_slope_.asDiagonal() * a_;
    for (int i = 0; i < n_; ++i) {
      hop_jacobian_.block(0, M + i, M, 1) = -hop_leaf_slope_(i) * a_.row(i).transpose();
      hop_jacobian_.block(M + i, 0, 1, M) = -hop_leaf_slope_(i) * a_.row(i);
      hop_jacobian_(M + i, M + i) = c_.a0 * hop_[i].m + hop_leaf_slope_(i) + hop_tyre_slope_(i);
    }
    if (it > 0 && r.cwiseAbs().maxCoeff() <= tolerance) break;
    hop_lu_.compute(hop_jacobian_);
    x_trial_ -= hop_lu_.solve(r);
  }
  hop_lu_.compute(hop_jacobian_);  // at the solution's branches (dP/du)
}

template <int M>
void RigidBodyVehicle<M>::hop_forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
                                     Eigen::Ref<Eigen::MatrixXd> dp_du) {
  hop_solve(u);
  p = hop_p_;
  // R(x, u) = 0: dx/du = -J^-1 dR/du, where u enters only the tyres:
  // dP_i/du_i = -(k_t + c_t ku) in contact (dR_a,i/du_i the same). Then
  // dP/du = diag(tyre slope) dz_a/du + the direct part.
  const int ns = M + n_;
  const double ku = steps_ == 0 ? 1 / nm_.dt : 3 / (2 * nm_.dt);
  StateMatrix dr_du = StateMatrix::Zero(ns, n_);
  WheelVector direct(n_);
  for (int i = 0; i < n_; ++i) {
    direct(i) = hop_tyre_slope_(i) > 0 ? -(hop_[i].k_t + hop_[i].c_t * ku) : 0.0;
    dr_du(M + i, i) = direct(i);
  }
  const StateMatrix dx_du = -hop_lu_.solve(dr_du);
  dp_du = hop_tyre_slope_.asDiagonal() * dx_du.bottomRows(n_);
  dp_du.diagonal() += direct;
}

template <int M>
void RigidBodyVehicle<M>::hop_commit(const Eigen::Ref<const Eigen::VectorXd>& u) {
  hop_solve(u);
  xdd_ = c_.a0 * (x_trial_ - x_pred_);
  x_ = x_trial_;
  xd_ = xd_pred_ + c_.a7 * xdd_;
  q_ = x_.head(M);
  qdot_ = xd_.head(M);
  qddot_ = xdd_.head(M);
  const WheelVector zb = a_ * q_;
  if (hop_tangent_) {
    hop_commit_jacobian_ = hop_jacobian_;  // at the solution's branches (hop_solve)
    for (int i = 0; i < n_; ++i) hop_branch_[i] = hop_[i].leaf.branch(zb(i) - x_(M + i));
  }
  for (int i = 0; i < n_; ++i) hop_[i].leaf.commit(zb(i) - x_(M + i));
  w_previous_ = w_;
  w_ = u - road_;
  ++steps_;
}

template <int M>
double RigidBodyVehicle<M>::hop_energy() const {
  double e = 0.5 * xd_.head(M).dot(body_mass_ * xd_.head(M));
  for (int i = 0; i < n_; ++i) {
    const HopWheel& w = hop_[i];
    const double d = w.leaf.deformation();
    e += 0.5 * w.m * xd_(M + i) * xd_(M + i) + 0.5 * w.leaf.series_stiffness() * d * d;
    if (hop_p_(i) > 0) e += 0.5 * w.k_t * hop_e_(i) * hop_e_(i);
  }
  return e;
}

// The tangent-linear model of the step above, along the committed run, for
// sensitivities d/dθ (θ: the road's knot elevations). With g = dx'* - a1 dx*
// (so dx' = a1 dx + g, dx'' = a0 (dx - dx*)), a wheel's leaf on its committed
// branch dL = l dd + e_L (l: the stick or skeleton slope or 0; e_L = dL_c -
// l_stick dd_c on the stick line through the committed point, else 0) and
// dd = A_i dq - dz_a,i, the linearised residual is J dx = b0 + B du with J
// the step's Newton Jacobian (slopes S = l + c_s a1, T = k_t + c_t a1 in
// contact) and, with s_i = e_L,i + c_s (A_i g_q - g_a,i) and the contact
// rate's part that does not depend on u, dρ = dr' + dw_part - ku dr,
//   body rows   M_b a0 dq*   - A^T s
//   axle row i  m a0 dz_a,i* + s_i - c_t (g_a,i - dρ_i)     (c_t: in contact)
//   B(M + i, i) = k_t + c_t ku                               (in contact).
// The tyre force dP_i = T_i dz_a,i + c_t (g_a,i - dρ_i) - (k_t + c_t ku) du_i
// gives dv and cv; tangent_commit advances with the coupled du.
template <int M>
void RigidBodyVehicle<M>::hop_tangent_reset(int columns) {
  const int ns = M + n_;
  for (Eigen::MatrixXd* m : {&hop_tx_, &hop_txd_, &hop_txdd_, &hop_tx_pred_, &hop_txd_pred_, &hop_t0_})
    m->setZero(ns, columns);
  for (Eigen::MatrixXd* m : {&hop_tf_, &hop_tp_, &hop_tw_, &hop_tw_prev_, &hop_troad_, &hop_trate_})
    m->setZero(n_, columns);
  hop_tu_.setZero(ns, n_);
  hop_branch_.assign(n_, TireSuspensionUnit::Branch::kStick);
  hop_commit_jacobian_ = hop_jacobian_;
  hop_tangent_ = true;
}

template <int M>
void RigidBodyVehicle<M>::hop_tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv) {
  BRVEAN_CHECK(hop_tangent_ && steps_ > 0, "axle hop tangent: after tangent_reset and a committed step");
  using B = TireSuspensionUnit::Branch;
  const int nc = static_cast<int>(cv.cols()), ns = M + n_;
  auto xp = hop_tx_pred_.leftCols(nc), xdp = hop_txd_pred_.leftCols(nc), x0 = hop_t0_.leftCols(nc);
  xp.noalias() = hop_tx_.leftCols(nc) + nm_.dt * hop_txd_.leftCols(nc) + c_.predict_d * hop_txdd_.leftCols(nc);
  xdp.noalias() = hop_txd_.leftCols(nc) + c_.a6 * hop_txdd_.leftCols(nc);
  const Eigen::MatrixXd g = xdp - c_.a1 * xp;
  // The committed step was the first when steps_ is now 1 (backward Euler).
  const bool first = steps_ == 1;
  const double ku = first ? 1 / nm_.dt : 3 / (2 * nm_.dt);
  const auto w = hop_tw_.leftCols(nc), w_prev = hop_tw_prev_.leftCols(nc);
  Eigen::MatrixXd rho = hop_trate_.leftCols(nc) - ku * hop_troad_.leftCols(nc);
  if (first) rho -= w / nm_.dt;
  else rho += (-4 * w + w_prev) / (2 * nm_.dt);
  Eigen::MatrixXd s(n_, nc);
  for (int i = 0; i < n_; ++i) {
    s.row(i) = hop_[i].c_s * (a_.row(i) * g.topRows(M) - g.row(M + i));
    if (hop_branch_[i] == B::kStick)
      s.row(i) += hop_tp_.row(i).head(nc) - hop_[i].leaf.tire_stiffness() * hop_tf_.row(i).head(nc);
  }
  x0.topRows(M).noalias() = c_.a0 * body_mass_ * xp.topRows(M) - a_.transpose() * s;
  StateMatrix bu = StateMatrix::Zero(ns, n_);
  WheelVector direct = WheelVector::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    const bool contact = hop_tyre_slope_(i) > 0;
    x0.row(M + i) = c_.a0 * hop_[i].m * xp.row(M + i) + s.row(i);
    if (!contact) continue;
    x0.row(M + i) -= hop_[i].c_t * (g.row(M + i) - rho.row(i));
    direct(i) = hop_[i].k_t + hop_[i].c_t * ku;
    bu(M + i, i) = direct(i);
  }
  const Eigen::PartialPivLU<StateMatrix> lu(hop_commit_jacobian_);
  x0 = lu.solve(x0);
  hop_tu_ = lu.solve(bu);
  dv = hop_tyre_slope_.asDiagonal() * hop_tu_.bottomRows(n_);
  dv.diagonal() -= direct;
  cv.noalias() = hop_tyre_slope_.asDiagonal() * x0.bottomRows(n_);
  for (int i = 0; i < n_; ++i)
    if (hop_tyre_slope_(i) > 0) cv.row(i) += hop_[i].c_t * (g.row(M + i) - rho.row(i));
}

template <int M>
void RigidBodyVehicle<M>::hop_tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& du) {
  using B = TireSuspensionUnit::Branch;
  const int nc = static_cast<int>(du.cols());
  auto x = hop_tx_.leftCols(nc), xd = hop_txd_.leftCols(nc), xdd = hop_txdd_.leftCols(nc);
  x.noalias() = hop_t0_.leftCols(nc) + hop_tu_ * du;
  xdd = c_.a0 * (x - hop_tx_pred_.leftCols(nc));
  xd = hop_txd_pred_.leftCols(nc) + c_.a7 * xdd;
  for (int i = 0; i < n_; ++i) {
    const TireSuspensionUnit& leaf = hop_[i].leaf;
    auto f = hop_tf_.row(i).head(nc);
    auto p = hop_tp_.row(i).head(nc);
    const Eigen::RowVectorXd dd = a_.row(i) * x.topRows(M) - x.row(M + i);
    switch (hop_branch_[i]) {
      case B::kStick:
        p += leaf.tire_stiffness() * (dd - f);
        f = dd;
        break;
      case B::kSkeleton:
        f = dd;
        p = leaf.series_stiffness() * dd;
        break;
      case B::kAirborne:
        break;
      case B::kLiftOffStick:  // L_c + l_stick (d0 - d_c) = 0
        f -= p / leaf.tire_stiffness();
        p.setZero();
        break;
      case B::kLiftOffSkeleton:  // d0 fixed by the skeleton line
        f.setZero();
        p.setZero();
        break;
    }
  }
  hop_tw_prev_.leftCols(nc) = hop_tw_.leftCols(nc);
  hop_tw_.leftCols(nc) = du - hop_troad_.leftCols(nc);
}

template void RigidBodyVehicle<3>::hop_setup();
template void RigidBodyVehicle<3>::hop_predict();
template void RigidBodyVehicle<3>::hop_solve(const Eigen::Ref<const Eigen::VectorXd>&);
template void RigidBodyVehicle<3>::hop_forces(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>,
                                              Eigen::Ref<Eigen::MatrixXd>);
template void RigidBodyVehicle<3>::hop_commit(const Eigen::Ref<const Eigen::VectorXd>&);
template double RigidBodyVehicle<3>::hop_energy() const;
template void RigidBodyVehicle<3>::hop_tangent_reset(int);
template void RigidBodyVehicle<3>::hop_tangent_forces(Eigen::Ref<Eigen::MatrixXd>, Eigen::Ref<Eigen::MatrixXd>);
template void RigidBodyVehicle<3>::hop_tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>&);
template void RigidBodyVehicle<4>::hop_setup();
template void RigidBodyVehicle<4>::hop_predict();
template void RigidBodyVehicle<4>::hop_solve(const Eigen::Ref<const Eigen::VectorXd>&);
template void RigidBodyVehicle<4>::hop_forces(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>,
                                              Eigen::Ref<Eigen::MatrixXd>);
template void RigidBodyVehicle<4>::hop_commit(const Eigen::Ref<const Eigen::VectorXd>&);
template double RigidBodyVehicle<4>::hop_energy() const;
template void RigidBodyVehicle<4>::hop_tangent_reset(int);
template void RigidBodyVehicle<4>::hop_tangent_forces(Eigen::Ref<Eigen::MatrixXd>, Eigen::Ref<Eigen::MatrixXd>);
template void RigidBodyVehicle<4>::hop_tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>&);

}  // namespace brvean
