// moving_force: constant axle loads, no dynamics. See vehicle.h.
#include <cmath>

#include "vehicles/models.h"

namespace brvean::vehicles {
namespace {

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

}  // namespace

std::unique_ptr<Vehicle> MakeMovingForce(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters&) {
  return std::make_unique<MovingForceVehicle>(c, b);
}

void MovingForceAxles(const VehicleConfig& c, std::vector<double>* offsets, std::vector<double>* forces,
                      std::vector<double>* track_widths) {
  const MovingForceParameters& m = *c.get<MovingForceParameters>();
  *offsets = m.axle_offsets;
  *forces = m.axle_load;
  track_widths->assign(m.axle_offsets.size(), m.track_width);
}

void ValidateMovingForce(const VehicleConfig& c, Problems* problems) {
  const MovingForceParameters& m = *c.get<MovingForceParameters>();
  if (m.axle_offsets.empty()) {
    problems->emplace_back("axle_offsets", "at least one axle");
    return;
  }
  if (m.axle_offsets.front() != 0.0) problems->emplace_back("axle_offsets[0]", "the front axle's offset must be 0");
  for (size_t k = 0; k < m.axle_offsets.size(); ++k) {
    const std::string field = "axle_offsets[" + std::to_string(k) + "]";
    CheckNotNegative(m.axle_offsets[k], field, problems);
    if (k > 0 && m.axle_offsets[k] < m.axle_offsets[k - 1])
      problems->emplace_back(field, "offsets must not decrease (front axle first)");
  }
  CheckPerAxle(m.axle_load, m.axle_offsets.size(), "axle_load", true, problems);
  CheckNotNegative(m.track_width, "track_width", problems);
}

}  // namespace brvean::vehicles
