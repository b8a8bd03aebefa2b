// The BRVEAN truck (seed paper 2.1-2.3), written for N axles and for two
// bodies joined at a kingpin: rigid bodies with bounce, pitch and roll; the
// axle (unsprung) masses ride with them at the wheel nodes (top of the
// suspension, Fig. 1), two an axle, each node on its own bilinear hysteretic
// tire-suspension unit (hysteretic_spring.h), with viscous dampers if given.
// Equations of motion from rigid-body mechanics, docs/vehicle.md (they replace
// the printed Eqs. 8-15, which do not conserve the total mass).
//
// RigidBodyVehicle<M> is the dynamics of M generalized coordinates q whose
// wheel-node displacements are z = A q (small rotations), with the mass
// matrix M_q (bodies and axle masses). The models differ only in q, A, M_q:
// - RigidTruckVehicle (rigid_truck_3d, two_axle_3d): q = (bounce, pitch,
//   roll) of the body's centre of gravity.
// - TractorSemitrailerVehicle (tractor_semitrailer_3d): q = (tractor bounce,
//   tractor pitch, roll, trailer pitch), reduced coordinates of the kingpin
//   (vertical displacement continuous, relative pitch free, relative roll
//   locked: the fifth wheel carries roll moment; there are no lateral
//   degrees of freedom, so lateral continuity holds trivially).
//
// Static loads: each unit is preloaded with its share of its axle's stated
// (weighbridge) load, and the bodies' centres of gravity sit where those
// loads (minus the unsprung masses) put them, so the vehicle is at rest under
// the stated loads for any number of axles (with three or more axles the
// stated loads are what resolves the static indeterminacy).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "brvean/vehicle.h"

namespace brvean {

template <int M>
class RigidBodyVehicle : public Vehicle {
 public:
  static constexpr int kMaxAxles = 8;
  static constexpr int kMaxWheels = 2 * kMaxAxles;
  // Wheel-indexed storage: sized to the vehicle, never on the heap.
  using WheelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWheels, 1>;
  using WheelMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxWheels, kMaxWheels>;
  using NodeMap = Eigen::Matrix<double, Eigen::Dynamic, M, 0, kMaxWheels, M>;
  using Coordinates = Eigen::Matrix<double, M, 1>;
  using MassMatrix = Eigen::Matrix<double, M, M>;

  bool has_rotation() const override { return true; }
  // Braking (a < 0) or accelerating: the generalized force a * accel_force_
  // (the inertia's pitch moments, docs/vehicle.md).
  void set_longitudinal_acceleration(double a) override { acceleration_ = a; }
  void set_road(const Eigen::Ref<const Eigen::VectorXd>& road, const Eigen::Ref<const Eigen::VectorXd>& rate) override;
  void predict() override;
  void forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
              Eigen::Ref<Eigen::MatrixXd> dp_du) override;
  void commit(const Eigen::Ref<const Eigen::VectorXd>& u) override;
  VehicleResponse response() const override { return {q_(0), qddot_(0), q_(1), q_(2)}; }
  double energy() const override;
  int airborne() const override;
  // Dampers in the paper's unit make its forces depend on a massless
  // junction's rate: no tangent-linear model there (road sensitivities fall
  // back to differences). With axle hop every damper acts on a mass's dof,
  // and the tangent carries the road's rate (tangent_road).
  bool supports_tangent() const override { return axle_hop_ || !damped_; }
  void tangent_reset(int columns) override;
  void tangent_road(const Eigen::Ref<const Eigen::MatrixXd>& road,
                    const Eigen::Ref<const Eigen::MatrixXd>& rate) override;
  void tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv) override;
  void tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& du,
                      const Eigen::Ref<const Eigen::MatrixXd>& dp) override;

  const MassMatrix& mass_matrix() const { return mass_; }
  const NodeMap& node_map() const { return a_; }
  const Coordinates& coordinates() const { return q_; }
  const Coordinates& rates() const { return qdot_; }
  // Sets a velocity (for tests of free vibration).
  void set_velocity(const Coordinates& qdot) { qdot_ = qdot; }
  bool damped() const { return damped_; }
  const TireSuspensionUnit& unit(int i) const { return units_[i]; }
  // Wheel i's contact force in the last committed step.
  double wheel_force(int i) const {
    return axle_hop_ ? hop_p_(i) : damped_ ? damped_units_[i].force() : units_[i].force();
  }
  // Axle hop: the stick stiffness of a leaf spring's pack while its
  // interleaf friction holds, as a multiple of its spring stiffness
  // (ASSUMPTION: a stiff but finite lock, 100 k_s, so that a wheel's
  // unsprung mass has a well-posed motion while the leaves stick; the
  // paper's series unit has the tyre alone there).
  static constexpr double kLeafStick = 100.0;

 protected:
  RigidBodyVehicle() = default;
  // Completes the construction once a_, mass_, p_static_, wheels_ and the
  // units are set (and accel_force_, the generalized force per m/s^2).
  void finish(const NewmarkParameters& nm);
  // One unit per wheel (the axle's stiffnesses etc. are for both wheels together).
  void add_unit(const RigidTruckParameters& t, size_t axle, double p_static, double dt);
  // A wheel of axle `axle` (1-based), `offset` behind the front axle,
  // `across` (m) right of the vehicle's centreline, on the road.
  void add_wheel(const VehicleConfig& config, const BridgeConfig& bridge, int axle, double offset, double across,
                 double force);

  int n_ = 0;  // wheels
  bool axle_hop_ = false;  // set by the constructors before finish()
  NewmarkParameters nm_;
  MassMatrix mass_, mass_inv_;
  NodeMap a_;
  WheelVector p_static_;
  Coordinates accel_force_ = Coordinates::Zero();

 private:
  void solve_forces(const Eigen::Ref<const Eigen::VectorXd>& u);
  void unit_trials(const Eigen::Ref<const Eigen::VectorXd>& u);
  NewmarkConstants c_{NewmarkParameters{}};
  WheelMatrix h_;  // beta dt^2 A M^-1 A^T
  double acceleration_ = 0.0;
  bool damped_ = false;
  std::vector<TireSuspensionUnit> units_;
  std::vector<DampedTireSuspensionUnit> damped_units_;
  Coordinates q_, qdot_, qddot_, q_pred_, qdot_pred_;
  WheelVector z_pred_, p_trial_, slope_, slope_u_, f_, r_, step_;
  // The factorisation of the Newton Jacobian I + S H and the unit slopes S
  // it was formed at (solve_forces;
  // forces() reuses it for dP/du when the slopes are still those).
  Eigen::PartialPivLU<WheelMatrix> lu_;
  WheelVector lu_slope_;
  // dP/du from lu_ (forces()) and the contact slopes it was formed with
  // (damped units); empty when lu_ changed since.
  WheelMatrix dp_du_;
  WheelVector dp_du_slope_u_;
  bool factored_at_slopes() const {
    return lu_slope_.size() == slope_.size() && (lu_slope_.array() == slope_.array()).all();
  }
  void factor_jacobian();
  // Damped units: the road under each wheel this step and its rate, the
  // bridge's part of the contact displacement in the last two steps.
  WheelVector road_, road_rate_, w_, w_previous_;
  long steps_ = 0;
  // Tangent-linear state: sensitivities of q, q', q'' (M x columns) and of
  // each unit's committed point (wheels x columns); the branch each unit took
  // in the last committed step.
  Eigen::MatrixXd tq_, tqd_, tqdd_, tq_pred_, tqd_pred_, tz_, tf_, tp_, te_;
  std::vector<TireSuspensionUnit::Branch> branch_;
  WheelVector branch_slope_;

  // Axle hop (vehicles/axle_hop.cpp): the state x = (q, z_a) with each
  // wheel's unsprung mass at z_a (downward, from static equilibrium); the
  // body's mass matrix without the unsprung masses; per wheel the tyre
  // (k_t, c_t), the suspension (its hysteretic leaf as a unit of stick
  // stiffness kLeafStick times k_s, damper c_s) and the static forces.
  static constexpr int kMaxState = M + kMaxWheels;
  using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxState, 1>;
  using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxState, kMaxState>;
  struct HopWheel {
    double k_t = 0, c_t = 0, c_s = 0, m = 0, p_static = 0, s_static = 0;
    TireSuspensionUnit leaf;
  };
  void hop_setup();
  void hop_predict();
  void hop_solve(const Eigen::Ref<const Eigen::VectorXd>& u);
  void hop_forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
                  Eigen::Ref<Eigen::MatrixXd> dp_du);
  void hop_commit(const Eigen::Ref<const Eigen::VectorXd>& u);
  double hop_energy() const;
  void hop_tangent_reset(int columns);
  void hop_tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv);
  void hop_tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& du);
  std::vector<HopWheel> hop_;
  MassMatrix body_mass_;
  State x_, xd_, xdd_, x_pred_, xd_pred_, x_trial_;
  StateMatrix hop_jacobian_;
  Eigen::PartialPivLU<StateMatrix> hop_lu_;
  WheelVector hop_p_, hop_tyre_slope_, hop_leaf_slope_, hop_rate_base_, hop_e_;
  // Its tangent-linear state (columns wide): sensitivities of x, x', x'',
  // of each leaf's committed point, of the bridge's part w = u - r in the
  // last two steps, and of this step's road and its rate; the committed
  // step's Jacobian and leaf branches; dx = hop_t0_ + hop_tu_ du.
  Eigen::MatrixXd hop_tx_, hop_txd_, hop_txdd_, hop_tx_pred_, hop_txd_pred_, hop_tf_, hop_tp_, hop_tw_, hop_tw_prev_,
      hop_troad_, hop_trate_, hop_t0_, hop_tu_;
  StateMatrix hop_commit_jacobian_;
  std::vector<TireSuspensionUnit::Branch> hop_branch_;
  bool hop_tangent_ = false;
};

extern template class RigidBodyVehicle<3>;
extern template class RigidBodyVehicle<4>;

class RigidTruckVehicle : public RigidBodyVehicle<3> {
 public:
  RigidTruckVehicle(const VehicleConfig& config, const BridgeConfig& bridge, const NewmarkParameters& newmark);
  double front_axle_to_cg() const { return front_to_cg_; }

 private:
  double front_to_cg_ = 0.0;
};

// The two-axle name the tests and docs use.
using TwoAxleVehicle = RigidTruckVehicle;

class TractorSemitrailerVehicle : public RigidBodyVehicle<4> {
 public:
  TractorSemitrailerVehicle(const VehicleConfig& config, const BridgeConfig& bridge, const NewmarkParameters& newmark);
  // Centres of gravity (m behind the tractor's front axle), body masses
  // (kg) and the kingpin's static load (N), as placed from the stated loads.
  double tractor_cg() const { return x_tractor_; }
  double trailer_cg() const { return x_trailer_; }
  double tractor_mass() const { return m_tractor_; }
  double trailer_mass() const { return m_trailer_; }
  double kingpin_load() const { return kingpin_load_; }
  // Tractor body mass when `tractor.body_mass` is not given: 0.25 of the
  // sprung load on the tractor's axles (an assumption: a laden 3S2, tractor
  // tare about 7.5 t of the 22.5 t on its axles, 2.5 t of it unsprung).
  static constexpr double kDefaultTractorShare = 0.25;

 private:
  double x_tractor_ = 0, x_trailer_ = 0, m_tractor_ = 0, m_trailer_ = 0, kingpin_load_ = 0;
};

}  // namespace brvean
