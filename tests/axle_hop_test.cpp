// vehicles[].axle_hop: each wheel's unsprung mass its own dof between the
// tyre and the suspension, against results computed here without brvean:
// - a symmetric truck under the same road input at every wheel moves in pure
//   bounce: the two-dof quarter car (sprung M, unsprung m, suspension K_s,
//   C_s, tyre K_t, C_t) whose tyre-force frequency response is the test's
//   own complex 2 x 2 solve, at the body's and the hop resonance and between;
// - a two-axle truck (unequal axles, pitch and roll) over a bump under its
//   left wheels against the test's own RK4 of the 7-dof equations (h = 0.05
//   ms), tyre forces through the whole passage;
// - energy: without dampers and friction the vehicle's energy after the
//   bump stays constant (the trapezoidal rule conserves it), with interleaf
//   friction it decays;
// - in a coupled run, at rest on a flat road the forces stay static, and
//   over a bump the hop model's peak dynamic tyre force differs from the
//   paper's unit's (the hop mode is what makes the difference).
#include <gtest/gtest.h>

#include <complex>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "brvean/interaction_solver.h"
#include "brvean/rigid_truck.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

BridgeConfig Beam() {
  BridgeConfig b;
  b.type = BridgeType::kBeam;
  b.span = 20;
  return b;
}

VehicleConfig Truck(std::vector<double> axle_mass, std::vector<double> unsprung, std::vector<double> ks,
                    std::vector<double> kt, std::vector<double> cs, std::vector<double> ct, double mu) {
  VehicleConfig v;
  v.model = "two_axle_3d";
  v.speed = 15;
  v.axle_hop = true;
  RigidTruckParameters t;
  t.axle_offsets = {0.0, 4.0};
  t.track_width = 2.0;
  t.axle_mass = axle_mass;
  t.unsprung_mass = unsprung;
  t.tire_stiffness = kt;
  t.suspension_stiffness = ks;
  t.suspension_damping = cs;
  t.tire_damping = ct;
  t.interleaf_friction = mu;
  t.radius_of_gyration_pitch = 1.5;
  t.radius_of_gyration_roll = 0.8;
  v.parameters = t;
  return v;
}

// Drives the vehicle alone over a rigid road: u(t) downward per wheel and
// its rate; returns the tyre forces per step (steps x wheels).
template <class Road>
Eigen::MatrixXd Drive(Vehicle& v, double dt, int steps, Road road) {
  const int n = v.wheel_count();
  Eigen::MatrixXd p(steps, n), dp(n, n);
  Eigen::VectorXd u(n), rate(n), force(n);
  for (int k = 0; k < steps; ++k) {
    road((k + 1) * dt, &u, &rate);
    v.set_road(u, rate);
    v.predict();
    v.forces(u, force, dp);
    v.commit(u);
    p.row(k) = force.transpose();
  }
  return p;
}

// Pure bounce of a symmetric truck (equal axles, CG midway) under u = U sin
// w t at every wheel: the quarter car with the totals M = sum (axle -
// unsprung), m = sum unsprung, K_s, C_s, K_t, C_t. Its response to
// u = U e^(iwt): [K_s + iwC_s - w^2 M, -(K_s + iwC_s); -(K_s + iwC_s),
// K_s + K_t + iw(C_s + C_t) - w^2 m] (Z, z) = (0, (K_t + iwC_t) U), tyre force
// (K_t + iwC_t)(z - U). The simulated steady state (after 12 s; the slowest
// decay e^(-zeta w t) is e^-6 by then) projected on sin and cos over whole
// periods: magnitude within 1%, phase within 0.02 rad.
TEST(AxleHop, QuarterCarFrequencyResponse) {
  const VehicleConfig c = Truck({8000, 8000}, {600, 600}, {4e5, 4e5}, {2e6, 2e6}, {8000, 8000}, {1000, 1000}, 0.0);
  const double M = 2 * 7400, m = 1200, Ks = 8e5, Kt = 4e6, Cs = 16000, Ct = 2000, U = 0.002;
  const double hop_hz = std::sqrt((Ks + Kt) / m) / (2 * M_PI), body_hz = std::sqrt(Ks * Kt / (Ks + Kt) / M) / (2 * M_PI);
  std::printf("quarter car: body %.3f Hz, hop %.3f Hz\n", body_hz, hop_hz);
  for (double f : {body_hz, 3.0, hop_hz, 16.0}) {
    const double w = 2 * M_PI * f, dt = 0.0005;
    RigidTruckVehicle v(c, Beam(), {dt, 0.25, 0.5});
    const int periods = static_cast<int>(std::ceil(3.0 * f)), per = static_cast<int>(std::lround(1 / (f * dt)));
    const double fs = 1 / (per * dt);  // a frequency with a whole number of steps per period
    const double ws = 2 * M_PI * fs;
    const int settle = static_cast<int>(12.0 / dt), steps = settle + periods * per;
    const Eigen::MatrixXd p = Drive(v, dt, steps, [&](double t, Eigen::VectorXd* u, Eigen::VectorXd* r) {
      u->setConstant(U * std::sin(ws * t));
      r->setConstant(U * ws * std::cos(ws * t));
    });
    std::complex<double> a(0, 0);
    const double p0 = v.wheels()[0].force;
    for (int k = settle; k < steps; ++k) {
      const double t = (k + 1) * dt, d = p(k, 0) - p0;
      a += d * std::complex<double>(std::sin(ws * t), std::cos(ws * t));  // d = Re(A e^{iwt}) -> A = (a_s + i a_c)... below
    }
    a *= 2.0 / (periods * per);
    // d(t) = |A| sin(w t + phi): projections give a_s = |A| cos phi, a_c = |A| sin phi.
    const std::complex<double> i(0, 1), ks(Ks, ws * Cs), kt(Kt, ws * Ct);
    const std::complex<double> a11 = ks - ws * ws * M, a12 = -ks, a22 = ks + kt - ws * ws * m;
    const std::complex<double> z = kt * U * a11 / (a11 * a22 - a12 * a12);
    const std::complex<double> force = kt * (z - U) / 4.0;  // per wheel; u = U sin: force = Im(F e^{iwt})
    const double mag = std::abs(force), phase = std::arg(force);
    const double sim_mag = std::abs(a), sim_phase = std::atan2(a.imag(), a.real());
    std::printf("  %.3f Hz: tyre force amplitude %.2f N (closed form %.2f), phase %.4f (%.4f)\n", fs, sim_mag, mag,
                sim_phase, phase);
    EXPECT_NEAR(sim_mag, mag, 0.01 * mag) << fs;
    EXPECT_NEAR(std::remainder(sim_phase - phase, 2 * M_PI), 0.0, 0.02) << fs;
    // Pure bounce: every wheel the same.
    EXPECT_LE((p.col(3) - p.col(0)).cwiseAbs().maxCoeff(), 1e-6 * mag) << fs;
  }
}

// The 7 dofs (bounce Z, pitch th, roll ph of the body about its CG; z_a of
// each wheel), written from the physics: body node z_b,i = Z + l_i th + s_i ph
// (l_i ahead of the CG, s_i across), M_b diag(M, M r_p^2, M r_r^2);
// suspension S_i - S_st = k_s d + c_s d', d = z_b - z_a; tyre
// P_i - P_st = k_t (z_a - u) + c_t (z_a' - u');
// M_b q'' = -sum (1, l_i, s_i) (S_i - S_st), m z_a'' = (S - S_st) - (P - P_st).
struct SevenDof {
  double mb, ip, ir, m[4], ks[4], kt[4], cs[4], ct[4], l[4], s[4];
  // y = (q 3, z_a 4, q' 3, z_a' 4); u, ud per wheel.
  void rates(const double* y, const double* u, const double* ud, double* dy) const {
    double f[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      const double zb = y[0] + l[i] * y[1] + s[i] * y[2], zbd = y[7] + l[i] * y[8] + s[i] * y[9];
      const double sd = ks[i] * (zb - y[3 + i]) + cs[i] * (zbd - y[10 + i]);
      const double pd = kt[i] * (y[3 + i] - u[i]) + ct[i] * (y[10 + i] - ud[i]);
      f[0] -= sd, f[1] -= l[i] * sd, f[2] -= s[i] * sd;
      dy[10 + i] = (sd - pd) / m[i];
    }
    for (int j = 0; j < 7; ++j) dy[j] = y[7 + j];
    dy[7] = f[0] / mb, dy[8] = f[1] / ip, dy[9] = f[2] / ir;
  }
};

// A raised-cosine bump of 15 mm over 0.8 m at x = 3 m under the left wheels,
// the truck at 12 m/s, its front axle at x = 0 at t = 0.
double Bump(double x) { return x > 3.0 && x < 3.8 ? 0.0075 * (1 - std::cos(2 * M_PI * (x - 3.0) / 0.8)) : 0.0; }
double BumpSlope(double x) { return x > 3.0 && x < 3.8 ? 0.0075 * 2 * M_PI / 0.8 * std::sin(2 * M_PI * (x - 3.0) / 0.8) : 0.0; }

TEST(AxleHop, TruckOverABumpAgainstRungeKutta) {
  const VehicleConfig c = Truck({6000, 10000}, {500, 900}, {3e5, 8e5}, {1.8e6, 3.5e6}, {6000, 12000}, {500, 800}, 0.0);
  const double speed = 12, dt = 0.0005, duration = 2.0;
  RigidTruckVehicle v(c, Beam(), {dt, 0.25, 0.5});
  const double offsets[2] = {0.0, 4.0};
  // The road under wheel i (left wheels 0, 2) at t: downward u = -elevation.
  auto road = [&](double t, double* u, double* ud) {
    for (int i = 0; i < 4; ++i) {
      const double x = speed * t - offsets[i / 2];
      const bool left = i % 2 == 0;
      u[i] = left ? -Bump(x) : 0.0;
      ud[i] = left ? -BumpSlope(x) * speed : 0.0;
    }
  };
  const int steps = static_cast<int>(duration / dt);
  const Eigen::MatrixXd p = Drive(v, dt, steps, [&](double t, Eigen::VectorXd* u, Eigen::VectorXd* r) {
    road(t, u->data(), r->data());
  });
  // The test's own model and RK4.
  SevenDof sys;
  const double body_front = 6000 - 500, body_rear = 10000 - 900, mb = body_front + body_rear;
  const double cg = body_rear * 4.0 / mb;  // behind the front axle
  sys.mb = mb, sys.ip = mb * 1.5 * 1.5, sys.ir = mb * 0.8 * 0.8;
  for (int i = 0; i < 4; ++i) {
    const int a = i / 2;
    sys.m[i] = (a ? 900 : 500) / 2.0;
    sys.ks[i] = (a ? 8e5 : 3e5) / 2, sys.kt[i] = (a ? 3.5e6 : 1.8e6) / 2;
    sys.cs[i] = (a ? 12000 : 6000) / 2.0, sys.ct[i] = (a ? 800 : 500) / 2.0;
    sys.l[i] = cg - offsets[a];
    sys.s[i] = i % 2 == 0 ? -1.0 : 1.0;
  }
  double y[14] = {0}, k1[14], k2[14], k3[14], k4[14], tmp[14], u[4], ud[4];
  const int sub = 10;
  const double h = dt / sub;
  double worst = 0, peak_dynamic = 0;
  for (int k = 0; k < steps; ++k) {
    for (int j = 0; j < sub; ++j) {
      const double t = k * dt + j * h;
      auto eval = [&](double tt, const double* yy, double* out) {
        road(tt, u, ud);
        sys.rates(yy, u, ud, out);
      };
      eval(t, y, k1);
      for (int q = 0; q < 14; ++q) tmp[q] = y[q] + 0.5 * h * k1[q];
      eval(t + 0.5 * h, tmp, k2);
      for (int q = 0; q < 14; ++q) tmp[q] = y[q] + 0.5 * h * k2[q];
      eval(t + 0.5 * h, tmp, k3);
      for (int q = 0; q < 14; ++q) tmp[q] = y[q] + h * k3[q];
      eval(t + h, tmp, k4);
      for (int q = 0; q < 14; ++q) y[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
    }
    road((k + 1) * dt, u, ud);
    for (int i = 0; i < 4; ++i) {
      const double pd = sys.kt[i] * (y[3 + i] - u[i]) + sys.ct[i] * (y[10 + i] - ud[i]);
      worst = std::max(worst, std::abs(p(k, i) - v.wheels()[i].force - pd));
      peak_dynamic = std::max(peak_dynamic, std::abs(pd));
    }
  }
  std::printf("bump: peak dynamic tyre force %.1f N, worst difference to RK4 %.2f N (%.3f%%)\n", peak_dynamic, worst,
              100 * worst / peak_dynamic);
  EXPECT_GT(peak_dynamic, 1000.0);  // the bump matters
  EXPECT_LT(worst, 0.01 * peak_dynamic);
}

// Without dampers or friction the vehicle is linear and conservative: after
// the bump its energy stays constant to round-off (the trapezoidal rule
// conserves a linear system's energy). With interleaf friction (mu = 0.1) it
// decays: the leaves dissipate.
TEST(AxleHop, EnergyIsKeptWithoutLossesAndDissipatedByFriction) {
  for (double mu : {0.0, 0.1}) {
    const VehicleConfig c = Truck({6000, 10000}, {500, 900}, {3e5, 8e5}, {1.8e6, 3.5e6}, {}, {}, mu);
    const double speed = 12, dt = 0.001;
    RigidTruckVehicle v(c, Beam(), {dt, 0.25, 0.5});
    std::vector<double> energy;
    const int n = 4000;
    Eigen::VectorXd uu(4), rr(4), f(4);
    Eigen::MatrixXd dp(4, 4);
    for (int k = 0; k < n; ++k) {
      const double t = (k + 1) * dt;
      for (int i = 0; i < 4; ++i) {
        const double x = speed * t - (i / 2) * 4.0;
        uu(i) = i % 2 == 0 ? -Bump(x) : 0.0;
        rr(i) = i % 2 == 0 ? -BumpSlope(x) * speed : 0.0;
      }
      v.set_road(uu, rr);
      v.predict();
      v.forces(uu, f, dp);
      v.commit(uu);
      energy.push_back(v.energy());
    }
    // The rear axle leaves the bump at x = 7.8 m: t = 0.65 s.
    const double after = energy[700], end = energy[n - 1];
    std::printf("mu %.1f: energy after the bump %.3f J, 3.3 s later %.3f J\n", mu, after, end);
    EXPECT_GT(after, 1.0);
    if (mu == 0.0) EXPECT_NEAR(end, after, 1e-8 * after);
    else EXPECT_LT(end, 0.7 * after);
  }
}

std::string CrossingConfig(bool hop, const std::string& features, const std::string& vehicle = "rigid_3axle") {
  return std::string("bridge: {type: beam, span: 20.0, flexural_rigidity: 1.445e10, mass_per_length: 8613.5, "
                     "mesh: {longitudinal: 20}}\n") +
         "vehicles: [{include: vehicles/" + vehicle + ".yaml, speed: 15.0, axle_hop: " + (hop ? "true" : "false") + "}]\n" +
         "road: {approach: 10.0, roughness: {model: none}" + features + "}\n" +
         "analysis: {time_step: 0.001, method: modal, modes: 10, free_vibration: 0.2}\n" +
         "outputs: {sections: [{name: m, x: 10.0}]}\n";
}

SimulationResult Crossing(bool hop, const std::string& features, const std::string& vehicle = "rigid_3axle") {
  ConfigDocument doc = ConfigDocumentFromString(CrossingConfig(hop, features, vehicle),
                                                std::string(BRVEAN_SOURCE_DIR) + "/configs/axle_hop_test.yaml");
  ExpandVehicleIncludes(&doc);
  return Simulate(ParseConfig(doc));
}

// Coupled runs of the three-axle truck: on a smooth road before the bridge
// the forces are static (the state starts in equilibrium); over a 20 mm
// bump at 5 m the two models' peak dynamic tyre forces differ (printed).
TEST(AxleHop, CoupledRunsStartAtRestAndSeeTheHopMode) {
  const SimulationResult smooth = Crossing(true, "");
  const int before = static_cast<int>(5.0 / 15.0 / 0.001);  // front axle still on the approach
  double drift = 0;
  for (int k = 0; k < before; ++k)
    for (int j = 0; j < smooth.wheel_forces.cols(); ++j)
      drift = std::max(drift, std::abs(smooth.wheel_forces(k, j) - smooth.wheel_forces(0, j)));
  EXPECT_LT(drift, 1e-6 * smooth.wheel_forces(0, 0));
  const std::string bump = ", features: [{type: bump, x: 5.0, length: 1.0, height: 0.02}]";
  const SimulationResult hop = Crossing(true, bump), unit = Crossing(false, bump);
  auto peak_dynamic = [](const SimulationResult& r) {
    double p = 0;
    for (int j = 0; j < r.axle_forces.cols(); ++j)
      p = std::max(p, (r.axle_forces.col(j).array() - r.axle_forces(0, j)).abs().maxCoeff());
    return p;
  };
  const double ph = peak_dynamic(hop), pu = peak_dynamic(unit);
  std::printf("20 mm bump: peak dynamic axle force, axle hop %.1f kN, the paper's unit %.1f kN (x%.2f)\n", ph / 1e3,
              pu / 1e3, ph / pu);
  EXPECT_GT(ph, 1e3);
  EXPECT_GT(std::abs(ph - pu), 0.1 * pu);

  // The tractor-semitrailer (two bodies, the kingpin's reduced coordinates)
  // with axle hop: at rest before the bridge, and its wheels' forces sum to
  // the stated axle loads there (39.5 t); over the bump its hop shows too.
  const SimulationResult semi = Crossing(true, "", "tractor_3s2");
  double semi_drift = 0, total = 0;
  for (int j = 0; j < semi.wheel_forces.cols(); ++j) total += semi.wheel_forces(0, j);
  for (int k = 0; k < before; ++k)
    for (int j = 0; j < semi.wheel_forces.cols(); ++j)
      semi_drift = std::max(semi_drift, std::abs(semi.wheel_forces(k, j) - semi.wheel_forces(0, j)));
  EXPECT_LT(semi_drift, 1e-6 * total);
  EXPECT_NEAR(total, 39500 * kGravity, 0.01 * 39500 * kGravity);
  const double semi_hop = peak_dynamic(Crossing(true, bump, "tractor_3s2"));
  const double semi_unit = peak_dynamic(Crossing(false, bump, "tractor_3s2"));
  std::printf("20 mm bump, 3S2: peak dynamic axle force, axle hop %.1f kN, the paper's unit %.1f kN\n", semi_hop / 1e3,
              semi_unit / 1e3);
  EXPECT_GT(std::abs(semi_hop - semi_unit), 0.1 * semi_unit);
}

// The road sensitivities (RoadSensitivity) of runs with axle hop, by the
// tangent-linear model, against central differences of the forward run
// itself (coupling to 1e-12), the 20 m beam, knots every 0.5 m (a smooth
// random profile, +-5 mm), modal, for the three-axle truck with its tyre
// dampers and the 3S2 with tyre and suspension dampers on both bodies. The
// hop model's dampers act on its dofs, so with no interleaf friction the run
// is linear in the road (the tyres stay on it): h = 0.1 mm, and tangent and
// difference agree to the solvers' tolerances (measured 3e-7 and 4e-8;
// required 1e-6; at h = 1e-5 the forces' 1e-10 Newton tolerance over h
// already gives 9e-6). With interleaf friction the tangent is the derivative
// on the branches the leaves took: the +-h runs cross branch switches
// (6% and 9% at h = 1e-5), and the difference converges to the tangent as h
// shrinks (measured 1.6e-5 and 9e-6 at h = 1e-7; required 1e-3).
Config KnotRoadCrossing(const std::string& vehicle, double friction) {
  ConfigDocument doc = ConfigDocumentFromString(CrossingConfig(true, "", vehicle),
                                                std::string(BRVEAN_SOURCE_DIR) + "/configs/axle_hop_test.yaml");
  ExpandVehicleIncludes(&doc);
  Config c = ParseConfig(doc);
  auto set_friction = [friction](RigidTruckParameters& t) {
    t.interleaf_friction = friction;
    t.interleaf_friction_per_axle.clear();
  };
  if (auto* t = c.vehicles[0].get<RigidTruckParameters>()) set_friction(*t);
  if (auto* ts = c.vehicles[0].get<TractorSemitrailerParameters>()) {
    set_friction(ts->tractor);
    set_friction(ts->trailer);
  }
  c.analysis.coupling_tolerance = 1e-12;
  c.analysis.coupling_max_iterations = 200;
  RoughnessConfig& r = c.road.roughness;
  r.model = RoughnessModel::kKnots;
  const double x0 = -c.road.approach, x1 = c.bridge.span + 13.0 + 1.0;
  const int n = static_cast<int>(std::round((x1 - x0) / 0.5)) + 1;
  for (int i = 0; i < n; ++i) {
    r.profile_x.push_back(x0 + i * (x1 - x0) / (n - 1));
    r.profile_elevation.push_back(0.005 * std::sin(1.7 * i) * std::cos(0.37 * i));
  }
  return c;
}

TEST(AxleHop, RoadSensitivitiesMatchFiniteDifferences) {
  for (const char* vehicle : {"rigid_3axle", "tractor_3s2"})
    for (double mu : {0.0, 0.1}) {
      const Config c = KnotRoadCrossing(vehicle, mu);
      ASSERT_TRUE(RoadSensitivitySupported(c)) << vehicle;
      const int nk = static_cast<int>(c.road.roughness.profile_x.size());
      RoadSensitivity s;
      for (int j = 0; j < nk; ++j) s.knots.push_back(j);
      const auto prepared = PrepareBridge(c);
      // Its cost, printed (not asserted): one run with all knots' columns
      // against one plain run (finite differences take one per knot).
      const auto t0 = std::chrono::steady_clock::now();
      const SimulationResult tl = Simulate(c, prepared.get(), &s);
      const auto t1 = std::chrono::steady_clock::now();
      Simulate(c, prepared.get());
      const auto t2 = std::chrono::steady_clock::now();
      std::printf("axle hop, %s: %d knots, tangent run / plain run %.2f\n", vehicle, nk,
                  std::chrono::duration<double>(t1 - t0).count() / std::chrono::duration<double>(t2 - t1).count());
      double worst = 0;
      for (int j : {12, 30, 50, 70}) {  // the approach, the span twice, behind the bridge (the trailer's axles)
        const double h = mu == 0 ? 1e-4 : 1e-7;
        Config cp = c, cm = c;
        cp.road.roughness.profile_elevation[j] += h;
        cm.road.roughness.profile_elevation[j] -= h;
        const SimulationResult rp = Simulate(cp, prepared.get()), rm = Simulate(cm, prepared.get());
        for (size_t o = 0; o < tl.output_columns.size(); ++o) {
          const Eigen::VectorXd fd = (rp.outputs.col(o) - rm.outputs.col(o)) / (2 * h);
          const Eigen::VectorXd t = tl.output_sensitivity[o].row(j).transpose();
          ASSERT_GT(fd.norm(), 0.0);
          worst = std::max(worst, (fd - t).norm() / fd.norm());
        }
      }
      std::printf("axle hop, %s, friction %.1f: road sensitivity, tangent vs difference %.3g\n", vehicle, mu, worst);
      EXPECT_LT(worst, mu == 0 ? 1e-6 : 1e-3) << vehicle << " " << mu;
    }
}

}  // namespace
}  // namespace brvean
