// The rigid-body vehicles' dynamics, for any set of generalized coordinates.
// See rigid_truck.h and docs/vehicle.md.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/rigid_truck.h"

namespace brvean {

template <int M>
void RigidBodyVehicle<M>::add_unit(const RigidTruckParameters& t, size_t axle, double p_static, double dt) {
  const double ct = t.tire_damper(axle), cs = t.suspension_damper(axle);
  units_.emplace_back(t.tire_stiffness[axle] / 2, t.suspension_stiffness[axle] / 2, t.friction(axle), p_static);
  damped_units_.emplace_back(t.tire_stiffness[axle] / 2, t.suspension_stiffness[axle] / 2, t.friction(axle),
                             p_static, ct / 2, cs / 2, dt);
  damped_ = damped_ || ct > 0 || cs > 0;
  // The same wheel with its unsprung mass on its own (axle_hop): the leaf's
  // unit has the stick stiffness kLeafStick k_s and the skeleton slope k_s
  // (k_s' in series with the stick: k_s' = k_s kLeafStick / (kLeafStick - 1)).
  HopWheel w;
  const double ks = t.suspension_stiffness[axle] / 2;
  w.k_t = t.tire_stiffness[axle] / 2;
  w.c_t = ct / 2;
  w.c_s = cs / 2;
  w.m = t.unsprung_mass[axle] / 2;
  w.p_static = p_static;
  w.s_static = p_static - w.m * kGravity;
  w.leaf = TireSuspensionUnit(kLeafStick * ks, ks * kLeafStick / (kLeafStick - 1), t.friction(axle), w.s_static);
  hop_.push_back(w);
}

template <int M>
void RigidBodyVehicle<M>::add_wheel(const VehicleConfig& config, const BridgeConfig& bridge, int axle, double offset,
                                    double across, double force) {
  // On the road (StaticWheelLoads' convention): a backward vehicle's offsets
  // point to +x and its left wheels are at +y; the body's own coordinates
  // (a_) do not change.
  const bool beam = bridge.type == BridgeType::kBeam;
  const double cy = config.centreline_y.value_or(beam ? 0.0 : bridge.width / 2);
  const double sign = config.sign();
  WheelLoad w;
  w.axle = axle;
  w.side = across < 0 ? "left" : "right";
  w.offset = sign * offset;
  w.y = beam ? cy : cy + sign * across;
  w.force = force;
  wheels_.push_back(w);
}

template <int M>
void RigidBodyVehicle<M>::finish(const NewmarkParameters& nm) {
  nm_ = nm;
  c_ = NewmarkConstants(nm);
  n_ = static_cast<int>(a_.rows());
  BRVEAN_CHECK(n_ == static_cast<int>(units_.size()) && n_ == p_static_.size() && n_ <= kMaxWheels,
               "rigid-body vehicle: one unit per wheel");
  mass_inv_ = mass_.inverse();
  h_ = c_.correct_d * a_ * mass_inv_ * a_.transpose();
  if (!damped_) damped_units_.clear();
  q_.setZero();
  qdot_.setZero();
  qddot_.setZero();
  p_trial_ = p_static_;
  for (WheelVector* v : {&z_pred_, &slope_, &slope_u_, &f_, &r_, &step_, &branch_slope_, &road_, &road_rate_, &w_,
                         &w_previous_})
    v->setZero(n_);
  branch_.assign(n_, TireSuspensionUnit::Branch::kStick);
  if (axle_hop_) hop_setup();
  else hop_.clear();
}

template <int M>
void RigidBodyVehicle<M>::set_road(const Eigen::Ref<const Eigen::VectorXd>& road,
                                   const Eigen::Ref<const Eigen::VectorXd>& rate) {
  if (!damped_ && !axle_hop_) return;
  road_ = road;
  road_rate_ = rate;
}

template <int M>
void RigidBodyVehicle<M>::predict() {
  if (axle_hop_) return hop_predict();
  q_pred_ = q_ + nm_.dt * qdot_ + c_.predict_d * qddot_;
  qdot_pred_ = qdot_ + c_.a6 * qddot_;
  z_pred_ = a_ * q_pred_ + h_ * p_static_;  // node displacement at P = 0
  if (acceleration_ != 0.0) z_pred_ += c_.correct_d * (a_ * (mass_inv_ * (accel_force_ * acceleration_)));
  for (int i = 0; i < n_; ++i) p_trial_(i) = wheel_force(i);
  if (!damped_) return;
  // The compression rate z' - u' of each unit, affine in the trial z and u:
  // z' = A q'* + (gamma / beta dt) (z - A q*) (Newmark), u' = r' + w' with
  // the road's exact rate and the bridge's part w = u - r by BDF2 (backward
  // Euler in the first step), as sprung_mass does (vehicles/sprung_mass.cpp).
  const double kz = c_.a1;
  const double ku = steps_ == 0 ? 1 / nm_.dt : 3 / (2 * nm_.dt);
  for (int i = 0; i < n_; ++i) {
    const double zq = a_.row(i).dot(q_pred_), zd = a_.row(i).dot(qdot_pred_);
    const double w_part = steps_ == 0 ? -w_(i) / nm_.dt : (-4 * w_(i) + w_previous_(i)) / (2 * nm_.dt);
    // u' = r' + w_part + ku (u - r)
    damped_units_[i].begin_step(zd - kz * zq - road_rate_(i) - w_part + ku * road_(i), kz, ku);
  }
}

template <int M>
void RigidBodyVehicle<M>::unit_trials(const Eigen::Ref<const Eigen::VectorXd>& u) {
  f_ = z_pred_ - h_ * p_trial_;  // the nodes
  for (int i = 0; i < n_; ++i) {
    if (damped_) {
      const DampedTireSuspensionUnit::Trial t = damped_units_[i].trial(f_(i), u(i));
      r_(i) = p_trial_(i) - t.force;
      slope_(i) = t.d_node;
      slope_u_(i) = t.d_contact;
    } else {
      const TireSuspensionUnit::Trial t = units_[i].trial(f_(i) - u(i));
      r_(i) = p_trial_(i) - t.force;
      slope_(i) = t.slope;
    }
  }
}

template <int M>
void RigidBodyVehicle<M>::factor_jacobian() {
  lu_.compute(WheelMatrix(WheelMatrix::Identity(n_, n_) + slope_.asDiagonal() * h_));
  lu_slope_ = slope_;
  dp_du_.resize(0, 0);
}

// Solves P = unit(z(P), u) for the wheels, z(P) = z_pred - H P, by Newton on
// the piecewise-linear unit laws (exact once the branch is right). Once the
// residual is round-off on the branches the last factorisation was formed
// at, the next step would be round-off too: stop there without forming and
// factoring the Jacobian again (the confirming iteration was half the
// vehicle's work). The factorisation is kept from step to step while the
// branches stay (most steps: a 20 m impact-study sweep's vehicle work
// measured in the commit message).
template <int M>
void RigidBodyVehicle<M>::solve_forces(const Eigen::Ref<const Eigen::VectorXd>& u) {
  const double tolerance = 1e-12 * p_static_.maxCoeff();
  for (int it = 0; it < 60; ++it) {
    unit_trials(u);
    if (it > 0 && factored_at_slopes() && r_.cwiseAbs().maxCoeff() <= tolerance) break;
    // The Jacobian I + S H changes only with the units' branches (H is the
    // vehicle's constant flexibility): a factorisation formed at the same
    // slopes, in this step or an earlier one, is this one to the bit.
    if (!factored_at_slopes()) factor_jacobian();
    step_ = lu_.solve(r_);
    p_trial_ -= step_;
    if (step_.cwiseAbs().maxCoeff() <= tolerance) break;
  }
  for (int i = 0; i < n_; ++i) p_trial_(i) = std::max(0.0, p_trial_(i));
}

template <int M>
void RigidBodyVehicle<M>::forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
                                 Eigen::Ref<Eigen::MatrixXd> dp_du) {
  if (axle_hop_) return hop_forces(u, p, dp_du);
  solve_forces(u);
  p = p_trial_;
  // From P - T(z_pred - H P, u) = 0: dP/du = (I + S_z H)^-1 S_u, S_u = -S_z
  // without dampers.
  // The same factorisation and slopes give the same dP/du: kept while they stay.
  if (!factored_at_slopes()) factor_jacobian();
  if (damped_) {
    if (dp_du_.size() == 0 || !(dp_du_slope_u_.array() == slope_u_.array()).all()) {
      dp_du_ = lu_.solve(WheelMatrix(slope_u_.asDiagonal()));
      dp_du_slope_u_ = slope_u_;
    }
  } else if (dp_du_.size() == 0) {
    dp_du_ = -lu_.solve(WheelMatrix(slope_.asDiagonal()));
  }
  dp_du = dp_du_;
}

template <int M>
void RigidBodyVehicle<M>::commit(const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (axle_hop_) return hop_commit(u);
  solve_forces(u);
  qddot_ = mass_inv_ * (a_.transpose() * (p_static_ - p_trial_));
  if (acceleration_ != 0.0) qddot_ += mass_inv_ * (accel_force_ * acceleration_);
  q_ = q_pred_ + c_.correct_d * qddot_;
  qdot_ = qdot_pred_ + c_.a7 * qddot_;
  f_ = a_ * q_;
  if (damped_) {
    for (int i = 0; i < n_; ++i) damped_units_[i].commit(f_(i), u(i));
    w_previous_ = w_;
    w_ = u - road_;
    ++steps_;
    return;
  }
  for (int i = 0; i < n_; ++i) {
    using B = TireSuspensionUnit::Branch;
    branch_[i] = units_[i].branch(f_(i) - u(i));
    branch_slope_(i) = branch_[i] == B::kStick      ? units_[i].tire_stiffness()
                       : branch_[i] == B::kSkeleton ? units_[i].series_stiffness()
                                                    : 0.0;
    units_[i].commit(f_(i) - u(i));
  }
}

template <int M>
void RigidBodyVehicle<M>::tangent_road(const Eigen::Ref<const Eigen::MatrixXd>& road,
                                       const Eigen::Ref<const Eigen::MatrixXd>& rate) {
  if (!axle_hop_) return;  // the paper's undamped unit depends on the elevation alone (in du)
  hop_troad_.leftCols(road.cols()) = road;
  hop_trate_.leftCols(rate.cols()) = rate;
}

template <int M>
void RigidBodyVehicle<M>::tangent_reset(int columns) {
  if (axle_hop_) return hop_tangent_reset(columns);
  BRVEAN_CHECK(!damped_, "no tangent-linear model with dampers");
  for (Eigen::MatrixXd* m : {&tq_, &tqd_, &tqdd_, &tq_pred_, &tqd_pred_}) m->setZero(M, columns);
  for (Eigen::MatrixXd* m : {&tz_, &tf_, &tp_, &te_}) m->setZero(n_, columns);
}

template <int M>
void RigidBodyVehicle<M>::tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv) {
  if (axle_hop_) return hop_tangent_forces(dv, cv);
  // Linearised predict() and solve_forces(): with f = z_pred - H P - u and
  // dP_i = s_i df_i + e_i on unit i's branch (e_i = dP_t - k_t df_t on the
  // k_t line, 0 on a skeleton line or off the road),
  //   (I + S H) dP = S (dz_pred - du) + e.
  // Only the first cv.cols() columns (the rest are zero and stay zero).
  const int nc = static_cast<int>(cv.cols());
  auto q_pred = tq_pred_.leftCols(nc), qd_pred = tqd_pred_.leftCols(nc), z = tz_.leftCols(nc),
       e = te_.leftCols(nc);
  q_pred.noalias() = tq_.leftCols(nc) + nm_.dt * tqd_.leftCols(nc) + c_.predict_d * tqdd_.leftCols(nc);
  qd_pred.noalias() = tqd_.leftCols(nc) + c_.a6 * tqdd_.leftCols(nc);
  z.noalias() = a_ * q_pred;
  for (int i = 0; i < n_; ++i) {
    if (branch_[i] == TireSuspensionUnit::Branch::kStick)
      e.row(i) = tp_.row(i).head(nc) - units_[i].tire_stiffness() * tf_.row(i).head(nc);
    else
      e.row(i).setZero();
  }
  // The branches of this step: the committed ones (commit() ran before).
  const WheelMatrix j = WheelMatrix::Identity(n_, n_) + branch_slope_.asDiagonal() * h_;
  const Eigen::PartialPivLU<WheelMatrix> lu(j);
  dv = -lu.solve(WheelMatrix(branch_slope_.asDiagonal()));
  e.noalias() += branch_slope_.asDiagonal() * z;
  cv = lu.solve(e);
}

template <int M>
void RigidBodyVehicle<M>::tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& du,
                                         const Eigen::Ref<const Eigen::MatrixXd>& dp) {
  if (axle_hop_) return hop_tangent_commit(du);
  const int nc = static_cast<int>(dp.cols());
  auto q = tq_.leftCols(nc), qd = tqd_.leftCols(nc), qdd = tqdd_.leftCols(nc), z = tz_.leftCols(nc);
  qdd.noalias() = -mass_inv_ * (a_.transpose() * dp);
  q = tq_pred_.leftCols(nc) + c_.correct_d * qdd;
  qd = tqd_pred_.leftCols(nc) + c_.a7 * qdd;
  z.noalias() = a_ * q;
  for (int i = 0; i < n_; ++i) {
    using B = TireSuspensionUnit::Branch;
    auto f = tf_.row(i).head(nc);
    auto p = tp_.row(i).head(nc);
    switch (branch_[i]) {
      case B::kStick:
      case B::kSkeleton:
        f = z.row(i) - du.row(i);
        p = dp.row(i);
        break;
      case B::kAirborne:
        break;
      case B::kLiftOffStick:  // P_t + k_t (f0 - f_t) = 0
        f -= p / units_[i].tire_stiffness();
        p.setZero();
        break;
      case B::kLiftOffSkeleton:  // f0 fixed by the skeleton line
        f.setZero();
        p.setZero();
        break;
    }
  }
}

template <int M>
double RigidBodyVehicle<M>::energy() const {
  if (axle_hop_) return hop_energy();
  double e = 0.5 * qdot_.dot(mass_ * qdot_);
  if (damped_) {
    for (const auto& unit : damped_units_) e += unit.energy();
    return e;
  }
  for (const auto& unit : units_) {
    // Elastic energy of a linear unit about static equilibrium (mu = 0).
    e += 0.5 * unit.series_stiffness() * unit.deformation() * unit.deformation();
  }
  return e;
}

template <int M>
int RigidBodyVehicle<M>::airborne() const {
  int n = 0;
  for (int i = 0; i < n_; ++i) n += wheel_force(i) <= 0;
  return n;
}

template class RigidBodyVehicle<3>;
template class RigidBodyVehicle<4>;

}  // namespace brvean
