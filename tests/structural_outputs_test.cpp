// Shear forces, rotations and envelopes (outputs.shears, outputs.rotations,
// outputs.envelopes) against statics and closed forms:
// - the beam's shear under point loads against the free body left of the
//   cut (the first support's reaction, read by its own functional, minus the
//   loads left of x), on a simple span with unequal end springs and on two
//   continuous spans (right of the pier: both reactions);
// - the beam's rotations against the simply supported closed form, and at a
//   spring end against the spring's moment balance, M(0) = -k theta(0);
// - the deck's total shear by the same free body, square and 30 degree skew
//   (a load is left of the skewed cut by its own skew line), and its
//   rotation (the section's) against the slope of the deflection between
//   neighbouring nodes, with and without the girders' shear flexibility;
// - envelopes against the max and min of the same quantities' histories in
//   the same run (full and modal), and the configured outputs unchanged by
//   asking for envelopes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "brvean/bridge_model.h"
#include "brvean/interaction_solver.h"
#include "brvean/sparse_solver.h"
#include "config/config_loader.h"
#include "test_decks.h"

namespace brvean {
namespace {

struct Load {
  double x, y, p;
};

// The static state of `model` under `loads`, and a functional's value in it
// (the nodal part and the loads' share through the cuts).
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
    f += l.p * s.sites.back().load.dense(model.dof_count());
  }
  SparseSpdSolver solver;
  EXPECT_TRUE(solver.factor(model.stiffness()));
  s.d = solver.solve(f);
  return s;
}

BridgeConfig Beam(std::vector<double> spans, std::vector<double> rotational) {
  BridgeConfig b;
  b.type = BridgeType::kBeam;
  b.spans = spans;
  b.span = 0;
  for (double s : spans) b.span += s;
  b.flexural_rigidity = 2.0e9;
  b.mass_per_length = 5000;
  b.mesh_longitudinal = 24;
  b.rotational_stiffness = std::move(rotational);
  return b;
}

// Shear of the free body left of x: V(x) = R0 - sum_{a < x} P (+ R1 right of a
// pier at xp). Hermite elements are exact at nodes under nodal loads: to
// round-off (1e-9 of the loads).
TEST(StructuralOutputs, BeamShearIsTheFreeBodyLeftOfTheCut) {
  const double ei = 2.0e9;
  const std::vector<Load> loads = {{4.0, 0, 1.0e5}, {11.0, 0, 6.0e4}};
  const std::vector<double> cuts = {0.0, 2.0, 4.0, 7.0, 11.0, 14.0, 18.0};
  const auto model = BuildBridgeModel(Beam({18.0}, {2 * ei / 18, 10 * ei / 18}), cuts);
  const StaticState s = Solve(*model, loads);
  const double r0 = s.value(model->support_reaction(0, 0, 0)), r1 = s.value(model->support_reaction(1, 0, 0));
  EXPECT_NEAR(r0 + r1, 1.6e5, 1e-9 * 1.6e5);
  for (double x : cuts) {
    // At a loaded node the load sits in the element right of it, and the
    // element left of the cut gives the shear just left of the load.
    double expected = r0;
    for (const Load& l : loads)
      if (l.x < x) expected -= l.p;
    EXPECT_NEAR(s.value(model->section_shear(x)), expected, 1e-9 * 1.6e5) << "x = " << x;
  }
  // V(0+) is the first reaction, V(L-) minus the last one.
  EXPECT_NEAR(s.value(model->section_shear(18.0)), -r1, 1e-9 * 1.6e5);
  // The end springs change the reactions (unequal restraint shifts load to
  // the stiffer end): the check is not a simply supported one in disguise.
  EXPECT_GT(std::abs(r0 - (1.0e5 * 14.0 / 18 + 6.0e4 * 7.0 / 18)), 1e3);

  // Two continuous spans, the load in the first: right of the pier the
  // free body holds both reactions.
  const auto two = BuildBridgeModel(Beam({10.0, 12.0}, {}), {6.0, 10.0, 15.0});
  const StaticState t = Solve(*two, {{6.0, 0, 1.0e5}});
  const double q0 = t.value(two->support_reaction(0, 0, 0)), q1 = t.value(two->support_reaction(1, 0, 0));
  EXPECT_NEAR(t.value(two->section_shear(0.0)), q0, 1e-9 * 1e5);
  EXPECT_NEAR(t.value(two->section_shear(10.0)), q0 - 1e5, 1e-9 * 1e5);  // just left of the pier
  const double q2 = t.value(two->support_reaction(2, 0, 0));
  EXPECT_NEAR(t.value(two->section_shear(15.0)), q0 + q1 - 1e5, 1e-9 * 1e5);
  EXPECT_NEAR(t.value(two->section_shear(15.0)), -q2, 1e-9 * 1e5);
  EXPECT_LT(q2, 0.0);  // the far end holds the beam down: the shear there is positive, a check of the sign
}

// Simply supported, P at a (b = L - a): theta(x) = P b (L^2 - b^2 - 3 x^2) /
// (6 EI L) for x <= a, theta(L) = -P a b (L + a) / (6 EI L). At a spring end
// the spring's moment k theta is the (hogging) end moment: M(0) = -k theta(0).
TEST(StructuralOutputs, BeamRotationsByClosedForm) {
  const double ei = 2.0e9, span = 18.0, a = 6.0, b = span - a, p = 1.0e5;
  const auto model = BuildBridgeModel(Beam({span}, {}), {0.0, 3.0, a, span});
  const StaticState s = Solve(*model, {{a, 0, p}});
  auto left = [&](double x) { return p * b * (span * span - b * b - 3 * x * x) / (6 * ei * span); };
  const double scale = left(0.0);
  EXPECT_NEAR(s.value(model->rotation(0.0, 0)), left(0.0), 1e-9 * scale);
  EXPECT_NEAR(s.value(model->rotation(3.0, 0)), left(3.0), 1e-9 * scale);
  EXPECT_NEAR(s.value(model->rotation(a, 0)), left(a), 1e-9 * scale);
  EXPECT_NEAR(s.value(model->rotation(span, 0)), -p * a * b * (span + a) / (6 * ei * span), 1e-9 * scale);

  const double k = 3 * ei / span;
  const auto sprung = BuildBridgeModel(Beam({span}, {k, INFINITY}), {a});
  const StaticState t = Solve(*sprung, {{a, 0, p}});
  const double theta0 = t.value(sprung->rotation(0.0, 0));
  EXPECT_GT(theta0, 0.0);
  EXPECT_LT(theta0, left(0.0));  // restrained
  EXPECT_NEAR(t.value(sprung->section_moment(0.0)), -k * theta0, 1e-9 * p * span);
  EXPECT_EQ(t.value(sprung->rotation(span, 0)), 0.0);  // clamped
}

// The deck's total shear: the free body left of the cut line with the
// first line's reaction (its own functional, the supported nodes'
// equations) and the loads left of the line, on a square and a skewed
// deck. On the skewed deck the cut at centre-line X runs along the skew:
// a load at (x, y) is left of it when x - (y - W/2) tan(skew) < X.
TEST(StructuralOutputs, DeckShearIsTheFreeBodyLeftOfTheCut) {
  for (double skew : {0.0, 30.0}) {
    BridgeConfig deck = test_decks::Deck({20.0}, Continuity::kContinuous, 20);
    deck.skew = skew;
    const double t = std::tan(skew * M_PI / 180), w = deck.width;
    const std::vector<double> cuts = {0.0, 5.0, 10.0, 14.0, 20.0};
    const auto model = BuildBridgeModel(deck, cuts);
    const std::vector<Load> loads = {{3.3 + (2.0 - w / 2) * t, 2.0, 9e4},
                                     {11.3 + (5.5 - w / 2) * t, 5.5, 1.2e5},
                                     {16.9 + (8.0 - w / 2) * t, 8.0, 7e4}};
    const StaticState s = Solve(*model, loads);
    const double r0 = s.value(model->support_reaction(0, 0, 0));
    for (double x : cuts) {
      double expected = r0;
      for (const Load& l : loads)
        if (l.x - (l.y - w / 2) * t < x) expected -= l.p;
      EXPECT_NEAR(s.value(model->section_shear(x)), expected, 1e-8 * 2.9e5) << "skew " << skew << ", x = " << x;
    }
  }
}

// Rotation on the deck: the section's rotation theta_y, which is the
// deflection's slope w' minus the transverse shear strain gamma (Timoshenko
// girders, Mindlin slab). At a girder node against the central difference of
// the deflection over the neighbouring nodes (h = 0.5 m, 40 elements): that
// difference is w' + O(h^2) (under 0.1% of the end rotation here). With the
// girders' shear modulus as given (E / 2.4), gamma = V_g / (5/6 G A) is a few
// percent of the slope and theta_y lies below |w'| by it; with the girders'
// shear modulus x100 the two agree within 0.3% of the end rotation.
TEST(StructuralOutputs, DeckRotationIsTheSectionRotation) {
  for (double shear_factor : {1.0, 100.0}) {
    BridgeConfig deck = test_decks::Deck({20.0}, Continuity::kContinuous, 40);
    deck.girders.shear_modulus.assign(deck.girders.count(), shear_factor * 3.4e10 / 2.4);
    const auto model = BuildBridgeModel(deck, {});
    const StaticState s = Solve(*model, {{12.0, 2.799, 1e5}, {12.0, 6.527, 1e5}});
    const double end = s.value(model->rotation(0.0, 2.799));
    EXPECT_GT(end, 0.0);
    for (double x : {2.0, 5.0, 8.0, 16.0}) {
      const double slope =
          (s.value(model->deflection(x + 0.5, 2.799)) - s.value(model->deflection(x - 0.5, 2.799))) / 1.0;
      const double theta = s.value(model->rotation(x, 2.799));
      if (shear_factor == 1.0) {
        EXPECT_LT(std::abs(theta), std::abs(slope)) << "x = " << x;
        EXPECT_NEAR(theta, slope, 0.06 * end) << "x = " << x;
      } else {
        EXPECT_NEAR(theta, slope, 0.003 * end) << "x = " << x;
      }
    }
  }
}

std::string EnvelopeConfig(const std::string& bridge, const std::string& method, bool envelopes) {
  const bool beam = bridge.find("type: beam") != std::string::npos;
  return bridge + "vehicles: [{include: vehicles/control_truck.yaml, speed: 15.0" + (beam ? "" : ", centreline_y: 4.0") +
         "}]\n" +
         "road: {approach: 5.0, roughness: {model: iso8608, class: B, seed: 4}}\n" +
         "analysis: {time_step: 0.002, method: " + method + ", modes: 12, free_vibration: 0.2}\n" +
         "outputs:\n  sections: [{name: m, x: 5.0}]\n  shears: [{name: v, x: 5.0}, {name: v0, x: 0.0}]\n" +
         "  deflections: [{name: d, x: 10.0" + (beam ? "" : ", y: 4.663") +
         "}]\n  rotations: [{name: t0, x: 0.0}]\n" + "  envelopes: " + (envelopes ? "true" : "false") + "\n";
}

SimulationResult RunText(const std::string& text) {
  ConfigDocument doc = ConfigDocumentFromString(text, std::string(BRVEAN_SOURCE_DIR) + "/configs/envelope_test.yaml");
  ExpandVehicleIncludes(&doc);
  return Simulate(ParseConfig(doc));
}

int Column(const SimulationResult& r, const std::string& name) {
  const auto it = std::find(r.output_columns.begin(), r.output_columns.end(), name);
  EXPECT_NE(it, r.output_columns.end()) << name;
  return static_cast<int>(it - r.output_columns.begin());
}

// The envelope at a mesh line is the max / min over the run of the
// quantity's history there: the same functionals, so to round-off. The
// deck's deflection envelope is over the line's nodes across the width: at
// least the centre girder's history. And asking for envelopes leaves every
// configured output as it was.
TEST(StructuralOutputs, EnvelopesAreTheHistoriesExtremes) {
  const std::string beam =
      "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.0e10, mass_per_length: 8000, mesh: {longitudinal: 20}}\n";
  const std::string deck =
      "bridge: {type: slab_on_girder, span: 20.0, width: 9.326, deck: {thickness: 0.2, youngs_modulus: 3.4e10, "
      "poisson_ratio: 0.2, density: 2400}, girders: {y: [0.933, 2.799, 4.663, 6.527, 8.393], eccentricity: 0.85, "
      "area: 0.55, inertia: 0.1, inertia_lateral: 0.02, torsion_ratio: 0.1, youngs_modulus: 3.4e10, density: 2500, "
      "bottom_fibre: 0.65}, mesh: {longitudinal: 16, transverse: 6}}\n";
  for (const std::string& bridge : {beam, deck}) {
    for (const char* method : {"full", "modal"}) {
      const SimulationResult with = RunText(EnvelopeConfig(bridge, method, true));
      const SimulationResult without = RunText(EnvelopeConfig(bridge, method, false));
      ASSERT_EQ(with.output_columns, without.output_columns);
      EXPECT_LE((with.outputs - without.outputs).cwiseAbs().maxCoeff(),
                1e-12 * without.outputs.cwiseAbs().maxCoeff());
      const Envelopes& e = with.envelopes;
      ASSERT_FALSE(e.empty());
      EXPECT_TRUE(without.envelopes.empty());
      auto line = [&](double x) {
        const auto it = std::find_if(e.x.begin(), e.x.end(), [&](double v) { return std::abs(v - x) < 1e-9; });
        EXPECT_NE(it, e.x.end()) << x;
        return static_cast<size_t>(it - e.x.begin());
      };
      auto expect_extremes = [&](const std::string& column, double max, double min) {
        const auto h = with.outputs.col(Column(with, column));
        const double scale = h.cwiseAbs().maxCoeff();
        EXPECT_GT(scale, 0.0);
        EXPECT_NEAR(max, h.maxCoeff(), 1e-9 * scale) << column << " " << method;
        EXPECT_NEAR(min, h.minCoeff(), 1e-9 * scale) << column << " " << method;
      };
      const size_t l5 = line(5.0), l0 = line(0.0), l10 = line(10.0);
      expect_extremes("moment:m", e.moment_max[l5], e.moment_min[l5]);
      expect_extremes("shear:v", e.shear_max[l5], e.shear_min[l5]);
      expect_extremes("shear:v0", e.shear_max[l0], e.shear_min[l0]);
      const auto d = with.outputs.col(Column(with, "deflection:d"));
      if (bridge == beam) {
        expect_extremes("deflection:d", e.deflection_max[l10], e.deflection_min[l10]);
        EXPECT_EQ(e.x.size(), 21u);
      } else {
        EXPECT_GE(e.deflection_max[l10], d.maxCoeff() - 1e-12 * d.maxCoeff());
        EXPECT_LE(e.deflection_min[l10], d.minCoeff() + 1e-12 * d.maxCoeff());
        EXPECT_EQ(e.x.size(), 17u);
      }
      EXPECT_EQ(e.moment_max[l0], 0.0);  // a pinned end
      EXPECT_GT(with.outputs.col(Column(with, "rotation:t0")).maxCoeff(), 0.0);
    }
  }
}

}  // namespace
}  // namespace brvean
