// The eccentric stiffener: a single T-beam strip (slab + one girder offset e
// below it) against beam theory with the composite second moment of area.
#include <gtest/gtest.h>

#include <cmath>

#include "brvean/natural_modes.h"
#include "brvean/slab_girder_model.h"
#include "brvean/sparse_solver.h"

namespace brvean {
namespace {

struct TBeam {
  double span = 20, b = 2.0, t = 0.2, area = 0.3, inertia = 0.04, e = 0.6;
  double youngs = 3.0e10, density = 2500;
};

SlabGirderSpec Spec(const TBeam& c) {
  SlabGirderSpec spec;
  spec.span = c.span;
  spec.width = c.b;
  spec.deck.thickness = c.t;
  spec.deck.youngs_modulus = c.youngs;
  spec.deck.poisson_ratio = 0.0;  // a strip with free edges is uniaxial: nu = 0 keeps it E
  spec.deck.density = c.density;
  GirderSection g;
  g.eccentricity = c.e;
  g.area = c.area;
  g.inertia = c.inertia;
  g.inertia_lateral = c.inertia;
  g.youngs_modulus = c.youngs;
  g.shear_modulus = c.youngs / 2;
  g.torsional_rigidity = 0.1 * c.youngs * c.inertia;
  g.density = c.density;
  g.bottom_fibre = 0.4;
  spec.girders = {g};
  spec.girder_y = {c.b / 2};
  spec.x_lines = MeshLines(0, c.span, 40, {});
  spec.y_lines = MeshLines(0, c.b, 2, {c.b / 2});
  return spec;
}

double ModelFrequency(const TBeam& c) {
  const SlabGirderModel model(Spec(c));
  const NaturalModes modes = SolveNaturalModes(model, 6);
  for (int k = 0; k < modes.omega.size(); ++k)
    if (modes.labels[k].kind == "bending" && modes.labels[k].half_waves == 1)
      return modes.frequencies_hz()(k);
  ADD_FAILURE() << "no first bending mode";
  return 0;
}

// f1 = (pi / 2 L^2) sqrt(E I / m) (the pinned beam's closed form), m = rho (b t + A).
double BeamFrequency(const TBeam& c, double second_moment) {
  const double m = c.density * (c.b * c.t + c.area);
  return M_PI / (2 * c.span * c.span) * std::sqrt(c.youngs * second_moment / m);
}

// Composite I about the composite centroid, d = A e / (b t + A) below the
// deck mid-plane: I_c = b t^3/12 + b t d^2 + I_g + A (e - d)^2 (parallel axes).
TEST(EccentricGirder, TBeamFrequencyFollowsCompositeInertia) {
  const TBeam c;
  const double d = c.area * c.e / (c.b * c.t + c.area);
  const double ic =
      c.b * std::pow(c.t, 3) / 12 + c.b * c.t * d * d + c.inertia + c.area * std::pow(c.e - d, 2);
  const double expected = BeamFrequency(c, ic);
  EXPECT_NEAR(ModelFrequency(c), expected, 0.02 * expected);
  // Without the A d^2 terms the frequency would be far lower: the test can tell.
  const double naive = BeamFrequency(c, c.inertia + c.b * std::pow(c.t, 3) / 12);
  EXPECT_GT(expected / naive, 1.3);
}

// With the offset set to zero both parts bend about the same axis:
// I = I_g + b t^3 / 12, no parallel-axis gain.
TEST(EccentricGirder, ZeroEccentricityRemovesParallelAxisGain) {
  TBeam c;
  c.e = 0;
  const double expected = BeamFrequency(c, c.inertia + c.b * std::pow(c.t, 3) / 12);
  EXPECT_NEAR(ModelFrequency(c), expected, 0.02 * expected);
}

// Gauge recovery: a midspan point load P on the girder line; at x = L/4 the
// section moment is P L / 8 and the bottom-fibre strain by composite beam
// theory eps = M (e + c - d) / (E I_c) (plane sections). Within 2%: the model
// adds only shear deformation and the deck's local response, far from here.
TEST(EccentricGirder, BottomFibreStrainFollowsCompositeSection) {
  const TBeam c;
  const SlabGirderModel model(Spec(c));
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(model.stiffness()));
  const double p = 1.0e5;
  const LoadSite site = model.vertical_load(c.span / 2, c.b / 2);
  const Vector d = solver.solve(Vector(p * site.load.dense(model.dof_count())));
  const double dc = c.area * c.e / (c.b * c.t + c.area);
  const double ic = c.b * std::pow(c.t, 3) / 12 + c.b * c.t * dc * dc + c.inertia +
                    c.area * std::pow(c.e - dc, 2);
  const double moment = p * c.span / 8;
  const double expected = moment * (c.e + 0.4 - dc) / (c.youngs * ic);
  EXPECT_NEAR(model.section_moment(c.span / 4).evaluate(d), moment, 1e-6 * moment);
  EXPECT_NEAR(model.gauge_strain(c.span / 4, {0}).evaluate(d), expected, 0.02 * expected);
}

// An upstand (e < 0: the girder above the deck, a parapet or kerb). The
// structure mirrored through the deck's mid-plane is the downstand one (the
// slab is symmetric about it), so every natural frequency must be the same
// to round-off; and the composite-section strain at the upstand's lower
// fibre z = e + c (below the mid-plane, here -0.2 m: above it) is
// M (z - d) / (E I_c) with d = A e / (b t + A) < 0, the same plane-sections
// formula as above (2%).
TEST(EccentricGirder, UpstandIsTheMirrorOfTheDownstand) {
  TBeam down, up;
  up.e = -down.e;
  const NaturalModes a = SolveNaturalModes(SlabGirderModel(Spec(down)), 6, false);
  const NaturalModes b = SolveNaturalModes(SlabGirderModel(Spec(up)), 6, false);
  ASSERT_EQ(a.omega.size(), b.omega.size());
  for (int k = 0; k < a.omega.size(); ++k) EXPECT_NEAR(b.omega(k) / a.omega(k), 1.0, 1e-9) << k;
  const SlabGirderModel model(Spec(up));
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(model.stiffness()));
  const double p = 1.0e5;
  const Vector d = solver.solve(
      Vector(p * model.vertical_load(up.span / 2, up.b / 2).load.dense(model.dof_count())));
  const double dc = up.area * up.e / (up.b * up.t + up.area);
  const double ic = up.b * std::pow(up.t, 3) / 12 + up.b * up.t * dc * dc + up.inertia +
                    up.area * std::pow(up.e - dc, 2);
  const double moment = p * up.span / 8;
  const double expected = moment * (up.e + 0.4 - dc) / (up.youngs * ic);
  EXPECT_GT(expected, 0.0);  // tension: below the composite centroid
  EXPECT_NEAR(model.gauge_strain(up.span / 4, {0}).evaluate(d), expected, 0.02 * expected);
}

}  // namespace
}  // namespace brvean
