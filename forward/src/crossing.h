// The pieces of one coupled crossing (Simulate, interaction_solver.h), each
// with one job, so that a new vehicle, bridge or output needs to touch only
// its own piece:
//   VehicleSet      the run's vehicles, their trajectories and wheels;
//   WheelSiteTable  where each wheel loads the bridge at each step (the load
//                   sites, and the compact dof set W they touch);
//   RoadInputs      the road under each wheel at each step, and its
//                   derivative by the road's knots (road sensitivities);
//   CouplingStep    Newton's iteration on the wheel forces of one step;
//   Recorder        what a committed step writes into the result;
//   TangentStep     the tangent-linear step for the road sensitivities.
// Internal to forward/: not installed, not part of the API.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "bridge_dynamics.h"
#include "brvean/interaction_solver.h"
#include "brvean/road_profile.h"
#include "brvean/trajectory.h"
#include "brvean/vehicle.h"

namespace brvean::crossing {

// The preparation's pieces that PrepareBridge and PerturbPreparation share:
// how many modes it holds, and its damping and compiled outputs from its
// model and modes.
int ModesToPrepare(const Config& config);
void DampingAndOutputs(const Config& config, PreparedBridge* p);

struct VehicleSet {
  VehicleSet(const Config& config, const NewmarkParameters& newmark);
  std::vector<std::unique_ptr<Vehicle>> vehicles;
  std::vector<Trajectory> trajectories;
  std::vector<int> first_wheel;  // global index of each vehicle's first wheel
  int wheels = 0;
  Vector p_static;  // static force of every wheel
};

// The wheel count, then every wheel's x and y at every step (step-major, in
// the wheels' order), from the vehicles' front positions front_x (steps x
// vehicles): what WheelSiteTable is made from, and so the key of a kept
// table (PreparedBridge::wheel_sites).
std::vector<double> WheelPaths(const VehicleSet& vehicles, const Matrix& front_x);

class WheelSiteTable {
 public:
  WheelSiteTable(const BridgeModel& model, const std::vector<double>& paths);  // paths: WheelPaths
  const LoadSite& raw(int step, int wheel) const { return raw_[index(step, wheel)]; }
  const WheelSite& site(int step, int wheel) const { return sites_[index(step, wheel)]; }
  const std::vector<int>& w_dofs() const { return w_dofs_; }
  // The sites of step k, one pointer per wheel.
  void step_sites(int step, std::vector<const WheelSite*>* out) const;

 private:
  size_t index(int step, int wheel) const { return static_cast<size_t>(step) * wheels_ + wheel; }
  int wheels_ = 0;
  std::vector<LoadSite> raw_;
  std::vector<WheelSite> sites_;
  std::vector<int> w_dofs_;
};

class RoadInputs {
 public:
  RoadInputs(const Config& config, const VehicleSet& vehicles, const std::vector<double>& time,
             const RoadSensitivity* sensitivity);
  // Road displacement (downward) under each wheel at step k.
  Eigen::Map<const Vector> at(int step) const {
    return Eigen::Map<const Vector>(&road_u_[static_cast<size_t>(step) * wheels_], wheels_);
  }
  // Its rate (m/s, downward): -slope(x) dx/dt, from the profile's own slope.
  Eigen::Map<const Vector> rate_at(int step) const {
    return Eigen::Map<const Vector>(&road_rate_[static_cast<size_t>(step) * wheels_], wheels_);
  }
  // d road_u / d knot column, sparse per (step, wheel): entries
  // [begin, end) of columns() / values().
  int begin(int step, int wheel) const { return sens_start_[static_cast<size_t>(step) * wheels_ + wheel]; }
  int end(int step, int wheel) const { return sens_start_[static_cast<size_t>(step) * wheels_ + wheel + 1]; }
  const std::vector<int>& columns() const { return sens_col_; }
  const std::vector<double>& values() const { return sens_val_; }
  // d road_rate / d knot column at the same entries.
  const std::vector<double>& rate_values() const { return sens_rate_; }

 private:
  int wheels_ = 0;
  std::vector<double> road_u_, road_rate_;
  std::vector<int> sens_start_, sens_col_;
  std::vector<double> sens_val_, sens_rate_;
};

// Newton's method on R(P) = P - F(u(P)), u = road + b_hist + G P (the
// vehicles' forces F at the bridge's deflection under the wheels).
struct CouplingStatus {
  bool converged = false, finite = true;
  int iterations = 0;
  double change = 0.0;  // largest relative change of a wheel force in the last iteration
};
class CouplingStep {
 public:
  CouplingStep(int wheels, double tolerance, int max_iterations);
  // Iterates p (in: the previous step's forces; out: this step's, clipped at
  // zero) to the tolerance; u: the contact displacements at the final p.
  CouplingStatus solve(VehicleSet& vehicles, const Eigen::Ref<const Vector>& road, const Vector& b_hist,
                       const Matrix& g, Vector& p, Vector& u);

 private:
  double tolerance_;
  int max_iterations_;
  Vector f_, dp_;
  Matrix d_, jac_, factored_jac_;  // factored_jac_: the matrix lu_ holds the factors of
  Eigen::PartialPivLU<Matrix> lu_;
};

class Recorder {
 public:
  // `outputs` from envelope.first on are the envelopes': their running max
  // and min go to result->envelopes, not to the histories.
  Recorder(const std::vector<CompiledOutput>& outputs, const EnvelopeLayout& envelope, const WheelSiteTable& sites,
           const VehicleSet& vehicles, const Matrix& static_w, int steps, SimulationResult* result);
  // Step k, the bridge at its committed state and the wheel forces p.
  void record(int step, const BridgeDynamics& bridge, const Vector& p);
  // Axle forces (sum of each axle's wheels), after the last step.
  void finish();

 private:
  const std::vector<CompiledOutput>& outputs_;
  const EnvelopeLayout& envelope_;
  const WheelSiteTable& sites_;
  const VehicleSet& vehicles_;
  const Matrix& static_w_;  // outputs x W: static response to a unit load on each W dof
  SimulationResult* res_;
  Vector out_;
  int histories_;                          // outputs recorded as histories (the configured ones)
  Matrix envelope_max_, envelope_min_;     // mesh lines x quantities
};

class TangentStep {
 public:
  TangentStep(const RoadSensitivity& sensitivity, VehicleSet& vehicles, BridgeDynamics& bridge,
              const std::vector<CompiledOutput>& outputs, int steps, SimulationResult* result);
  // After step k is committed (its sites and flexibility g).
  void step(int k, const RoadInputs& road, const WheelSiteTable& sites, const std::vector<const WheelSite*>& step_sites,
            const Matrix& g);

 private:
  VehicleSet& vehicles_;
  BridgeDynamics& bridge_;
  const std::vector<CompiledOutput>& outputs_;
  SimulationResult* res_;
  int wheels_, columns_, active_;
  Matrix db_, dr_, drate_, dv_, cv_, a_, rhs_, dp_, du_, out_;
  Eigen::PartialPivLU<Matrix> lu_;
};

}  // namespace brvean::crossing
