// Vehicle models. See vehicle.h and docs/vehicle.md.
#include "brvean/vehicle.h"

#include <Eigen/Dense>
#include <cmath>

#include "brvean/errors.h"

namespace brvean {
namespace {

// Constant axle loads.
class MovingForceVehicle : public Vehicle {
 public:
  MovingForceVehicle(const VehicleConfig& c, const BridgeConfig& b) { wheels_ = StaticWheelLoads(c, b); }
  void predict() override {}
  void forces(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> p,
              Eigen::Ref<Eigen::MatrixXd> dp_du) override {
    for (int i = 0; i < wheel_count(); ++i) p(i) = wheels_[i].force;
    dp_du.setZero();
  }
  void commit(const Eigen::Ref<const Eigen::VectorXd>&) override {}
  // The forces do not depend on the road: dP = 0.
  bool supports_tangent() const override { return true; }
  void tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv) override {
    dv.setZero();
    cv.setZero();
  }
  VehicleResponse response() const override { return {}; }
  double energy() const override { return 0.0; }
};

// One mass on a spring-dashpot (Biggs; Yang & Yau 1997). z downward from
// static equilibrium; the contact point's displacement u is tracked as a
// Newmark variable so that its velocity (including the convective part of a
// moving contact) is consistent with the scheme.
class SprungMassVehicle : public Vehicle {
 public:
  SprungMassVehicle(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters& nm)
      : nm_(nm), m_(c.mass), k_(c.stiffness), c_(c.damping) {
    wheels_ = StaticWheelLoads(c, b);
    p_st_ = m_ * kGravity;
  }
  void predict() override {
    const double dt = nm_.dt;
    z_pred_ = z_ + dt * zd_ + dt * dt * (0.5 - nm_.beta) * zdd_;
    zd_pred_ = zd_ + dt * (1 - nm_.gamma) * zdd_;
  }
  void forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
              Eigen::Ref<Eigen::MatrixXd> dp_du) override {
    const double dt = nm_.dt, b = nm_.beta, g = nm_.gamma;
    const double ud = contact_velocity(u(0));
    const double denom = 1 + k_ * b * dt * dt / m_ + c_ * g * dt / m_;
    const double force = (p_st_ + k_ * (z_pred_ + b * dt * dt * p_st_ / m_ - u(0)) +
                          c_ * (zd_pred_ + g * dt * p_st_ / m_ - ud)) / denom;
    p(0) = std::max(0.0, force);
    dp_du(0, 0) = force > 0 ? -(k_ + c_ * g / (b * dt)) / denom : 0.0;
    force_ = p(0);
  }
  void commit(const Eigen::Ref<const Eigen::VectorXd>& u) override {
    const double dt = nm_.dt, b = nm_.beta, g = nm_.gamma;
    zdd_ = (p_st_ - force_) / m_;
    z_ = z_pred_ + b * dt * dt * zdd_;
    zd_ = zd_pred_ + g * dt * zdd_;
    const double ud = contact_velocity(u(0));
    const double udd = (u(0) - u_) / (b * dt * dt) - ud_ / (b * dt) - (0.5 / b - 1) * udd_;
    u_ = u(0);
    ud_ = ud;
    udd_ = udd;
    airborne_ = force_ <= 0;
  }
  VehicleResponse response() const override { return {z_, zdd_, 0.0, 0.0}; }
  double energy() const override {
    return 0.5 * m_ * zd_ * zd_ + 0.5 * k_ * (z_ - u_) * (z_ - u_);
  }
  int airborne() const override { return airborne_ ? 1 : 0; }

 private:
  double contact_velocity(double u_new) const {
    const double dt = nm_.dt, b = nm_.beta, g = nm_.gamma;
    return g / (b * dt) * (u_new - u_) + (1 - g / b) * ud_ + dt * (1 - g / (2 * b)) * udd_;
  }
  NewmarkParameters nm_;
  double m_, k_, c_, p_st_ = 0.0;
  double z_ = 0, zd_ = 0, zdd_ = 0, z_pred_ = 0, zd_pred_ = 0;
  double u_ = 0, ud_ = 0, udd_ = 0, force_ = 0;
  bool airborne_ = false;
};

}  // namespace

TwoAxleVehicle::TwoAxleVehicle(const VehicleConfig& c, const BridgeConfig& bridge,
                               const NewmarkParameters& nm)
    : nm_(nm) {
  BRVEAN_CHECK(c.axle_mass.size() == 2, "two_axle_3d needs two axles");
  const double s = c.axle_spacing, tw = c.track_width;
  // Body (sprung) mass and its centre of gravity: where the body's share of
  // the static axle loads puts it (statics of the weighbridge loads minus the
  // unsprung masses, SPEC.md).
  const double body_front = c.axle_mass[0] - c.unsprung_mass[0];
  const double body_rear = c.axle_mass[1] - c.unsprung_mass[1];
  const double body = body_front + body_rear;
  front_to_cg_ = s * body_rear / body;
  // Radii of gyration of the body about its CG; if not given, those of a
  // uniform box 1.2 S long with a square cross-section 1.1 S_w wide:
  // R_pitch = 1.2 S / sqrt(12) = 0.346 S, R_roll = sqrt(2) 1.1 S_w / sqrt(12) = 0.449 S_w.
  const double r_pitch = c.radius_of_gyration_pitch.value_or(1.2 * s / std::sqrt(12.0));
  const double r_roll = c.radius_of_gyration_roll.value_or(std::sqrt(2.0) * 1.1 * tw / std::sqrt(12.0));
  // Wheel nodes: 0 front-left, 1 front-right, 2 rear-left, 3 rear-right.
  // z_i = Z + a_i * pitch + s_i * roll (a_i ahead of the CG, s_i = y - centreline).
  const double along[4] = {front_to_cg_, front_to_cg_, front_to_cg_ - s, front_to_cg_ - s};
  const double across[4] = {-tw / 2, tw / 2, -tw / 2, tw / 2};
  const double node_mass[4] = {c.unsprung_mass[0] / 2, c.unsprung_mass[0] / 2,
                               c.unsprung_mass[1] / 2, c.unsprung_mass[1] / 2};
  mass_.setZero();
  mass_.diagonal() << body, body * r_pitch * r_pitch, body * r_roll * r_roll;
  for (int i = 0; i < 4; ++i) {
    a_.row(i) << 1.0, along[i], across[i];
    mass_ += node_mass[i] * a_.row(i).transpose() * a_.row(i);
  }
  mass_inv_ = mass_.inverse();
  h_ = nm.beta * nm.dt * nm.dt * a_ * mass_inv_ * a_.transpose();

  const bool beam = bridge.type == BridgeType::kBeam;
  const double cy = c.centreline_y.value_or(beam ? 0.0 : bridge.width / 2);
  for (int i = 0; i < 4; ++i) {
    const int axle = i / 2;
    p_static_(i) = c.axle_mass[axle] * kGravity / 2;
    WheelLoad w;
    w.axle = axle + 1;
    w.side = i % 2 == 0 ? "left" : "right";
    w.offset = axle == 0 ? 0.0 : s;
    w.y = beam ? cy : cy + across[i];
    w.force = p_static_(i);
    wheels_.push_back(w);
    units_[i] = TireSuspensionUnit(c.tire_stiffness[axle] / 2, c.suspension_stiffness[axle] / 2,
                                   c.interleaf_friction, p_static_(i));
  }
  q_.setZero();
  qdot_.setZero();
  qddot_.setZero();
  p_trial_ = p_static_;
}

void TwoAxleVehicle::predict() {
  const double dt = nm_.dt;
  q_pred_ = q_ + dt * qdot_ + dt * dt * (0.5 - nm_.beta) * qddot_;
  qdot_pred_ = qdot_ + dt * (1 - nm_.gamma) * qddot_;
  z_pred_ = a_ * q_pred_ + h_ * p_static_;  // node displacement at P = 0
  for (int i = 0; i < 4; ++i) p_trial_(i) = units_[i].force();
}

// Solves P = unit(z(P) - u) for the four wheels, z(P) = z_pred - H P, by
// Newton on the piecewise-linear unit laws (exact once the branch is right).
void TwoAxleVehicle::solve_forces(const Eigen::Ref<const Eigen::VectorXd>& u) {
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector4d f = z_pred_ - h_ * p_trial_ - u;
    Eigen::Vector4d r;
    for (int i = 0; i < 4; ++i) {
      const TireSuspensionUnit::Trial t = units_[i].trial(f(i));
      r(i) = p_trial_(i) - t.force;
      slope_(i) = t.slope;
    }
    jac_ = Eigen::Matrix4d::Identity() + slope_.asDiagonal() * h_;
    const Eigen::Vector4d step = jac_.partialPivLu().solve(r);
    p_trial_ -= step;
    if (step.cwiseAbs().maxCoeff() <= 1e-12 * p_static_.maxCoeff()) break;
  }
  for (int i = 0; i < 4; ++i) p_trial_(i) = std::max(0.0, p_trial_(i));
}

void TwoAxleVehicle::forces(const Eigen::Ref<const Eigen::VectorXd>& u,
                            Eigen::Ref<Eigen::VectorXd> p, Eigen::Ref<Eigen::MatrixXd> dp_du) {
  solve_forces(u);
  p = p_trial_;
  // dP/du = -(I + S H)^-1 S, from P - T(z_pred - H P - u) = 0.
  jac_ = Eigen::Matrix4d::Identity() + slope_.asDiagonal() * h_;
  dp_du = -jac_.partialPivLu().solve(Eigen::Matrix4d(slope_.asDiagonal()));
}

void TwoAxleVehicle::commit(const Eigen::Ref<const Eigen::VectorXd>& u) {
  solve_forces(u);
  qddot_ = mass_inv_ * (a_.transpose() * (p_static_ - p_trial_));
  q_ = q_pred_ + nm_.beta * nm_.dt * nm_.dt * qddot_;
  qdot_ = qdot_pred_ + nm_.gamma * nm_.dt * qddot_;
  const Eigen::Vector4d z = a_ * q_;
  for (int i = 0; i < 4; ++i) {
    using B = TireSuspensionUnit::Branch;
    branch_[i] = units_[i].branch(z(i) - u(i));
    branch_slope_(i) = branch_[i] == B::kStick      ? units_[i].tire_stiffness()
                       : branch_[i] == B::kSkeleton ? units_[i].series_stiffness()
                                                    : 0.0;
    units_[i].commit(z(i) - u(i));
  }
}

void TwoAxleVehicle::tangent_reset(int columns) {
  for (Eigen::MatrixXd* m : {&tq_, &tqd_, &tqdd_, &tq_pred_, &tqd_pred_}) m->setZero(3, columns);
  for (Eigen::MatrixXd* m : {&tz_, &tf_, &tp_, &te_}) m->setZero(4, columns);
}

void TwoAxleVehicle::tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv) {
  // Linearised predict() and solve_forces(): with f = z_pred - H P - u and
  // dP_i = s_i df_i + e_i on unit i's branch (e_i = dP_t - k_t df_t on the
  // k_t line, 0 on a skeleton line or off the road),
  //   (I + S H) dP = S (dz_pred - du) + e.
  // Only the first cv.cols() columns (the rest are zero and stay zero).
  const int nc = static_cast<int>(cv.cols());
  const double dt = nm_.dt;
  auto q_pred = tq_pred_.leftCols(nc), qd_pred = tqd_pred_.leftCols(nc), z = tz_.leftCols(nc),
       e = te_.leftCols(nc);
  q_pred.noalias() = tq_.leftCols(nc) + dt * tqd_.leftCols(nc) + dt * dt * (0.5 - nm_.beta) * tqdd_.leftCols(nc);
  qd_pred.noalias() = tqd_.leftCols(nc) + dt * (1 - nm_.gamma) * tqdd_.leftCols(nc);
  z.noalias() = a_ * q_pred;
  for (int i = 0; i < 4; ++i) {
    if (branch_[i] == TireSuspensionUnit::Branch::kStick)
      e.row(i) = tp_.row(i).head(nc) - units_[i].tire_stiffness() * tf_.row(i).head(nc);
    else
      e.row(i).setZero();
  }
  // The branches of this step: the committed ones (commit() ran before).
  const Eigen::Matrix4d j = Eigen::Matrix4d::Identity() + branch_slope_.asDiagonal() * h_;
  const Eigen::PartialPivLU<Eigen::Matrix4d> lu(j);
  dv = -lu.solve(Eigen::Matrix4d(branch_slope_.asDiagonal()));
  e.noalias() += branch_slope_.asDiagonal() * z;
  cv = lu.solve(e);
}

void TwoAxleVehicle::tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& du,
                                    const Eigen::Ref<const Eigen::MatrixXd>& dp) {
  const int nc = static_cast<int>(dp.cols());
  auto q = tq_.leftCols(nc), qd = tqd_.leftCols(nc), qdd = tqdd_.leftCols(nc), z = tz_.leftCols(nc);
  qdd.noalias() = -mass_inv_ * (a_.transpose() * dp);
  q = tq_pred_.leftCols(nc) + nm_.beta * nm_.dt * nm_.dt * qdd;
  qd = tqd_pred_.leftCols(nc) + nm_.gamma * nm_.dt * qdd;
  z.noalias() = a_ * q;
  for (int i = 0; i < 4; ++i) {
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

VehicleResponse TwoAxleVehicle::response() const { return {q_(0), qddot_(0), q_(1), q_(2)}; }

double TwoAxleVehicle::energy() const {
  double e = 0.5 * qdot_.dot(mass_ * qdot_);
  for (const auto& unit : units_) {
    // Elastic energy of a linear unit about static equilibrium (mu = 0).
    e += 0.5 * unit.series_stiffness() * unit.deformation() * unit.deformation();
  }
  return e;
}

int TwoAxleVehicle::airborne() const {
  int n = 0;
  for (const auto& unit : units_) n += unit.force() <= 0;
  return n;
}

std::unique_ptr<Vehicle> MakeVehicle(const VehicleConfig& c, const BridgeConfig& b,
                                     const NewmarkParameters& nm) {
  switch (c.model) {
    case VehicleModel::kMovingForce:
      return std::make_unique<MovingForceVehicle>(c, b);
    case VehicleModel::kSprungMass:
      return std::make_unique<SprungMassVehicle>(c, b, nm);
    case VehicleModel::kTwoAxle3d:
      return std::make_unique<TwoAxleVehicle>(c, b, nm);
  }
  throw InternalError("unknown vehicle model");
}

}  // namespace brvean
