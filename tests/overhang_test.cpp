// bridge.overhangs: the structure beyond the end supports (cantilever ends),
// against statics:
// - a beam with a right overhang under a tip load: reactions -P b / L and
//   P (L + b) / L, tip deflection P b^2 (L + b) / (3 EI), support moment -P b,
//   the overhang's shear +P; under a load in the span the tip rises by
//   theta_B b, theta_B = P a (L^2 - a^2) / (6 EI L); a left overhang's tip
//   load likewise;
// - a deck with a left overhang: the reactions' force and moment balance,
//   and the overhang's section moment and shear by the cantilever's free body;
// - a moving load on the left overhang of a beam hogs the span: the static
//   midspan moment -P c / 2 for the load c before the first support, and
//   the vehicle starts `approach` before the structure's start.
#include <gtest/gtest.h>

#include <cmath>

#include "brvean/bridge_model.h"
#include "brvean/influence.h"
#include "brvean/interaction_solver.h"
#include "brvean/sparse_solver.h"
#include "brvean/validation.h"
#include "config/config_loader.h"
#include "test_decks.h"

namespace brvean {
namespace {

struct Load {
  double x, y, p;
};
struct StaticState {
  std::vector<LoadSite> sites;
  std::vector<Load> loads;
  Vector d;
  double value(const ResponseFunctional& r) const {
    double v = r.evaluate(d);
    for (size_t i = 0; i < sites.size(); ++i) v += r.load_term(sites[i], loads[i].p);
    return v;
  }
};
StaticState Solve(const BridgeModel& model, const std::vector<Load>& loads) {
  StaticState s;
  s.loads = loads;
  Vector f = Vector::Zero(model.dof_count());
  for (const Load& l : loads) {
    s.sites.push_back(model.vertical_load(l.x, l.y));
    EXPECT_TRUE(s.sites.back().on_bridge) << l.x;
    f += l.p * s.sites.back().load.dense(model.dof_count());
  }
  SparseSpdSolver solver;
  EXPECT_TRUE(solver.factor(model.stiffness()));
  s.d = solver.solve(f);
  return s;
}

constexpr double kEI = 2.0e9;

BridgeConfig Beam(double span, double left, double right) {
  BridgeConfig b;
  b.type = BridgeType::kBeam;
  b.span = span;
  b.flexural_rigidity = kEI;
  b.mass_per_length = 5000;
  b.mesh_longitudinal = 16;
  b.overhang_left = left;
  b.overhang_right = right;
  return b;
}

TEST(Overhangs, BeamStaticsWithCantileverEnds) {
  const double l = 16, b = 4, p = 1e5;
  const auto model = BuildBridgeModel(Beam(l, 0, b), {6.0, 8.0, 18.0});
  EXPECT_NEAR(model->extent().end(), 20.0, 1e-12);
  const StaticState tip = Solve(*model, {{l + b, 0, p}});
  const double tol = 1e-9 * p;
  EXPECT_NEAR(tip.value(model->support_reaction(0, 0, 0)), -p * b / l, tol);
  EXPECT_NEAR(tip.value(model->support_reaction(1, 0, 0)), p * (l + b) / l, tol);
  const double delta = p * b * b * (l + b) / (3 * kEI);
  EXPECT_NEAR(tip.value(model->deflection(l + b, 0)), delta, 1e-9 * delta);
  EXPECT_NEAR(tip.value(model->section_moment(l)), -p * b, 1e-9 * p * b);
  EXPECT_NEAR(tip.value(model->section_moment(8.0)), -p * b / 2, 1e-9 * p * b);
  EXPECT_NEAR(tip.value(model->section_shear(18.0)), p, tol);
  EXPECT_NEAR(tip.value(model->section_moment(l + b)), 0.0, tol);  // the free tip

  const double a = 6.0;
  const StaticState span = Solve(*model, {{a, 0, p}});
  const double theta_b = p * a * (l * l - a * a) / (6 * kEI * l);
  EXPECT_NEAR(span.value(model->deflection(l + b, 0)), -theta_b * b, 1e-9 * theta_b * b);
  EXPECT_NEAR(span.value(model->section_moment(l)), 0.0, tol);  // nothing on the overhang

  // A left overhang of 2 m (and a right one of 3): the left tip's load.
  const auto both = BuildBridgeModel(Beam(l, 2, 3), {});
  EXPECT_NEAR(both->extent().start(), -2.0, 1e-12);
  const StaticState left = Solve(*both, {{-2.0, 0, p}});
  EXPECT_NEAR(left.value(both->support_reaction(0, 0, 0)), p * (l + 2) / l, tol);
  EXPECT_NEAR(left.value(both->support_reaction(1, 0, 0)), -p * 2 / l, tol);
  const double left_tip = p * 4 * (l + 2) / (3 * kEI);
  EXPECT_NEAR(left.value(both->deflection(-2.0, 0)), left_tip, 1e-9 * left_tip);
  EXPECT_NEAR(left.value(both->section_moment(0.0)), -2 * p, 1e-9 * p);
}

// The deck with a 1.5 m left overhang: R0 + R1 = sum P and R1 L = sum P x
// (moments about the first support line), a load on the overhang included;
// in the overhang at x = -0.5 the cantilever's free body: M = -sum_{x_i < x}
// P (x - x_i), V = -sum_{x_i < x} P.
TEST(Overhangs, DeckStaticsWithACantileverEnd) {
  BridgeConfig deck = test_decks::Deck({20.0}, Continuity::kContinuous, 20);
  deck.overhang_left = 1.5;
  const auto model = BuildBridgeModel(deck, {-0.5, 10.0});
  EXPECT_NEAR(model->extent().start(), -1.5, 1e-12);
  const std::vector<Load> loads = {{-1.2, 2.0, 6e4}, {7.3, 5.5, 1.2e5}, {15.1, 8.0, 7e4}};
  const StaticState s = Solve(*model, loads);
  const double r0 = s.value(model->support_reaction(0, 0, 0)), r1 = s.value(model->support_reaction(1, 0, 0));
  double total = 0, moment = 0;
  for (const Load& l : loads) total += l.p, moment += l.p * l.x;
  EXPECT_NEAR(r0 + r1, total, 1e-8 * total);
  EXPECT_NEAR(r1 * 20.0, moment, 1e-8 * total * 20);
  EXPECT_NEAR(s.value(model->section_moment(-0.5)), -6e4 * (-0.5 + 1.2), 1e-8 * total * 20);
  EXPECT_NEAR(s.value(model->section_shear(-0.5)), -6e4, 1e-8 * total);
  // The span's moment by the free body left of x = 10: R0 (10) - sum P (10 - x).
  EXPECT_NEAR(s.value(model->section_moment(10.0)), r0 * 10 - 6e4 * 11.2 - 1.2e5 * 2.7, 1e-8 * total * 20);
}

// A moving load on a beam with overhangs [3, 3]: it starts `approach` before
// the left tip, and while it is on the left overhang at c before the first
// support the static midspan moment is R1 L / 2 = -P c / 2.
TEST(Overhangs, MovingLoadOnTheOverhangHogsTheSpan) {
  const std::string text =
      "bridge: {type: beam, span: 16.0, overhangs: [3.0, 3.0], flexural_rigidity: 2.0e9, mass_per_length: 5000, "
      "mesh: {longitudinal: 16}}\n"
      "vehicles: [{model: moving_force, axle_load: [1.0e5], axle_offsets: [0.0], speed: 10.0}]\n"
      "road: {approach: 5.0}\n"
      "analysis: {time_step: 0.01, free_vibration: 0.1}\n"
      "outputs: {sections: [{name: mid, x: 8.0}], deflections: [{name: tip, x: 19.0}]}\n";
  const SimulationResult r = Simulate(ParseConfig(ConfigDocumentFromString(text, "overhang_test.yaml")));
  EXPECT_NEAR(r.front_x(0, 0), -8.0, 1e-12);  // the left tip at -3, 5 m of approach before it
  // The run ends when the load has left the right tip (x = 19), plus 0.1 s.
  EXPECT_NEAR(r.time.back(), 27.0 / 10.0 + 0.1, 0.011);
  int seen = 0;
  for (size_t k = 0; k < r.time.size(); ++k) {
    const double x = r.front_x(static_cast<int>(k), 0);
    if (x > -3.0 && x < 0.0) {
      EXPECT_NEAR(r.static_outputs(static_cast<int>(k), 0), -1e5 * (-x) / 2, 1e-6 * 1e5) << x;
      ++seen;
    }
  }
  EXPECT_GT(seen, 20);
}

TEST(Overhangs, BadOverhangsAreRefused) {
  Config config;
  config.bridge = Beam(16, 0, 0);
  config.bridge.overhang_right = 20.0;  // longer than the span
  bool named = false;
  for (const auto& p : BridgeConfigProblems(config)) named = named || p.path == "bridge.overhangs[1]";
  EXPECT_TRUE(named);
  config.bridge.overhang_right = 0;
  config.bridge.overhang_left = -1;
  named = false;
  for (const auto& p : BridgeConfigProblems(config)) named = named || p.path == "bridge.overhangs[0]";
  EXPECT_TRUE(named);
}

// A skewed deck's lanes off the centre line start and end beyond the centre
// line's support points: on a 20 m span skewed 45 degrees, 9 m wide, the
// lane y = 8.5 crosses the support lines at x = (8.5 - 4.5) tan 45 = 4 and
// 24. `influence --unit` on that lane must run to its end (it once stopped
// at 20, the far support's reaction at 0.775 there): the unit load is held
// by the two support lines alone, R0 + R1 = 1 wherever it is on the deck
// (equilibrium; 1e-9), nothing before x = 4 or after 24, and R1 -> 1 as the
// load nears the far line (at x = 23.95, within 0.05 m of it: above 0.97).
TEST(Overhangs, SkewedLaneInfluenceRunsToTheLanesEnd) {
  const std::string text =
      "bridge:\n  type: slab_on_girder\n  span: 20.0\n  skew: 45.0\n  width: 9.0\n"
      "  deck: {thickness: 0.20, youngs_modulus: 3.4e10, poisson_ratio: 0.2, density: 2400}\n"
      "  girders: {y: [1.125, 3.375, 5.625, 7.875], eccentricity: 0.55, area: 0.38, inertia: 0.042, "
      "inertia_lateral: 0.006, torsion_ratio: 0.10, youngs_modulus: 3.4e10, density: 2500, bottom_fibre: 0.5}\n"
      "  mesh: {longitudinal: 20, transverse: 8}\n"
      "vehicles: [{model: moving_force, axle_load: [1.0e5], axle_offsets: [0.0], speed: 10.0, centreline_y: 8.5}]\n"
      "analysis: {time_step: 0.01}\n"
      "outputs: {reactions: [{name: r0, support: 0}, {name: r1, support: 1}]}\n";
  const Config c = ParseConfig(ConfigDocumentFromString(text, "skew_lane.yaml"));
  std::vector<std::string> columns;
  const InfluenceTable t = ConfigInfluence(c, true, 0.05, &columns);
  ASSERT_EQ(columns.size(), 2u);
  EXPECT_GE(t.position.back(), 24.0);
  EXPECT_LE(t.position.front(), 4.0);
  double r1_end = 0;
  for (size_t k = 0; k < t.position.size(); ++k) {
    const double x = t.position[k], r0 = t.values(static_cast<Eigen::Index>(k), 0), r1 = t.values(static_cast<Eigen::Index>(k), 1);
    if (x < 4.0 - 1e-9 || x > 24.0 + 1e-9) {
      EXPECT_NEAR(r0, 0.0, 1e-12) << x;
      EXPECT_NEAR(r1, 0.0, 1e-12) << x;
    } else if (x > 4.0 + 1e-9 && x < 24.0 - 1e-9) {
      EXPECT_NEAR(r0 + r1, 1.0, 1e-9) << x;
    }
    if (std::abs(x - 23.95) < 1e-9) r1_end = r1;
  }
  std::printf("skewed lane y = 8.5: R1 at x = 23.95: %.4f\n", r1_end);
  EXPECT_GT(r1_end, 0.97);
}

}  // namespace
}  // namespace brvean
