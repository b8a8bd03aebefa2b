// Euler-Bernoulli beam model against closed forms and the seed paper's Table 1.
#include <gtest/gtest.h>

#include <cmath>

#include "brvean/beam_model.h"
#include "brvean/influence.h"
#include "brvean/natural_modes.h"
#include "brvean/sparse_solver.h"

namespace brvean {
namespace {

std::unique_ptr<BeamModel> MakeBeam(double span, double ei, double m, int elements,
                                    std::vector<double> required = {}) {
  BeamSpec spec;
  spec.span = span;
  spec.flexural_rigidity = ei;
  spec.mass_per_length = m;
  spec.bottom_fibre = 0.5;
  spec.x_lines = MeshLines(0, span, elements, required);
  return std::make_unique<BeamModel>(spec);
}

// Seed paper Table 1: f1 = 10.15, 5.09, 3.35 Hz for the 10, 20 and 30 m
// bridges; by Eq. (31) f1 = (pi / 2 L^2) sqrt(EI / m). Tolerance 0.5% as the
// issue asks: the table's values are rounded to 3-4 digits.
TEST(BeamModel, Table1FundamentalFrequencies) {
  struct Case {
    double span, m, ei, f1;
  };
  for (const Case c : {Case{10, 4526.25, 1.89e9, 10.15}, Case{20, 8613.5, 14.45e9, 5.09},
                       Case{30, 8613.5, 31.66e9, 3.35}}) {
    const auto beam = MakeBeam(c.span, c.ei, c.m, 40);
    const NaturalModes modes = SolveNaturalModes(*beam, 3);
    EXPECT_NEAR(modes.frequencies_hz()(0), c.f1, 0.005 * c.f1) << c.span << " m";
    // Higher modes follow j^2 (Eq. 31): f2 = 4 f1 to FE accuracy (1e-3 at 40 elements).
    EXPECT_NEAR(modes.frequencies_hz()(1) / modes.frequencies_hz()(0), 4.0, 4e-3);
    EXPECT_EQ(modes.labels[0].half_waves, 1);
    EXPECT_EQ(modes.labels[1].half_waves, 2);
  }
}

// Midspan point load P: deflection P L^3 / 48 EI, moment P L / 4. Hermite
// elements are exact at the nodes for nodal loads, so 1e-6 relative holds.
TEST(BeamModel, MidspanPointLoadMatchesClosedForm) {
  const double span = 20, ei = 14.45e9, p = 1.0e5;
  const auto beam = MakeBeam(span, ei, 8613.5, 16, {10.0});
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(beam->stiffness()));
  const LoadSite site = beam->vertical_load(10.0, 0);
  const Vector d = solver.solve(Vector(p * site.load.dense(beam->dof_count())));
  const double w = beam->deflection(10.0, 0).evaluate(d);
  const ResponseFunctional m = beam->section_moment(10.0);
  const double moment = m.evaluate(d) + m.load_term(site, p);
  EXPECT_NEAR(w, p * span * span * span / (48 * ei), 1e-6 * w);
  EXPECT_NEAR(moment, p * span / 4, 1e-6 * p * span / 4);
  EXPECT_NEAR(beam->vertical_reaction_sum(d), p, 1e-9 * p);
}

// A load inside an element (not at a node): the section moment at a node next
// to the loaded element, and at others, equals statics of a simple span,
// M(x) = P a (L - x) / L for a <= x, P x (L - a) / L for a >= x. This exercises
// the element-load term of the cut (the Hermite slope share at the cut node).
TEST(BeamModel, SectionMomentIsExactForLoadsBetweenNodes) {
  const double span = 30, ei = 31.66e9, p = 2.0e5;
  const auto beam = MakeBeam(span, ei, 8613.5, 12);  // nodes every 2.5 m
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(beam->stiffness()));
  for (const double a : {1.3, 11.2, 13.7, 21.0}) {
    const LoadSite site = beam->vertical_load(a, 0);
    const Vector d = solver.solve(Vector(p * site.load.dense(beam->dof_count())));
    for (const double x : {2.5, 12.5, 15.0, 22.5}) {
      const double expected = a <= x ? p * a * (span - x) / span : p * x * (span - a) / span;
      const ResponseFunctional m = beam->section_moment(x);
      EXPECT_NEAR(m.evaluate(d) + m.load_term(site, p), expected, 1e-6 * p * span / 4)
          << "load at " << a << ", section at " << x;
    }
  }
}

// Influence lines: the peak midspan moment of two axles on a simple span by
// statics (Six Mile Creek truck: about 311 kN m by statics): rear axle
// 89.76 kN at midspan, front 45.62 kN at 8.764 m:
// M = 89.76 * 11.28/4 + 45.62 * (11.28 - 8.764)/2 = 310.5 kN m.
TEST(BeamModel, InfluenceLinePeakOfTwoAxleTruck) {
  const auto beam = MakeBeam(11.28, 1e10, 5000, 24, {5.64});
  BridgeConfig bridge;
  bridge.type = BridgeType::kBeam;
  VehicleConfig truck;
  RigidTruckParameters axles;
  axles.axle_offsets = {0.0, 3.124};
  axles.axle_mass = {4650, 9150};
  truck.parameters = axles;
  const auto loads = StaticWheelLoads(truck, bridge);
  ASSERT_EQ(loads.size(), 2u);
  std::vector<double> positions;
  for (int k = 0; k <= 1442; ++k) positions.push_back(k * 0.01);
  positions.push_back(5.64 + 3.124);  // rear axle exactly at midspan
  const std::vector<CompiledOutput> outputs = {{"moment:mid", beam->section_moment(5.64)}};
  const InfluenceTable t = StaticInfluence(*beam, outputs, loads, positions);
  const double p1 = 4650 * kGravity, p2 = 9150 * kGravity;
  const double expected = p2 * 11.28 / 4 + p1 * (11.28 - 8.764) / 2;
  EXPECT_NEAR(t.values.col(0).maxCoeff(), expected, 1e-6 * expected);
  EXPECT_NEAR(expected, 311e3, 0.01 * 311e3);  // the published statics' bound
}

}  // namespace
}  // namespace brvean
