// sprung_mass: one mass on a spring-dashpot (Biggs; Yang & Yau 1997). See vehicle.h.
#include <algorithm>
#include <cmath>

#include "vehicles/models.h"

namespace brvean::vehicles {
namespace {

// z downward from static equilibrium; the contact point's displacement u is
// tracked as a Newmark variable so that its velocity (including the
// convective part of a moving contact) is consistent with the scheme.
class SprungMassVehicle : public Vehicle {
 public:
  SprungMassVehicle(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters& nm)
      : nm_(nm), c_(nm) {
    const SprungMassParameters& s = *c.get<SprungMassParameters>();
    m_ = s.mass;
    k_ = s.stiffness;
    d_ = s.damping;
    wheels_ = StaticWheelLoads(c, b);
    p_st_ = m_ * kGravity;
  }
  void predict() override {
    z_pred_ = z_ + nm_.dt * zd_ + c_.predict_d * zdd_;
    zd_pred_ = zd_ + c_.a6 * zdd_;
  }
  void forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
              Eigen::Ref<Eigen::MatrixXd> dp_du) override {
    const double dt = nm_.dt, b = nm_.beta, g = nm_.gamma;
    const double ud = contact_velocity(u(0));
    const double denom = 1 + k_ * b * dt * dt / m_ + d_ * g * dt / m_;
    const double force = (p_st_ + k_ * (z_pred_ + b * dt * dt * p_st_ / m_ - u(0)) +
                          d_ * (zd_pred_ + g * dt * p_st_ / m_ - ud)) / denom;
    p(0) = std::max(0.0, force);
    dp_du(0, 0) = force > 0 ? -(k_ + d_ * g / (b * dt)) / denom : 0.0;
    force_ = p(0);
  }
  void commit(const Eigen::Ref<const Eigen::VectorXd>& u) override {
    zdd_ = (p_st_ - force_) / m_;
    z_ = z_pred_ + c_.correct_d * zdd_;
    zd_ = zd_pred_ + c_.a7 * zdd_;
    const double ud = contact_velocity(u(0));
    const double dt = nm_.dt, b = nm_.beta;
    const double udd = (u(0) - u_) / (b * dt * dt) - ud_ / (b * dt) - (0.5 / b - 1) * udd_;
    u_ = u(0);
    ud_ = ud;
    udd_ = udd;
    airborne_ = force_ <= 0;
  }
  VehicleResponse response() const override { return {z_, zdd_, 0.0, 0.0}; }
  double energy() const override { return 0.5 * m_ * zd_ * zd_ + 0.5 * k_ * (z_ - u_) * (z_ - u_); }
  int airborne() const override { return airborne_ ? 1 : 0; }

 private:
  double contact_velocity(double u_new) const {
    const double dt = nm_.dt, b = nm_.beta, g = nm_.gamma;
    return g / (b * dt) * (u_new - u_) + (1 - g / b) * ud_ + dt * (1 - g / (2 * b)) * udd_;
  }
  NewmarkParameters nm_;
  NewmarkConstants c_;
  double m_ = 0, k_ = 0, d_ = 0, p_st_ = 0.0;
  double z_ = 0, zd_ = 0, zdd_ = 0, z_pred_ = 0, zd_pred_ = 0;
  double u_ = 0, ud_ = 0, udd_ = 0, force_ = 0;
  bool airborne_ = false;
};

}  // namespace

std::unique_ptr<Vehicle> MakeSprungMass(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters& nm) {
  return std::make_unique<SprungMassVehicle>(c, b, nm);
}

void SprungMassAxles(const VehicleConfig& c, std::vector<double>* offsets, std::vector<double>* forces,
                     double* track_width) {
  *offsets = {0.0};
  *forces = {c.get<SprungMassParameters>()->mass * kGravity};
  *track_width = 0.0;
}

void ValidateSprungMass(const VehicleConfig& c, Problems* problems) {
  const SprungMassParameters& s = *c.get<SprungMassParameters>();
  CheckPositive(s.mass, "mass", problems);
  CheckPositive(s.stiffness, "stiffness", problems);
  CheckNotNegative(s.damping, "damping", problems);
}

}  // namespace brvean::vehicles
