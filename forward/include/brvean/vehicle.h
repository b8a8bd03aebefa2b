// Vehicle models for the coupled time integration (SPEC.md `vehicles[].model`).
//
// Each model sees only its wheels' contact displacements u (road + bridge
// under each wheel at the end of the step, downward, m) and answers with the
// compressive contact forces P (N). The coupling loop (interaction_solver.h)
// finds the P at which bridge and vehicles agree.
//
// - moving_force: constant axle loads (no dynamics).
// - sprung_mass: one mass on a spring-dashpot, P = m g + k (z - u) + c (z' - u').
// - two_axle_3d (BRVEAN, seed paper 2.1-2.3): a rigid body with bounce, pitch
//   and roll; the axle masses ride with it at the four wheel nodes (top of the
//   suspension, Fig. 1), each node on its own bilinear hysteretic
//   tire-suspension unit. Equations of motion from rigid-body mechanics, see
//   docs/vehicle.md (they replace the printed Eqs. 8-15, which do not conserve
//   the total mass).
// All use Newmark with the bridge's beta and gamma, about static equilibrium.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "brvean/config.h"
#include "brvean/hysteretic_spring.h"
#include "brvean/influence.h"

namespace brvean {

struct NewmarkParameters {
  double dt = 0.001, beta = 0.25, gamma = 0.5;
};

struct VehicleResponse {
  double body_displacement = 0.0;  // m, downward, from static equilibrium
  double body_acceleration = 0.0;  // m/s^2, downward
  double pitch = 0.0;              // rad, nose down positive
  double roll = 0.0;               // rad, right side (larger y) down positive
};

class Vehicle {
 public:
  virtual ~Vehicle() = default;
  // Wheels: offset behind the front axle, line y, static force, labels.
  const std::vector<WheelLoad>& wheels() const { return wheels_; }
  int wheel_count() const { return static_cast<int>(wheels_.size()); }
  virtual bool has_rotation() const { return false; }

  // Begins a step from the committed state.
  virtual void predict() = 0;
  // Contact forces for trial contact displacements u; dp_du is wheels x wheels.
  virtual void forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
                      Eigen::Ref<Eigen::MatrixXd> dp_du) = 0;
  // Ends the step at contact displacements u (the converged ones).
  virtual void commit(const Eigen::Ref<const Eigen::VectorXd>& u) = 0;
  virtual VehicleResponse response() const = 0;
  // Mechanical energy about static equilibrium (kinetic + elastic), J.
  virtual double energy() const = 0;
  // Wheels currently off the road.
  virtual int airborne() const { return 0; }

  // Tangent-linear model along the committed run, for `columns` parameters
  // at once (sensitivities of the run to the road profile, interaction_solver.h).
  // After each committed step: tangent_forces gives the linearised wheel
  // forces dP = dv du + cv (dv wheels x wheels, cv wheels x columns: the part
  // carried by the vehicle's own state sensitivities), then tangent_commit
  // advances those sensitivities with the converged du and dP. The branch of
  // each hysteretic unit is the one the committed step took (the derivative of
  // the piecewise-linear law on that branch).
  virtual bool supports_tangent() const { return false; }
  virtual void tangent_reset(int /*columns*/) {}
  virtual void tangent_forces(Eigen::Ref<Eigen::MatrixXd> /*dv*/, Eigen::Ref<Eigen::MatrixXd> /*cv*/) {}
  virtual void tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& /*du*/,
                              const Eigen::Ref<const Eigen::MatrixXd>& /*dp*/) {}

 protected:
  std::vector<WheelLoad> wheels_;
};

std::unique_ptr<Vehicle> MakeVehicle(const VehicleConfig& config, const BridgeConfig& bridge,
                                     const NewmarkParameters& newmark);

// The BRVEAN two-axle vehicle, exposed for tests.
class TwoAxleVehicle : public Vehicle {
 public:
  TwoAxleVehicle(const VehicleConfig& config, const BridgeConfig& bridge,
                 const NewmarkParameters& newmark);
  bool has_rotation() const override { return true; }
  void predict() override;
  void forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
              Eigen::Ref<Eigen::MatrixXd> dp_du) override;
  void commit(const Eigen::Ref<const Eigen::VectorXd>& u) override;
  VehicleResponse response() const override;
  double energy() const override;
  int airborne() const override;
  bool supports_tangent() const override { return true; }
  void tangent_reset(int columns) override;
  void tangent_forces(Eigen::Ref<Eigen::MatrixXd> dv, Eigen::Ref<Eigen::MatrixXd> cv) override;
  void tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& du,
                      const Eigen::Ref<const Eigen::MatrixXd>& dp) override;

  // Rigid-body data: generalized coordinates q = (bounce, pitch, roll) of the
  // body's centre of gravity; wheel-node displacements z = A q.
  const Eigen::Matrix3d& mass_matrix() const { return mass_; }
  const Eigen::Matrix<double, 4, 3>& node_map() const { return a_; }
  double front_axle_to_cg() const { return front_to_cg_; }
  // Sets a velocity (for tests of free vibration).
  void set_velocity(const Eigen::Vector3d& qdot) { qdot_ = qdot; }
  const TireSuspensionUnit& unit(int i) const { return units_[i]; }

 private:
  void solve_forces(const Eigen::Ref<const Eigen::VectorXd>& u);
  NewmarkParameters nm_;
  Eigen::Matrix3d mass_, mass_inv_;
  Eigen::Matrix<double, 4, 3> a_;
  Eigen::Matrix4d h_;  // beta dt^2 A M^-1 A^T
  Eigen::Vector4d p_static_;
  double front_to_cg_ = 0.0;
  TireSuspensionUnit units_[4];
  Eigen::Vector3d q_, qdot_, qddot_, q_pred_, qdot_pred_;
  Eigen::Vector4d z_pred_, p_trial_, slope_;
  Eigen::Matrix4d jac_;
  // Tangent-linear state: sensitivities of q, q', q'' (3 x columns) and of
  // each unit's committed point (4 x columns); the branch each unit took in
  // the last committed step.
  Eigen::MatrixXd tq_, tqd_, tqdd_, tq_pred_, tqd_pred_, tz_, tf_, tp_, te_;
  TireSuspensionUnit::Branch branch_[4] = {};
  Eigen::Vector4d branch_slope_ = Eigen::Vector4d::Zero();
};

}  // namespace brvean
