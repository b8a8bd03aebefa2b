// Invariants of the BRVEAN two-axle vehicle (rigid-body equations, see
// docs/vehicle.md) and of the single sprung mass.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "brvean/rigid_truck.h"

namespace brvean {
namespace {

VehicleConfig Truck(double unsprung_front, double unsprung_rear, double mu) {
  VehicleConfig v;
  v.model = "two_axle_3d";
  v.speed = 10;
  RigidTruckParameters t;
  t.axle_offsets = {0.0, 4.6};
  t.track_width = 2.0;
  t.axle_mass = {6520, 8860};
  t.unsprung_mass = {unsprung_front, unsprung_rear};
  t.tire_stiffness = {3.25e6, 3.25e6};
  t.suspension_stiffness = {4.709e5, 7.946e5};
  t.interleaf_friction = mu;
  v.parameters = t;
  return v;
}

BridgeConfig Deck() {
  BridgeConfig b;
  b.type = BridgeType::kSlabOnGirder;
  b.width = 9.326;
  return b;
}

// Static loads are the weighbridge axle loads, m_axle g, split between the
// wheels, wherever the centre of gravity sits (it moves with the unsprung
// split); and at rest on a flat road the vehicle stays there, P = P_st.
TEST(TwoAxleVehicle, StaticAxleLoadsForAnyCentreOfGravity) {
  for (const auto& [uf, ur] : {std::pair{500.0, 500.0}, {200.0, 1500.0}, {1500.0, 200.0}}) {
    TwoAxleVehicle v(Truck(uf, ur, 0.1), Deck(), {0.001, 0.25, 0.5});
    EXPECT_NEAR(v.wheels()[0].force + v.wheels()[1].force, 6520 * kGravity, 1e-9);
    EXPECT_NEAR(v.wheels()[2].force + v.wheels()[3].force, 8860 * kGravity, 1e-9);
    // CG of the body (sprung part): S * W_rear_body / W_body behind the front axle.
    EXPECT_NEAR(v.front_axle_to_cg(), 4.6 * (8860 - ur) / (15380 - uf - ur), 1e-12);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(4), p(4);
    Eigen::MatrixXd dp(4, 4);
    for (int step = 0; step < 100; ++step) {
      v.predict();
      v.forces(u, p, dp);
      v.commit(u);
    }
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(p(i), v.wheels()[i].force, 1e-9 * p(i));
    EXPECT_NEAR(v.response().body_displacement, 0.0, 1e-15);
  }
}

// A uniform vertical acceleration of the four wheel nodes is a pure bounce of
// the rigid body (q'' = (1, 0, 0)); the inertia force it needs is the total
// mass M_vt = sum(axle_mass) (the printed Eqs. 8-15 fail this check;
// docs/vehicle.md). Its pitch and roll components are the first moments of the
// node masses about the body's CG.
TEST(TwoAxleVehicle, UniformNodeAccelerationNeedsTotalMass) {
  const TwoAxleVehicle v(Truck(500, 500, 0.1), Deck(), {0.001, 0.25, 0.5});
  const Eigen::Matrix<double, 4, 3> a = v.node_map();
  const Eigen::Vector3d q = a.colPivHouseholderQr().solve(Eigen::Vector4d::Ones());
  EXPECT_NEAR((a * q - Eigen::Vector4d::Ones()).norm(), 0.0, 1e-12);
  const Eigen::Vector3d force = v.mass_matrix() * q;
  EXPECT_NEAR(force(0), 15380.0, 1e-9);
  const double l = v.front_axle_to_cg();
  EXPECT_NEAR(force(1), 500 * l - 500 * (4.6 - l), 1e-9);
  EXPECT_NEAR(force(2), 0.0, 1e-9);
}

// mu = 0 and no damping: the free vehicle on a rigid smooth road is a linear
// undamped system, and average-acceleration Newmark conserves its energy
// (kinetic + elastic) exactly (to round-off) over any number of steps.
TEST(TwoAxleVehicle, FreeVibrationConservesEnergyWithoutFriction) {
  TwoAxleVehicle v(Truck(500, 900, 0.0), Deck(), {0.002, 0.25, 0.5});
  v.set_velocity(Eigen::Vector3d(0.2, 0.05, -0.03));
  const double e0 = v.energy();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(4), p(4);
  Eigen::MatrixXd dp(4, 4);
  double worst = 0;
  for (int step = 0; step < 5000; ++step) {
    v.predict();
    v.forces(u, p, dp);
    v.commit(u);
    worst = std::max(worst, std::abs(v.energy() / e0 - 1));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::abs(v.response().pitch), 0.0);  // it did move
}

// With friction the same motion dissipates energy (Veletsos & Huang).
TEST(TwoAxleVehicle, InterleafFrictionDissipates) {
  // Bounce amplitude over the first and the last second of 10 s.
  auto amplitudes = [](double mu) {
    TwoAxleVehicle v(Truck(500, 900, mu), Deck(), {0.002, 0.25, 0.5});
    v.set_velocity(Eigen::Vector3d(0.3, 0.0, 0.0));
    Eigen::VectorXd u = Eigen::VectorXd::Zero(4), p(4);
    Eigen::MatrixXd dp(4, 4);
    double first = 0, last = 0;
    for (int step = 0; step < 5000; ++step) {
      v.predict();
      v.forces(u, p, dp);
      v.commit(u);
      const double z = std::abs(v.response().body_displacement);
      if (step < 500) first = std::max(first, z);
      if (step >= 4500) last = std::max(last, z);
    }
    return std::pair{first, last};
  };
  const auto [first0, last0] = amplitudes(0.0);
  EXPECT_NEAR(last0 / first0, 1.0, 0.05);  // no friction: no decay
  const auto [first, last] = amplitudes(0.2);
  EXPECT_LT(last, 0.5 * first);
}

// The same body on three axles (a rigid truck with a tandem): statically
// indeterminate, the stated axle loads are the units' preloads and the CG the
// resultant of the body's shares, so at rest on a flat road the forces stay
// at the stated loads and the body does not move; without friction the free
// vehicle conserves its energy (as with two axles).
TEST(RigidTruckVehicle, ThreeAxlesRestOnTheirStatedLoadsAndConserveEnergy) {
  VehicleConfig v = Truck(500, 900, 0.0);
  RigidTruckParameters& t = *v.get<RigidTruckParameters>();
  t.axle_offsets = {0.0, 4.2, 5.55};
  t.axle_mass = {6000, 9000, 9500};
  t.unsprung_mass = {600, 800, 850};
  t.tire_stiffness = {1.8e6, 3.5e6, 3.5e6};
  t.suspension_stiffness = {3.0e5, 1.0e6, 1.1e6};
  RigidTruckVehicle truck(v, Deck(), {0.002, 0.25, 0.5});
  ASSERT_EQ(truck.wheel_count(), 6);
  // CG: sum of body shares x offset / sum of shares.
  EXPECT_NEAR(truck.front_axle_to_cg(), (8200 * 4.2 + 8650 * 5.55) / (5400 + 8200 + 8650), 1e-12);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(6), p(6);
  Eigen::MatrixXd dp(6, 6);
  for (int step = 0; step < 200; ++step) {
    truck.predict();
    truck.forces(u, p, dp);
    truck.commit(u);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p(2 * k) + p(2 * k + 1), t.axle_mass[k] * kGravity, 1e-9 * p(2 * k)) << k;
  EXPECT_NEAR(truck.response().body_displacement, 0.0, 1e-15);
  EXPECT_NEAR(truck.response().pitch, 0.0, 1e-15);
  truck.set_velocity(Eigen::Vector3d(0.2, 0.05, -0.03));
  const double e0 = truck.energy();
  double worst = 0;
  for (int step = 0; step < 3000; ++step) {
    truck.predict();
    truck.forces(u, p, dp);
    truck.commit(u);
    worst = std::max(worst, std::abs(truck.energy() / e0 - 1));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::abs(truck.response().pitch), 0.0);
}

}  // namespace
}  // namespace brvean
