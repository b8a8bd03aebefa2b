// Traffic: rigid_truck_3d with N axles from the
// config, vehicles travelling backward, several vehicles meeting on a deck.
//  - rigid_truck_3d with two axles is two_axle_3d (every output bit-identical);
//  - at rest on a flat road a 3- to 6-axle truck keeps its stated axle loads;
//  - a backward crossing is the mirror image of a forward one: on a beam
//    (symmetric mesh) the response at x equals the forward response at
//    L - x (deflections and reactions to 1e-12), on a deck the same under
//    the half-turn (x, y) -> (L - x, W - y), but the deck's longitudinal
//    restraint sits at x = 0 only, which breaks the symmetry of its
//    longitudinal inertia (measured: deflection 0.09%, section moment 0.3%
//    of the peak; asserted 0.5%);
//  - two moving forces meeting (one each way) on a deck: the bridge is
//    linear, so the response is the sum of the two single crossings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brvean/interaction_solver.h"
#include "brvean/rigid_truck.h"
#include "brvean/trajectory.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

Config FromYaml(const std::string& text) { return ParseConfig(ConfigDocumentFromString(text, "traffic.yaml")); }

const std::string kDeck = R"(bridge:
  type: slab_on_girder
  spans: [12.0, 12.0]
  width: 6.0
  deck: {thickness: 0.2, youngs_modulus: 3.0e10, poisson_ratio: 0.2, density: 2400}
  girders:
    y: [1.0, 3.0, 5.0]
    eccentricity: 0.6
    area: 0.3
    inertia: 0.03
    inertia_lateral: 0.005
    torsion_ratio: 0.1
    youngs_modulus: 3.0e10
    density: 2500
    bottom_fibre: 0.5
  mesh: {longitudinal: 24, transverse: 6}
road: {approach: 6.0, roughness: {model: iso8608, class: B, seed: 4}}
analysis: {time_step: 0.002, free_vibration: 0.2}
outputs:
  sections: [{name: pier, x: 12.0}, {name: s1, x: 6.0}, {name: s2, x: 18.0}]
  deflections: [{name: d1, x: 6.0, y: 1.0}, {name: d2, x: 18.0, y: 5.0}]
  reactions: [{name: r0, support: 0}, {name: r2, support: 2}]
)";

const std::string kTwoAxle = R"(vehicles:
  - model: two_axle_3d
    speed: 12.0
    centreline_y: 2.0
    axle_spacing: 4.0
    track_width: 2.0
    axle_mass: [5000, 8000]
    unsprung_mass: [400, 600]
    tire_stiffness: 2.0e6
    suspension_stiffness: [4.0e5, 6.0e5]
    interleaf_friction: 0.1
)";

const std::string kRigidTwo = R"(vehicles:
  - model: rigid_truck_3d
    speed: 12.0
    centreline_y: 2.0
    axle_offsets: [0.0, 4.0]
    track_width: 2.0
    axle_mass: [5000, 8000]
    unsprung_mass: [400, 600]
    tire_stiffness: 2.0e6
    suspension_stiffness: [4.0e5, 6.0e5]
    interleaf_friction: [0.1, 0.1]
)";

TEST(Traffic, TwoAxleRigidTruckIsTwoAxle3d) {
  const SimulationResult a = Simulate(FromYaml(kDeck + kTwoAxle));
  const SimulationResult b = Simulate(FromYaml(kDeck + kRigidTwo));
  ASSERT_EQ(a.outputs.rows(), b.outputs.rows());
  EXPECT_EQ((a.outputs - b.outputs).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.wheel_forces - b.wheel_forces).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(a.outputs.cwiseAbs().maxCoeff(), 0.0);
}

// 3 to 6 axles (tandem and tridem groups, assumed masses): the stated axle
// loads are the units' preloads, so at rest on a flat road nothing moves.
TEST(Traffic, RigidTrucksOfThreeToSixAxlesRestOnTheirStatedLoads) {
  const std::vector<std::vector<double>> offsets = {
      {0, 4.2, 5.55}, {0, 1.9, 6.0, 7.35}, {0, 3.6, 4.9, 8.6, 9.9}, {0, 3.6, 4.9, 8.6, 9.9, 11.2}};
  for (const auto& off : offsets) {
    const size_t n = off.size();
    VehicleConfig v;
    v.model = "rigid_truck_3d";
    v.speed = 10;
    RigidTruckParameters t;
    t.axle_offsets = off;
    t.track_width = 2.0;
    for (size_t k = 0; k < n; ++k) {
      t.axle_mass.push_back(5000 + 700 * k);
      t.unsprung_mass.push_back(500 + 50 * k);
      t.tire_stiffness.push_back(2.0e6 + 2e5 * k);
      t.suspension_stiffness.push_back(5.0e5 + 1e5 * k);
      t.interleaf_friction_per_axle.push_back(0.05 * (k % 3));
    }
    v.parameters = t;
    BridgeConfig deck;
    deck.type = BridgeType::kSlabOnGirder;
    deck.width = 6.0;
    RigidTruckVehicle truck(v, deck, {0.002, 0.25, 0.5});
    const int w = truck.wheel_count();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(w), p(w);
    Eigen::MatrixXd dp(w, w);
    for (int step = 0; step < 500; ++step) {
      truck.predict();
      truck.forces(u, p, dp);
      truck.commit(u);
    }
    for (size_t k = 0; k < n; ++k)
      EXPECT_NEAR(p(2 * k) + p(2 * k + 1), t.axle_mass[k] * kGravity, 1e-9 * t.axle_mass[k] * kGravity)
          << n << " axles, axle " << k + 1;
    EXPECT_NEAR(truck.response().body_displacement, 0.0, 1e-14) << n;
  }
}

// The half-turn: a backward vehicle sees the bridge a forward one sees, turned
// about the vertical axis through the deck's centre. On a smooth road the
// crossing at (x, y) backward is the forward one at (L - x, W - y). (The
// approach is chosen so that no sample puts an axle exactly on a support
// line, where a reaction jumps by the axle's load and round-off decides the
// side.) A beam's section moment is the left element's end moment; in the
// mirror it is the right one's, which differs by the nodes' rotary inertia
// forces: to 1e-3 of its peak.
double MirrorError(const std::string& bridge, const std::string& vehicle, const std::string& mirrored_vehicle,
                   const std::string& outputs, const std::string& mirrored_outputs, double* peak) {
  const SimulationResult f = Simulate(FromYaml(bridge + vehicle + outputs));
  const SimulationResult b = Simulate(FromYaml(bridge + mirrored_vehicle + mirrored_outputs));
  EXPECT_EQ(f.outputs.rows(), b.outputs.rows());
  *peak = f.outputs.cwiseAbs().maxCoeff();
  for (Eigen::Index c = 0; c < f.outputs.cols(); ++c)
    std::printf("  %s: %.3g of its peak\n", f.output_columns[c].c_str(),
                (f.outputs.col(c) - b.outputs.col(c)).cwiseAbs().maxCoeff() / f.outputs.col(c).cwiseAbs().maxCoeff());
  if (f.output_columns.size() == 4) {  // the beam: deflections and the reaction to round-off
    for (Eigen::Index c = 1; c < 4; ++c)
      EXPECT_LT((f.outputs.col(c) - b.outputs.col(c)).cwiseAbs().maxCoeff(), 1e-9 * f.outputs.col(c).cwiseAbs().maxCoeff())
          << f.output_columns[c];
  }
  return (f.outputs - b.outputs).cwiseAbs().maxCoeff();
}

TEST(Traffic, BackwardIsTheMirrorOfForward) {
  const std::string beam = R"(bridge:
  type: beam
  spans: [10.0, 14.0, 10.0]
  flexural_rigidity: 2.0e10
  mass_per_length: 8000
  bottom_fibre: 0.6
  mesh: {longitudinal: 68}
road: {approach: 6.0031, roughness: {model: none}}
analysis: {time_step: 0.002, free_vibration: 0.2}
)";
  const std::string truck = R"(vehicles:
  - model: rigid_truck_3d
    speed: 15.0
    axle_offsets: [0.0, 3.6, 4.9]
    track_width: 2.0
    axle_mass: [6000, 9000, 9000]
    unsprung_mass: [600, 800, 800]
    tire_stiffness: [1.8e6, 3.5e6, 3.5e6]
    suspension_stiffness: [3.0e5, 1.0e6, 1.0e6]
    interleaf_friction: 0.1
)";
  std::string back = truck;
  back.replace(back.find("speed"), 0, "direction: backward\n    ");
  const std::string out = "outputs:\n  deflections: [{name: a, x: 5.0}, {name: b, x: 17.0}]\n"
                          "  sections: [{name: p, x: 10.0}]\n  reactions: [{name: r, support: 0}]\n";
  const std::string mirrored = "outputs:\n  deflections: [{name: a, x: 29.0}, {name: b, x: 17.0}]\n"
                               "  sections: [{name: p, x: 24.0}]\n  reactions: [{name: r, support: 3}]\n";
  double peak = 0;
  const double beam_error = MirrorError(beam, truck, back, out, mirrored, &peak);
  std::printf("backward vs forward mirrored, beam: %.3g of the peak %.4g\n", beam_error / peak, peak);
  EXPECT_LT(beam_error, 1e-3 * peak);

  std::string deck = kDeck.substr(0, kDeck.find("road:")) + "road: {approach: 6.0031, roughness: {model: none}}\n"
                                                             "analysis: {time_step: 0.002, free_vibration: 0.2}\n";
  std::string forward = kTwoAxle;
  std::string backward = kTwoAxle;
  backward.replace(backward.find("centreline_y: 2.0"), 17, "centreline_y: 4.0\n    direction: backward");
  const std::string deck_out = "outputs:\n  deflections: [{name: a, x: 6.0, y: 1.0}]\n  sections: [{name: s, x: 9.0}]\n";
  const std::string deck_mirrored =
      "outputs:\n  deflections: [{name: a, x: 18.0, y: 5.0}]\n  sections: [{name: s, x: 15.0}]\n";
  const double deck_error = MirrorError(deck, forward, backward, deck_out, deck_mirrored, &peak);
  std::printf("backward vs forward mirrored, deck: %.3g of the peak %.4g\n", deck_error / peak, peak);
  EXPECT_LT(deck_error, 5e-3 * peak);
}

// Two moving forces meeting on the deck, one each way, in their own lanes:
// the response is the sum of the two alone (the bridge is linear, moving
// forces do not react to it), every output at every step, to round-off.
TEST(Traffic, MeetingVehiclesSuperpose) {
  const std::string east = R"(  - model: moving_force
    speed: 14.0
    centreline_y: 1.8
    axle_offsets: [0.0, 4.0]
    axle_load: [5.0e4, 9.0e4]
    track_width: 1.8
)";
  const std::string west = R"(  - model: moving_force
    speed: 11.0
    entry_time: 0.3
    direction: backward
    centreline_y: 4.2
    axle_offsets: [0.0, 3.0, 4.3]
    axle_load: [4.0e4, 7.0e4, 7.0e4]
    track_width: 1.8
)";
  // The same time grid for all three runs: each lasts as long as the pair.
  const std::string both = kDeck + "vehicles:\n" + east + west;
  const SimulationResult s = Simulate(FromYaml(both));
  Config only_east = FromYaml(both), only_west = FromYaml(both);
  only_east.vehicles[1].get<MovingForceParameters>()->axle_load = {1e-9, 1e-9, 1e-9};
  only_west.vehicles[0].get<MovingForceParameters>()->axle_load = {1e-9, 1e-9};
  const SimulationResult e = Simulate(only_east), w = Simulate(only_west);
  ASSERT_EQ(s.outputs.rows(), e.outputs.rows());
  const double peak = s.outputs.cwiseAbs().maxCoeff();
  const double error = (s.outputs - e.outputs - w.outputs).cwiseAbs().maxCoeff();
  std::printf("meeting moving forces: superposition error %.3g of the peak\n", error / peak);
  EXPECT_LT(error, 1e-7 * peak);  // the 1e-9 N stand-ins add ~1e-14 relative
  // Both were on the deck together: the pair's peak exceeds either alone.
  EXPECT_GT(peak, e.outputs.cwiseAbs().maxCoeff());
  EXPECT_GT(peak, w.outputs.cwiseAbs().maxCoeff());
}

// Braking: x(t) = x0 + v0 t + a t^2 / 2 until v0 + a t = 0, then at rest
// (closed form), and a run whose vehicle stops on the bridge ends when it
// stops (plus the free vibration), its front where the closed form says.
TEST(Traffic, BrakingTrajectoryAndStopOnTheBridge) {
  VehicleConfig v;
  v.speed = 10.0;
  v.entry_time = 0.5;
  v.acceleration = -2.5;
  const Trajectory t(v, 10.0, 30.0);
  for (double time : {0.0, 0.5, 1.7, 4.4, 6.0}) {
    const double tau = std::clamp(time - 0.5, 0.0, 4.0);
    EXPECT_NEAR(t.front(time), -10.0 + 10.0 * tau - 1.25 * tau * tau, 1e-12) << time;
  }
  EXPECT_NEAR(t.rate(2.5), 10.0 - 2.5 * 2.0, 1e-12);
  EXPECT_EQ(t.rate(5.0), 0.0);
  EXPECT_NEAR(t.time_at(0.0), 0.5 + (10 - std::sqrt(50.0)) / 2.5, 1e-12);  // 10 = 10 tau - 1.25 tau^2
  EXPECT_TRUE(std::isinf(t.time_at(20.0)));                     // it stops at x = 10
  Config c = FromYaml(R"(bridge: {type: beam, span: 30.0, flexural_rigidity: 2.0e10, mass_per_length: 8000}
road: {approach: 10.0, roughness: {model: none}}
analysis: {time_step: 0.002, free_vibration: 0.5}
outputs: {deflections: [{name: d, x: 10.0}]}
vehicles:
  - model: rigid_truck_3d
    speed: 10.0
    acceleration: -2.5
    axle_offsets: [0.0, 3.6, 4.9]
    track_width: 2.0
    axle_mass: [6000, 9000, 9000]
    unsprung_mass: [600, 800, 800]
    tire_stiffness: [1.8e6, 3.5e6, 3.5e6]
    suspension_stiffness: [3.0e5, 1.0e6, 1.0e6]
)");
  const SimulationResult r = Simulate(c);
  EXPECT_NEAR(r.time.back(), 4.0 + 0.5, 0.002 + 1e-9);
  EXPECT_NEAR(r.front_x(r.time.size() - 1, 0), 10.0, 1e-9);
}

// The pitch moment of braking: with a two-axle truck the load transfer is
// statically determinate, moments about the rear contact: the front axle
// gains M |a| h / S and the rear loses as much (M the whole vehicle's mass, h
// its centre of gravity's height, S the wheelbase). The braking is ramped in
// over 10 s (a cosine) and held, without friction: the mean force over the
// last 2 s within 0.5% of that transfer (measured: 0.002%); and the nose
// dives (pitch > 0).
TEST(Traffic, BrakingTransfersLoadToTheFrontAxle) {
  VehicleConfig v;
  v.model = "rigid_truck_3d";
  v.speed = 10;
  RigidTruckParameters t;
  t.axle_offsets = {0.0, 4.6};
  t.track_width = 2.0;
  t.axle_mass = {6520, 8860};
  t.unsprung_mass = {500, 500};
  t.tire_stiffness = {3.25e6, 3.25e6};
  t.suspension_stiffness = {4.709e5, 7.946e5};
  t.cg_height = 1.4;
  v.parameters = t;
  BridgeConfig deck;
  deck.type = BridgeType::kSlabOnGirder;
  deck.width = 6.0;
  const double dt = 0.002, ramp = 10.0, hold = 2.0, a = -3.0;
  RigidTruckVehicle truck(v, deck, {dt, 0.25, 0.5});
  Eigen::VectorXd u = Eigen::VectorXd::Zero(4), p(4);
  Eigen::MatrixXd dp(4, 4);
  double front = 0, rear = 0;
  int samples = 0;
  for (int k = 1; k * dt <= ramp + hold + 1e-9; ++k) {
    const double time = k * dt;
    truck.set_longitudinal_acceleration(a * 0.5 * (1 - std::cos(M_PI * std::min(1.0, time / ramp))));
    truck.predict();
    truck.forces(u, p, dp);
    truck.commit(u);
    if (time > ramp) {
      front += p(0) + p(1);
      rear += p(2) + p(3);
      ++samples;
    }
  }
  front /= samples, rear /= samples;
  const double transfer = (6520 + 8860) * 3.0 * 1.4 / 4.6;
  std::printf("braking at 3 m/s^2: front axle +%.1f N, rear %.1f N (statics +/- %.1f N), pitch %.3g rad\n",
              front - 6520 * kGravity, rear - 8860 * kGravity, transfer, truck.response().pitch);
  EXPECT_NEAR(front - 6520 * kGravity, transfer, 0.005 * transfer);
  EXPECT_NEAR(rear - 8860 * kGravity, -transfer, 0.005 * transfer);
  EXPECT_GT(truck.response().pitch, 0.0);
}

}  // namespace
}  // namespace brvean
