// sprung_mass: one mass on a spring-dashpot (Biggs; Yang & Yau 1997). See vehicle.h.
#include <algorithm>
#include <cmath>

#include "vehicles/models.h"

namespace brvean::vehicles {
namespace {

// z downward from static equilibrium. The contact point moves with the road
// and the bridge, u = r + w, and the damper acts on its rate: the road's part
// r' comes from the profile (set_road: the profile's slope times the speed,
// exact at a kink of a measured profile), the bridge's part w' (including the
// convective part of a moving contact) by the second-order backward
// difference (3 w1 - 4 w0 + w-1) / 2 dt (BDF2; backward Euler in the first
// step). Both matter: the rate used to come from the Newmark recursion of all
// of u (the trapezoidal rule), which carries any kink of u as a two-step
// oscillation that never decays - +-10 to 34 kN of damper force after the
// kinks of a ramp, and +-420 N after the wheel leaves the
// bridge (where w' jumps from v dw/dx to 0). BDF2 is dissipative (a kink
// gives a two-step transient) and second-order (error dt^2 / 3 times the
// third derivative of w: 0.06% of the static force for 10 Hz bridge motion of
// 1 mm at 1 ms).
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
  void set_road(const Eigen::Ref<const Eigen::VectorXd>& road, const Eigen::Ref<const Eigen::VectorXd>& rate) override {
    r_ = road(0);
    rd_ = rate(0);
  }
  void predict() override {
    z_pred_ = z_ + nm_.dt * zd_ + c_.predict_d * zdd_;
    zd_pred_ = zd_ + c_.a6 * zdd_;
  }
  void forces(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> p,
              Eigen::Ref<Eigen::MatrixXd> dp_du) override {
    const double dt = nm_.dt, b = nm_.beta, g = nm_.gamma;
    const double ud = rd_ + bridge_velocity(u(0) - r_);
    const double denom = 1 + k_ * b * dt * dt / m_ + d_ * g * dt / m_;
    const double force = (p_st_ + k_ * (z_pred_ + b * dt * dt * p_st_ / m_ - u(0)) +
                          d_ * (zd_pred_ + g * dt * p_st_ / m_ - ud)) / denom;
    p(0) = std::max(0.0, force);
    dp_du(0, 0) = force > 0 ? -(k_ + d_ * velocity_slope()) / denom : 0.0;
    force_ = p(0);
  }
  void commit(const Eigen::Ref<const Eigen::VectorXd>& u) override {
    zdd_ = (p_st_ - force_) / m_;
    z_ = z_pred_ + c_.correct_d * zdd_;
    zd_ = zd_pred_ + c_.a7 * zdd_;
    w_previous_ = w_;
    w_ = u(0) - r_;
    ++steps_;
    u_ = u(0);
    airborne_ = force_ <= 0;
  }
  VehicleResponse response() const override { return {z_, zdd_, 0.0, 0.0}; }
  double energy() const override { return 0.5 * m_ * zd_ * zd_ + 0.5 * k_ * (z_ - u_) * (z_ - u_); }
  int airborne() const override { return airborne_ ? 1 : 0; }

 private:
  // The bridge's part's rate at the end of the step (BDF2), and its
  // derivative by the contact displacement.
  double bridge_velocity(double w_new) const {
    return steps_ == 0 ? (w_new - w_) / nm_.dt : (3 * w_new - 4 * w_ + w_previous_) / (2 * nm_.dt);
  }
  double velocity_slope() const { return steps_ == 0 ? 1 / nm_.dt : 3 / (2 * nm_.dt); }
  NewmarkParameters nm_;
  NewmarkConstants c_;
  double m_ = 0, k_ = 0, d_ = 0, p_st_ = 0.0;
  double z_ = 0, zd_ = 0, zdd_ = 0, z_pred_ = 0, zd_pred_ = 0;
  double r_ = 0, rd_ = 0;            // the road under the wheel this step, and its rate
  double w_ = 0, w_previous_ = 0;  // the bridge's part of the contact displacement, now and a step ago
  long steps_ = 0;
  double u_ = 0, force_ = 0;
  bool airborne_ = false;
};

}  // namespace

std::unique_ptr<Vehicle> MakeSprungMass(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters& nm) {
  return std::make_unique<SprungMassVehicle>(c, b, nm);
}

void SprungMassAxles(const VehicleConfig& c, std::vector<double>* offsets, std::vector<double>* forces,
                     std::vector<double>* track_widths) {
  *offsets = {0.0};
  *forces = {c.get<SprungMassParameters>()->mass * kGravity};
  *track_widths = {0.0};
}

void ValidateSprungMass(const VehicleConfig& c, Problems* problems) {
  const SprungMassParameters& s = *c.get<SprungMassParameters>();
  CheckPositive(s.mass, "mass", problems);
  CheckPositive(s.stiffness, "stiffness", problems);
  CheckNotNegative(s.damping, "damping", problems);
}

}  // namespace brvean::vehicles
