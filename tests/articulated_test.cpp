// Articulated and damped vehicles: tractor_semitrailer_3d and the
// tire / suspension viscous dampers.
//  - statics: at rest the stated axle loads hold, and they are in equilibrium
//    with the bodies' weights: A' P_st = g M_q e (e the generalized
//    coordinates of a uniform unit translation; an identity of gravity in
//    any coordinates, independent of how the model places its CGs);
//  - the reduced coordinates against a second derivation: the two bodies
//    free (6 coordinates) with the kingpin as constraints (Lagrange
//    multipliers, the constrained eigenproblem on the constraints' null
//    space computed by an SVD): the same bounce / pitch / roll frequencies;
//  - free vibration without friction or damping conserves energy;
//  - over a bump on a rigid road, with dampers, against an independent
//    integrator written here (RK4 on the Lagrange-multiplier form with the
//    massless tire-suspension junctions as first-order states);
//  - on a beam at crawl speed the articulated truck is its moving forces.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "brvean/interaction_solver.h"
#include "brvean/rigid_truck.h"
#include "brvean/road_profile.h"
#include "config/config_loader.h"
#include "small_deck.h"

namespace brvean {
namespace {

RigidTruckParameters Body(std::vector<double> offsets, std::vector<double> mass, std::vector<double> unsprung,
                          double kt, double ks, double track, double rp, double rr) {
  RigidTruckParameters b;
  b.axle_offsets = offsets;
  b.axle_mass = mass;
  b.unsprung_mass = unsprung;
  b.tire_stiffness.assign(offsets.size(), kt);
  b.suspension_stiffness.assign(offsets.size(), ks);
  b.track_width = track;
  b.radius_of_gyration_pitch = rp;
  b.radius_of_gyration_roll = rr;
  return b;
}

// A 3S2 (steer axle, drive tandem, trailer tandem), 39.5 t.
VehicleConfig Semitrailer(double tire_damping = 0.0, double suspension_damping = 0.0) {
  TractorSemitrailerParameters ts;
  ts.tractor = Body({0.0, 3.6, 4.9}, {5500, 8500, 8500}, {600, 1000, 1000}, 1.8e6, 6.0e5, 2.0, 1.2, 0.8);
  ts.tractor.suspension_stiffness[0] = 3.0e5;
  ts.tractor.body_mass = 5200;
  ts.trailer = Body({11.6, 12.9}, {8500, 8500}, {800, 800}, 3.5e6, 1.0e6, 2.0, 3.5, 0.9);
  ts.kingpin = 4.25;
  for (RigidTruckParameters* b : {&ts.tractor, &ts.trailer}) {
    b->tire_damping.assign(b->axle_mass.size(), tire_damping);
    b->suspension_damping.assign(b->axle_mass.size(), suspension_damping);
  }
  VehicleConfig v;
  v.model = "tractor_semitrailer_3d";
  v.speed = 10;
  v.parameters = ts;
  return v;
}

BridgeConfig Deck() {
  BridgeConfig b;
  b.type = BridgeType::kSlabOnGirder;
  b.width = 8.0;
  return b;
}

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

// Per-wheel series stiffness and the 6-coordinate description: tractor
// (Z_t, theta_t, phi_t) at its CG, trailer (Z_s, theta_s, phi_s) at its CG;
// a wheel's node row b_i; the body mass matrix with the axle masses at the
// nodes; the kingpin constraints C q = 0 (vertical displacement continuous,
// roll common).
struct Free {
  Mat mass, rows, constraints;
  Vec k_tire, k_susp, p_static;
};

Free FreeBodies(const VehicleConfig& v, const TractorSemitrailerVehicle& model) {
  const TractorSemitrailerParameters& ts = *v.get<TractorSemitrailerParameters>();
  const double xt = model.tractor_cg(), xs = model.trailer_cg(), xk = ts.kingpin;
  Free f;
  f.mass = Mat::Zero(6, 6);
  const double mt = model.tractor_mass(), ms = model.trailer_mass();
  f.mass.diagonal() << mt, mt * std::pow(*ts.tractor.radius_of_gyration_pitch, 2),
      mt * std::pow(*ts.tractor.radius_of_gyration_roll, 2), ms, ms * std::pow(*ts.trailer.radius_of_gyration_pitch, 2),
      ms * std::pow(*ts.trailer.radius_of_gyration_roll, 2);
  const int nt = 3, n = 2 * (3 + 2);
  f.rows = Mat::Zero(n, 6);
  f.k_tire.resize(n);
  f.k_susp.resize(n);
  f.p_static.resize(n);
  for (int i = 0; i < n; ++i) {
    const bool tractor = i / 2 < nt;
    const RigidTruckParameters& b = tractor ? ts.tractor : ts.trailer;
    const int axle = tractor ? i / 2 : i / 2 - nt;
    const double s = (i % 2 == 0 ? -0.5 : 0.5) * b.track_width, x = b.axle_offsets[axle];
    const int o = tractor ? 0 : 3;
    f.rows(i, o) = 1;
    f.rows(i, o + 1) = (tractor ? xt : xs) - x;  // ahead of the body's CG
    f.rows(i, o + 2) = s;
    f.mass += b.unsprung_mass[axle] / 2 * f.rows.row(i).transpose() * f.rows.row(i);
    f.k_tire(i) = b.tire_stiffness[axle] / 2;
    f.k_susp(i) = b.suspension_stiffness[axle] / 2;
    f.p_static(i) = b.axle_mass[axle] * kGravity / 2;
  }
  f.constraints = Mat::Zero(2, 6);
  f.constraints.row(0) << 1, xt - xk, 0, -1, -(xs - xk), 0;
  f.constraints.row(1) << 0, 0, 1, 0, 0, -1;
  return f;
}

// `steps` steps on a rigid flat road; the last step's wheel forces.
Vec RunOnFlatRoad(Vehicle* model, int steps) {
  const int n = model->wheel_count();
  Vec u = Vec::Zero(n), p(n);
  Mat dp(n, n);
  for (int step = 0; step < steps; ++step) {
    model->predict();
    model->forces(u, p, dp);
    model->commit(u);
  }
  return p;
}

Vec SortedFrequencies(const Mat& k, const Mat& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat> es(k, m);
  Vec f = es.eigenvalues().cwiseSqrt() / (2 * M_PI);
  std::sort(f.data(), f.data() + f.size());
  return f;
}

TEST(TractorSemitrailer, RestsOnItsStatedLoadsInEquilibriumWithGravity) {
  const VehicleConfig v = Semitrailer();
  TractorSemitrailerVehicle model(v, Deck(), {0.002, 0.25, 0.5});
  ASSERT_EQ(model.wheel_count(), 10);
  const std::vector<double> stated = {5500, 8500, 8500, 8500, 8500};
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(model.wheels()[i].force, stated[i / 2] * kGravity / 2, 1e-9);
  // Gravity's generalized force is g M_q e, e = (1, 0, 0, 0) (every point
  // moves down by 1); equilibrium with the preloads: A' P_st.
  Eigen::Vector4d p_gen = Eigen::Vector4d::Zero();
  for (int i = 0; i < 10; ++i) p_gen += model.node_map().row(i).transpose() * model.wheels()[i].force;
  const Eigen::Vector4d gravity = kGravity * model.mass_matrix().col(0);
  std::printf("semitrailer statics: |A'P - g M e| = %.3g N (N m), kingpin %.1f N\n", (p_gen - gravity).norm(),
              model.kingpin_load());
  EXPECT_LT((p_gen - gravity).norm(), 1e-9 * gravity(0));
  EXPECT_NEAR(gravity(0), 39500 * kGravity, 1e-8);
  // Kingpin load by the tractor's vertical equilibrium: its axles' sprung
  // shares minus its body.
  EXPECT_NEAR(model.kingpin_load(), (5500 + 8500 + 8500 - 2600 - 5200) * kGravity, 1e-8);
  // At rest on a flat road it stays there.
  const Vec p = RunOnFlatRoad(&model, 200);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(p(i), model.wheels()[i].force, 1e-9 * p(i));
}

TEST(TractorSemitrailer, ReducedCoordinatesMatchLagrangeMultipliers) {
  const VehicleConfig v = Semitrailer();
  TractorSemitrailerVehicle model(v, Deck(), {0.002, 0.25, 0.5});
  const Free f = FreeBodies(v, model);
  const Vec k_series = (f.k_tire.array() * f.k_susp.array() / (f.k_tire + f.k_susp).array()).matrix();
  // The kingpin's constraints by their null space (SVD): q = N r.
  Eigen::JacobiSVD<Mat> svd(f.constraints, Eigen::ComputeFullV);
  const Mat null = svd.matrixV().rightCols(4);
  const Mat k6 = f.rows.transpose() * k_series.asDiagonal() * f.rows;
  const Vec lagrange = SortedFrequencies(null.transpose() * k6 * null, null.transpose() * f.mass * null);
  const Mat a = model.node_map();
  const Vec reduced = SortedFrequencies(a.transpose() * k_series.asDiagonal() * a, Mat(model.mass_matrix()));
  std::printf("semitrailer frequencies (Hz): reduced %.4f %.4f %.4f %.4f, Lagrange %.4f %.4f %.4f %.4f\n",
              reduced(0), reduced(1), reduced(2), reduced(3), lagrange(0), lagrange(1), lagrange(2), lagrange(3));
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(reduced(j), lagrange(j), 1e-10 * lagrange(j));
  // Body modes of a loaded truck: 1 to 4 Hz.
  EXPECT_GT(reduced(0), 0.8);
  EXPECT_LT(reduced(3), 5.0);
}

TEST(TractorSemitrailer, FreeVibrationConservesEnergy) {
  TractorSemitrailerVehicle model(Semitrailer(), Deck(), {0.002, 0.25, 0.5});
  model.set_velocity(Eigen::Vector4d(0.2, 0.05, -0.03, 0.04));
  const double e0 = model.energy();
  double worst = 0;
  for (int step = 0; step < 5000; ++step) {
    RunOnFlatRoad(&model, 1);
    worst = std::max(worst, std::abs(model.energy() / e0 - 1));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::abs(model.coordinates()(3)), 0.0);
}

// A smooth bump (raised cosine, 3 cm over 0.6 m) at x = 3 m, the front axle
// at x = 0 at t = 0, 10 m/s: wheel positions x - offset.
struct Bump {
  double elevation(double x) const {
    return x > 3 && x < 3.6 ? 0.015 * (1 - std::cos(2 * M_PI * (x - 3) / 0.6)) : 0.0;
  }
  double slope(double x) const {
    return x > 3 && x < 3.6 ? 0.015 * 2 * M_PI / 0.6 * std::sin(2 * M_PI * (x - 3) / 0.6) : 0.0;
  }
};

// RK4 on the free bodies with Lagrange multipliers (the constraints are
// linear and fixed: [M C'; C 0] [q''; lambda] = [Q; 0]) and the junctions
// d_s' = (k_t (f - d_s) + c_t f' - k_s d_s) / (c_t + c_s), f = z - u the unit's
// compression, P = P_st + k_s d_s + c_s d_s'. Returns the wheel forces at the
// sample times.
Mat Reference(const VehicleConfig& v, const TractorSemitrailerVehicle& model, double ct, double cs, double h,
              const std::vector<double>& times) {
  const Free f = FreeBodies(v, model);
  const int n = static_cast<int>(f.rows.rows());
  Vec offsets(n);
  for (int i = 0; i < n; ++i) offsets(i) = model.wheels()[i].offset;
  Mat kkt = Mat::Zero(8, 8);
  kkt.topLeftCorner(6, 6) = f.mass;
  kkt.topRightCorner(6, 2) = f.constraints.transpose();
  kkt.bottomLeftCorner(2, 6) = f.constraints;
  const Eigen::FullPivLU<Mat> lu(kkt);
  const Bump bump;
  // State: q (6), q' (6), d_s (n).
  auto forces = [&](double t, const Vec& y, Vec* ds_rate) {
    Vec p(n);
    ds_rate->resize(n);
    for (int i = 0; i < n; ++i) {
      const double x = 10 * t - offsets(i);
      const double u = -bump.elevation(x), ud = -bump.slope(x) * 10;
      const double fz = f.rows.row(i).dot(y.head(6)) - u, fd = f.rows.row(i).dot(y.segment(6, 6)) - ud;
      const double ds = y(12 + i);
      (*ds_rate)(i) = (f.k_tire(i) * (fz - ds) + ct * fd - f.k_susp(i) * ds) / (ct + cs);
      p(i) = f.p_static(i) + f.k_susp(i) * ds + cs * (*ds_rate)(i);
    }
    return p;
  };
  auto rhs = [&](double t, const Vec& y) {
    Vec rate;
    const Vec p = forces(t, y, &rate);
    Vec b = Vec::Zero(8);
    b.head(6) = f.rows.transpose() * (f.p_static - p);
    const Vec sol = lu.solve(b);
    Vec dy(12 + n);
    dy << y.segment(6, 6), sol.head(6), rate;
    return dy;
  };
  Vec y = Vec::Zero(12 + n);
  Mat out(times.size(), n);
  double t = 0;
  for (size_t s = 0; s < times.size(); ++s) {
    while (t < times[s] - 1e-12) {
      const Vec k1 = rhs(t, y), k2 = rhs(t + h / 2, y + h / 2 * k1), k3 = rhs(t + h / 2, y + h / 2 * k2),
                k4 = rhs(t + h, y + h * k3);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    Vec rate;
    out.row(s) = forces(t, y, &rate).transpose();
  }
  return out;
}

// brvean's model driven by the same road: forces at every 10 ms.
Mat Brvean(const VehicleConfig& v, double dt, std::vector<double>* times) {
  TractorSemitrailerVehicle model(v, Deck(), {dt, 0.25, 0.5});
  const int n = model.wheel_count();
  const Bump bump;
  Vec u(n), rate(n), p(n);
  Mat dp(n, n);
  const int steps = static_cast<int>(std::lround(2.5 / dt)), every = static_cast<int>(std::lround(0.01 / dt));
  Mat out(steps / every, n);
  times->clear();
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    for (int i = 0; i < n; ++i) {
      const double x = 10 * t - model.wheels()[i].offset;
      u(i) = -bump.elevation(x);
      rate(i) = -bump.slope(x) * 10;
    }
    model.set_road(u, rate);
    model.predict();
    model.forces(u, p, dp);
    model.commit(u);
    if (k % every == 0) {
      out.row(k / every - 1) = p.transpose();
      times->push_back(t);
    }
  }
  return out;
}

TEST(TractorSemitrailer, DampedBumpAgainstAnIndependentIntegrator) {
  // Dampers per axle (both wheels): tire 2 kN s/m, suspension 20 kN s/m.
  const double ct = 2e3, cs = 2e4;
  const VehicleConfig v = Semitrailer(ct, cs);
  TractorSemitrailerVehicle model(v, Deck(), {0.001, 0.25, 0.5});
  ASSERT_TRUE(model.damped());
  std::vector<double> times;
  const Mat coarse = Brvean(v, 0.001, &times);
  const Mat fine = Brvean(v, 0.0005, &times);
  const Mat reference = Reference(v, model, ct / 2, cs / 2, 2.5e-5, times);
  Mat dynamic = reference;
  for (int i = 0; i < dynamic.cols(); ++i) dynamic.col(i).array() -= model.wheels()[i].force;
  const double peak = dynamic.cwiseAbs().maxCoeff();
  const double e1 = (coarse - reference).cwiseAbs().maxCoeff(), e2 = (fine - reference).cwiseAbs().maxCoeff();
  std::printf("semitrailer over a bump, dampers: peak dynamic force %.0f N; error dt 1 ms %.3g, 0.5 ms %.3g of it "
              "(ratio %.2f)\n", peak, e1 / peak, e2 / peak, e1 / e2);
  // Second order in time: halving dt quarters the error (3..5.5 allows the
  // bump's kinks in the road's second derivative); at 0.5 ms within 1%.
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.5);
  EXPECT_LT(e2, 0.01 * peak);
  EXPECT_GT(peak, 0.1 * 8500 * kGravity / 2);  // the bump excites it
  // Damping dissipates: in the last 0.3 s (0.85 s after the last axle's
  // bump) the dynamic forces are under a third of their peak.
  const Mat tail = coarse.bottomRows(30);
  double late = 0;
  for (int i = 0; i < tail.cols(); ++i)
    late = std::max(late, (tail.col(i).array() - model.wheels()[i].force).abs().maxCoeff());
  std::printf("  late dynamic force %.3g of the peak\n", late / peak);
  EXPECT_LT(late, peak / 3);
}

// Without dampers the same integrator (junction algebraic: P = P_st + k_ts f)
// is the undamped unit; a damped run with tiny dampers approaches it.
TEST(DampedUnit, VanishingDampersGiveTheUndampedUnit) {
  std::vector<double> times;
  const Mat undamped = Brvean(Semitrailer(), 0.001, &times);
  const Mat tiny = Brvean(Semitrailer(1e-3, 1e-3), 0.001, &times);
  const double peak = (undamped.rowwise() - undamped.row(0)).cwiseAbs().maxCoeff();
  const double diff = (undamped - tiny).cwiseAbs().maxCoeff();
  std::printf("dampers 1e-3 N s/m vs none: %.3g of the peak force change\n", diff / peak);
  EXPECT_LT(diff, 1e-6 * peak);
}

// With friction and dampers, free vibration loses energy, never gains it
// beyond round-off of the trapezoidal junction.
TEST(DampedUnit, FrictionAndDampersDissipate) {
  VehicleConfig v = Semitrailer(2e3, 2e4);
  for (RigidTruckParameters* b : {&v.get<TractorSemitrailerParameters>()->tractor,
                                  &v.get<TractorSemitrailerParameters>()->trailer})
    b->interleaf_friction = 0.1;
  TractorSemitrailerVehicle model(v, Deck(), {0.002, 0.25, 0.5});
  model.set_velocity(Eigen::Vector4d(0.3, 0.05, -0.03, 0.04));
  const double e0 = model.energy();
  RunOnFlatRoad(&model, 2000);
  std::printf("friction 0.1 + dampers: energy after 4 s %.3g of the initial\n", model.energy() / e0);
  EXPECT_LT(model.energy(), 0.05 * e0);
}

Config FromYaml(const std::string& text) { return ParseConfig(ConfigDocumentFromString(text, "articulated.yaml")); }

const std::string kBeam = R"(bridge:
  type: beam
  span: 30.0
  flexural_rigidity: 1.2e12
  mass_per_length: 15000
  mesh: {longitudinal: 30}
road: {approach: 20.0}
analysis: {time_step: 0.01, free_vibration: 0.1}
outputs:
  sections: [{name: mid, x: 15.0}]
)";

// At 1 m/s on a smooth road the truck's dynamics vanish, and those of a
// three-axle truck meeting it at 1.5 m/s: the midspan moment is that of
// their stated axle loads as moving forces (the static sum) (the bridge's own
// dynamic response at crawl speed). The beam is made very stiff
// (EI = 1.2e12 N m^2, 0.2 mm under the truck) because a real one redistributes the
// tandems' loads by its deflection under a stiff truck (static interaction,
// ~1% on a 2 mm deflection): a physical effect, not the one tested here.
TEST(TractorSemitrailer, CrawlSpeedMeetingTrafficIsItsMovingForces) {
  const std::string truck = R"(vehicles:
  - model: tractor_semitrailer_3d
    speed: 1.0
    kingpin: 4.25
    tractor: {axle_offsets: [0.0, 3.6, 4.9], axle_mass: [5500, 8500, 8500], unsprung_mass: [600, 1000, 1000],
              tire_stiffness: 1.8e6, suspension_stiffness: [3.0e5, 6.0e5, 6.0e5], track_width: 2.0,
              interleaf_friction: 0.1, suspension_damping: 1.0e4}
    trailer: {axle_offsets: [11.6, 12.9], axle_mass: 8500, unsprung_mass: 800, tire_stiffness: 3.5e6,
              suspension_stiffness: 1.0e6, track_width: 2.0, interleaf_friction: 0.1}
)";
  const std::string forces = R"(vehicles:
  - model: moving_force
    speed: 1.0
    axle_offsets: [0.0, 3.6, 4.9, 11.6, 12.9]
    axle_load: [53955.0, 83385.0, 83385.0, 83385.0, 83385.0]
)";
  // Meeting it, westbound, a frictionless three-axle truck with dampers.
  const std::string meeting = R"(  - model: rigid_truck_3d
    speed: 1.5
    entry_time: 5.0
    direction: backward
    axle_offsets: [0.0, 4.2, 5.55]
    axle_mass: [6000, 9000, 9000]
    unsprung_mass: [600, 800, 800]
    tire_stiffness: [1.8e6, 3.5e6, 3.5e6]
    suspension_stiffness: [3.0e5, 1.0e6, 1.0e6]
    tire_damping: 2.0e3
    track_width: 2.0
)";
  const std::string meeting_forces = R"(  - model: moving_force
    speed: 1.5
    entry_time: 5.0
    direction: backward
    axle_offsets: [0.0, 4.2, 5.55]
    axle_load: [58860.0, 88290.0, 88290.0]
)";
  const SimulationResult a = Simulate(FromYaml(kBeam + truck + meeting)),
                         b = Simulate(FromYaml(kBeam + forces + meeting_forces));
  ASSERT_EQ(a.outputs.rows(), b.outputs.rows());
  const double peak = b.outputs.col(0).cwiseAbs().maxCoeff();
  const double diff = (a.outputs.col(0) - b.outputs.col(0)).cwiseAbs().maxCoeff();
  std::printf("semitrailer meeting a rigid truck at crawl speed vs their moving forces: %.3g of the peak moment\n",
              diff / peak);
  EXPECT_LT(diff, 2e-4 * peak);  // measured 3.3e-5
  // The stated loads above: 5.5, 8.5, 6 and 9 t times g.
  EXPECT_NEAR(53955.0, 5500 * kGravity, 1e-6);
  EXPECT_NEAR(83385.0, 8500 * kGravity, 1e-6);
  EXPECT_NEAR(58860.0, 6000 * kGravity, 1e-6);
  EXPECT_NEAR(88290.0, 9000 * kGravity, 1e-6);
}

// The tyre patch: the moving average of one cosine of wavelength lambda over
// L is the cosine scaled by sinc(pi L / lambda) (the continuous mean). The
// window is the trapezoidal rule over 2h intervals of dx: for cos the sum is
// exactly sin(h theta) cot(theta / 2) / (2 h), theta = k dx, which is the
// sinc times (theta/2) cot(theta/2) = 1 - theta^2 / 12 (-0.13% here).
TEST(Road, TyrePatchScalesAWavelengthBySinc) {
  RoughnessConfig c;
  c.model = RoughnessModel::kPsd;
  c.terms = 1;
  c.band = {0.95, 1.05};  // one term at 1 cycle/m; grid dx = 0.02 m
  const RoadProfile plain(c, 0.0, 50.0, 0.0);
  c.tyre_patch = 0.24;
  const RoadProfile patched(c, 0.0, 50.0, 0.0);
  double a0 = 0, a1 = 0;
  for (double x = 10; x < 40; x += 0.001) {
    a0 = std::max(a0, std::abs(plain.elevation(x)));
    a1 = std::max(a1, std::abs(patched.elevation(x)));
  }
  const double arg = M_PI * 0.24 / 1.0, sinc = std::sin(arg) / arg;
  const double theta = 2 * M_PI * 0.02, h = 6, discrete = std::sin(h * theta) / std::tan(theta / 2) / (2 * h);
  std::printf("tyre patch 0.24 m on a 1 m wavelength: ratio %.5f, trapezoidal window %.5f, sinc %.5f\n", a1 / a0,
              discrete, sinc);
  EXPECT_NEAR(a1 / a0, discrete, 2e-4 * sinc);
  EXPECT_NEAR(a1 / a0, sinc, 3e-3 * sinc);
}

// ISO 8608 with random_level: the same phases, every elevation scaled by
// sqrt(G/G_mean) = 2^(u - 1/2) with u uniform: within [1/sqrt 2, sqrt 2], and
// over 200 seeds log2 of the scale has mean 0 (sd of the mean 0.02) and
// spans most of [-1/2, 1/2].
TEST(Road, IsoRandomLevelWithinTheClass) {
  double sum = 0, lo = 1, hi = -1;
  for (int seed = 1; seed <= 200; ++seed) {
    RoughnessConfig c;
    c.model = RoughnessModel::kIso8608;
    c.iso_class = "C";
    c.terms = 50;
    c.seed = seed;
    const RoadProfile mean(c, 0.0, 20.0, 0.0);
    c.random_level = true;
    const RoadProfile random(c, 0.0, 20.0, 0.0);
    const double scale = random.elevation(7.3) / mean.elevation(7.3);
    EXPECT_NEAR(random.elevation(13.1) / mean.elevation(13.1), scale, 1e-9 * scale);
    const double l = std::log2(scale);
    ASSERT_GE(l, -0.5 - 1e-12);
    ASSERT_LE(l, 0.5 + 1e-12);
    sum += l;
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  std::printf("ISO C random level over 200 seeds: log2 scale mean %.3f, range [%.3f, %.3f]\n", sum / 200, lo, hi);
  EXPECT_NEAR(sum / 200, 0.0, 0.07);
  EXPECT_LT(lo, -0.45);
  EXPECT_GT(hi, 0.45);
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// configs/vehicles/ by `include`: the file's keys, the entry's own on top.
TEST(VehicleLibrary, IncludedVehiclesTakeTheEntrysKeys) {
  const Config c = LoadConfig(std::string(BRVEAN_SOURCE_DIR) + "/configs/traffic_continuous_deck.yaml", {});
  ASSERT_EQ(c.vehicles.size(), 2u);
  const auto* ts = c.vehicles[0].get<TractorSemitrailerParameters>();
  ASSERT_NE(ts, nullptr);
  EXPECT_EQ(c.vehicles[0].speed, 20.0);
  EXPECT_EQ(*ts->tractor.body_mass, 5200.0);
  EXPECT_EQ(ts->trailer.axle_offsets, (std::vector<double>{11.6, 12.9}));
  EXPECT_EQ(ts->tractor.suspension_damping, (std::vector<double>{0.0, 2.0e4, 2.0e4}));
  EXPECT_EQ(ts->trailer.cg_height, 1.9);
  const auto* r = c.vehicles[1].get<RigidTruckParameters>();
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(c.vehicles[1].direction, Direction::kBackward);
  EXPECT_EQ(r->tire_damping, (std::vector<double>(3, 2.0e3)));
  EXPECT_EQ(c.road.roughness.tyre_patch, 0.24);
  // A path into an included vehicle, as calibrate and sweep set it.
  const Config d = LoadConfig(std::string(BRVEAN_SOURCE_DIR) + "/configs/traffic_continuous_deck.yaml",
                              {"vehicles[0].tractor.tire_stiffness[1]=3.0e6"});
  EXPECT_EQ(d.vehicles[0].get<TractorSemitrailerParameters>()->tractor.tire_stiffness[1], 3.0e6);
  // Every file of the library loads into a config of its own.
  for (const char* name : {"control_truck", "rigid_3axle", "tractor_3s2"}) {
    const std::string text = "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.0e10, mass_per_length: 5000}\n"
                             "vehicles: [{include: " + std::string(BRVEAN_SOURCE_DIR) + "/configs/vehicles/" + name +
                             ".yaml, speed: 10.0}]\noutputs: {sections: [{name: mid, x: 10.0}]}\n";
    const std::string file = ::testing::TempDir() + "/library_" + name + ".yaml";
    FILE* f = std::fopen(file.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    EXPECT_NO_THROW(LoadConfig(file, {})) << name;
  }
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// The tangent-linear road sensitivities of an undamped, frictionless
// tractor-semitrailer (RigidBodyVehicle<4>'s tangent) against central
// differences of the forward run (h = 1e-5 m on one knot elevation): the
// run is linear in the road, so they agree to the differencing error
// (measured 2e-9 on the approach and span knots, 2e-8 at the far end, 5e-7
// on a knot behind the bridge that only the trailer's response reaches, 500x
// smaller: the same absolute round-off; required 1e-6, as for the two-axle
// truck in dynamics_test.cpp). The small deck, knots every 0.5 m, modal.
TEST(TractorSemitrailer, RoadTangentMatchesFiniteDifferences) {
  Config c = ParseConfig(ConfigDocumentFromString(
      brvean_test::kSmallDeck + "road: {approach: 8.0}\n"
                                "analysis: {time_step: 0.001, free_vibration: 0.2, method: modal, modes: 12}\n",
      "semitrailer_knots"));
  VehicleConfig v = Semitrailer();
  v.centreline_y = 3.0;
  c.vehicles = {v};
  c.analysis.coupling_tolerance = 1e-12;
  c.analysis.coupling_max_iterations = 200;
  RoughnessConfig& r = c.road.roughness;
  r.model = RoughnessModel::kKnots;
  const double x0 = -c.road.approach, x1 = c.bridge.span + 12.9 + 1.0;
  const int n = static_cast<int>(std::round((x1 - x0) / 0.5)) + 1;
  for (int i = 0; i < n; ++i) {
    r.profile_x.push_back(x0 + i * (x1 - x0) / (n - 1));
    r.profile_elevation.push_back(0.005 * std::sin(1.7 * i) * std::cos(0.37 * i));
  }
  ASSERT_TRUE(RoadSensitivitySupported(c));
  RoadSensitivity s;
  for (int j = 0; j < n; ++j) s.knots.push_back(j);
  const auto prepared = PrepareBridge(c);
  const SimulationResult tl = Simulate(c, prepared.get(), &s);
  double worst = 0;
  for (int j : {10, 25, 40, 55}) {  // the approach, the span, the span, behind the bridge for the trailer
    const double h = 1e-5;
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
  std::printf("semitrailer road sensitivity: worst relative difference tangent vs finite difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-6);
  // With dampers there is no tangent: the calibration falls back to differences.
  c.vehicles = {Semitrailer(2e3, 2e4)};
  c.vehicles[0].centreline_y = 3.0;
  EXPECT_FALSE(RoadSensitivitySupported(c));
}

// Free vibration in one mode of the linearised body: started with the
// mode's shape as velocity, the motion stays in it, at the eigenfrequency of
// (A' K A, M_q) (K the units' series stiffnesses; the matrices derived
// independently for the semitrailer above). Measured: the period from the
// zero crossings over 10 s against 1/f, with Newmark's period elongation
// (w dt)^2 / 12 at dt = 1 ms (1e-4 at 1.6 Hz) well inside 2e-4.
template <class V>
void CheckModalPeriods(V& make_model, int coordinates) {
  auto model = make_model();
  const Eigen::MatrixXd a = model.node_map();
  Eigen::VectorXd k(a.rows());
  for (int i = 0; i < k.size(); ++i) k(i) = model.unit(i).series_stiffness();
  const Eigen::MatrixXd kq = a.transpose() * k.asDiagonal() * a, mq = model.mass_matrix();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(kq, mq);
  for (int mode = 0; mode < coordinates; ++mode) {
    auto m = make_model();
    m.set_velocity(0.01 * es.eigenvectors().col(mode));
    const double f = std::sqrt(es.eigenvalues()(mode)) / (2 * M_PI);
    // Project the motion on the mode (M-orthogonal): its coordinate's zero crossings.
    double previous = 0, first = -1, last = -1;
    int crossings = 0;
    for (int step = 1; step <= 10000; ++step) {
      RunOnFlatRoad(&m, 1);
      const Eigen::VectorXd q = m.coordinates();
      const double c = es.eigenvectors().col(mode).dot(mq * q);
      if (step > 1 && (c > 0) != (previous > 0)) {
        const double t = 0.001 * (step - 1 + previous / (previous - c));
        if (first < 0) first = t;
        last = t;
        ++crossings;
      }
      previous = c;
    }
    const double period = 2 * (last - first) / (crossings - 1);
    std::printf("  mode %d: eigen %.5f Hz, simulated %.5f Hz\n", mode + 1, f, 1 / period);
    EXPECT_NEAR(1 / period, f, 2e-4 * f) << mode;
  }
}

TEST(RigidBodyModes, SimulatedPeriodsAreTheEigenfrequencies) {
  std::printf("three-axle rigid truck:\n");
  auto truck = [] {
    VehicleConfig v;
    v.model = "rigid_truck_3d";
    v.speed = 10;
    RigidTruckParameters t = Body({0.0, 4.2, 5.55}, {6000, 9000, 9000}, {600, 800, 800}, 3.5e6, 1.0e6, 2.0, 2.0, 0.9);
    t.tire_stiffness[0] = 1.8e6;
    t.suspension_stiffness[0] = 3.0e5;
    v.parameters = t;
    return RigidTruckVehicle(v, Deck(), {0.001, 0.25, 0.5});
  };
  CheckModalPeriods(truck, 3);
  std::printf("tractor-semitrailer:\n");
  auto semi = [] { return TractorSemitrailerVehicle(Semitrailer(), Deck(), {0.001, 0.25, 0.5}); };
  CheckModalPeriods(semi, 4);
}

// The three-axle truck's matrices derived here from its description: body
// mass m_b = sum (axle - unsprung) at x_cg = sum share d / m_b; node rows
// (1, x_cg - d, s); M = diag(m_b, m_b R_p^2, m_b R_r^2) + sum m_u/2 row' row.
TEST(RigidBodyModes, RigidTruckMassMatrixFromItsDescription) {
  VehicleConfig v;
  v.model = "rigid_truck_3d";
  v.speed = 10;
  v.parameters = Body({0.0, 4.2, 5.55}, {6000, 9000, 9000}, {600, 800, 800}, 3.5e6, 1.0e6, 2.0, 2.0, 0.9);
  const RigidTruckVehicle model(v, Deck(), {0.001, 0.25, 0.5});
  const double mb = 5400 + 8200 + 8200, xcg = (8200 * 4.2 + 8200 * 5.55) / mb;
  Eigen::Matrix3d m = Eigen::Vector3d(mb, mb * 4.0, mb * 0.81).asDiagonal();
  const double d[3] = {0.0, 4.2, 5.55}, mu[3] = {600, 800, 800};
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d row(1.0, xcg - d[i / 2], i % 2 == 0 ? -1.0 : 1.0);
    m += mu[i / 2] / 2 * row * row.transpose();
  }
  EXPECT_LT((m - model.mass_matrix()).norm(), 1e-9 * m.norm());
}

}  // namespace
}  // namespace brvean

#include "brvean/force_identification.h"

namespace brvean {
namespace {

// Axle groups: the 3S2's steer axle alone, its drive and trailer tandems
// (1.3 m < 2.0 m); a second vehicle's axles numbered from 1 again; the
// vehicles' sums are the gross weights.
TEST(AxleGroups, TandemsAndVehicles) {
  Config c;
  c.bridge.type = BridgeType::kBeam;
  c.vehicles = {Semitrailer()};
  VehicleConfig m;
  m.model = "moving_force";
  MovingForceParameters p;
  p.axle_offsets = {0.0, 4.2, 5.55};
  p.axle_load = {1, 2, 3};
  m.parameters = p;
  c.vehicles.push_back(m);
  const std::vector<double> w = {10, 20, 30, 40, 50, 1, 2, 3};
  const std::vector<GroupWeight> g = AxleGroupWeights(c, w);
  ASSERT_EQ(g.size(), 5u);
  const std::vector<std::string> names = {"group:0:1", "group:0:2-3", "group:0:4-5", "group:1:1", "group:1:2-3"};
  const std::vector<double> sums = {10, 50, 90, 1, 5};
  for (size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g[k].name, names[k]);
    EXPECT_EQ(g[k].weight, sums[k]);
  }
  const std::vector<GroupWeight> v = VehicleWeights(c, w);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].name, "vehicle:0");
  EXPECT_EQ(v[0].weight, 150);
  EXPECT_EQ(v[1].weight, 6);
}

}  // namespace
}  // namespace brvean
