// Vehicle models for the coupled time integration (`vehicles[].model`, docs/config.md).
//
// Each model sees only its wheels' contact displacements u (road + bridge
// under each wheel at the end of the step, downward, m) and answers with the
// compressive contact forces P (N). The coupling loop (interaction_solver.h)
// finds the P at which bridge and vehicles agree.
//
// - moving_force: constant axle loads (no dynamics).
// - sprung_mass: one mass on a spring-dashpot, P = m g + k (z - u) + c (z' - u').
// - two_axle_3d (BRVEAN, seed paper 2.1-2.3), rigid_truck_3d (N axles): a
//   rigid body with bounce, pitch and roll on its axles' bilinear hysteretic
//   tire-suspension units, with viscous dampers if given (rigid_truck.h,
//   docs/vehicle.md).
// - tractor_semitrailer_3d: two such bodies joined at a kingpin.
// All use Newmark with the bridge's beta and gamma, about static equilibrium.
//
// Adding a model: a parameter struct in config.h (an alternative of
// VehicleParameters), a class behind the Vehicle interface, and an entry in
// the registry (src/vehicles/registry.cpp) with its name, factory, static
// axle loads and validation; the config loader reads its keys
// (tools/config/vehicle_section.cpp). Nothing else switches on the model.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "brvean/config.h"
#include "brvean/errors.h"
#include "brvean/hysteretic_spring.h"
#include "brvean/newmark.h"
#include "brvean/trajectory.h"

namespace brvean {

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

  // The road under each wheel at the end of the coming step (downward, m)
  // and its rate (m/s: the profile's slope times the speed, exact where a
  // measured profile has kinks), before predict(). Models whose forces
  // depend on the contact rate (dampers) take the road's part from here and
  // only the bridge's part from the Newmark recursion (a kinked road's rate
  // through the trapezoidal rule rings for ever).
  virtual void set_road(const Eigen::Ref<const Eigen::VectorXd>& /*road*/,
                        const Eigen::Ref<const Eigen::VectorXd>& /*rate*/) {}
  // The vehicle's longitudinal acceleration along its direction of travel
  // at the end of the coming step (m/s^2; braking negative), before
  // predict(): models with pitch take its inertia's pitch moment.
  virtual void set_longitudinal_acceleration(double /*a*/) {}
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
  // The road's part of this step's sensitivities (wheels x columns), given
  // before tangent_forces: its elevation under the wheels (also inside du)
  // and its rate, for models whose forces depend on the contact rate.
  virtual void tangent_road(const Eigen::Ref<const Eigen::MatrixXd>& /*road*/,
                            const Eigen::Ref<const Eigen::MatrixXd>& /*rate*/) {}
  virtual void tangent_forces(Eigen::Ref<Eigen::MatrixXd> /*dv*/, Eigen::Ref<Eigen::MatrixXd> /*cv*/) {}
  virtual void tangent_commit(const Eigen::Ref<const Eigen::MatrixXd>& /*du*/,
                              const Eigen::Ref<const Eigen::MatrixXd>& /*dp*/) {}

 protected:
  std::vector<WheelLoad> wheels_;
};

// The registry: one entry per model name (vehicles[].model).
struct VehicleModelInfo {
  const char* name;
  // Which alternative of VehicleParameters the model reads.
  size_t parameters_index;
  // Whether this vehicle's runs have a tangent-linear model (RoadSensitivity).
  bool (*road_tangent)(const VehicleConfig&);
  std::unique_ptr<Vehicle> (*make)(const VehicleConfig&, const BridgeConfig&, const NewmarkParameters&);
  // Static axle loads: offsets behind the front axle, forces (N), and per
  // axle the track width its two wheels are apart (0: one load on the
  // centreline).
  void (*static_axles)(const VehicleConfig&, std::vector<double>* offsets, std::vector<double>* forces,
                       std::vector<double>* track_widths);
  // Problems with the parameters, as "field: what is wrong" (field relative to
  // the vehicle, e.g. "axle_mass[1]"), appended to `problems`.
  void (*validate)(const VehicleConfig&, std::vector<std::pair<std::string, std::string>>* problems);
};
const std::vector<VehicleModelInfo>& VehicleModels();
// nullptr if no model has this name.
const VehicleModelInfo* FindVehicleModel(const std::string& name);
// The vehicle's model; InputError if its name is unknown or its parameters
// are of another model's kind.
const VehicleModelInfo& VehicleModelOf(const VehicleConfig& vehicle);

std::unique_ptr<Vehicle> MakeVehicle(const VehicleConfig& config, const BridgeConfig& bridge,
                                     const NewmarkParameters& newmark);

}  // namespace brvean
