// Slab-on-girder decks on several spans, on bearings and with segments
//, against the beam with the composite section, closed forms and
// equilibrium:
// - two equal continuous spans: frequencies (the antisymmetric mode is the
//   simply supported span, the symmetric one the clamped-pinned span:
//   lambda L = pi, 3.9266) and the uniform load's reactions and pier moment
//   (3/8, 10/8, 3/8 of q L per span; -q L^2 / 8) vs the composite beam;
// - static equilibrium of every support line's reaction with point loads,
//   and the section moment by the free-body cut (to round-off);
// - simple spans: no force or moment across the joint, a degenerate pair of
//   frequencies for two equal spans;
// - bearings: the frequency drop on springs vs the beam model on springs
//   (itself checked against the closed form in multispan_beam_test);
// - segments: a factor on the girders' E over the whole deck equals scaling
//   the girders' E, and a local loss moves the deflection as the composite
//   beam says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "brvean/bridge_model.h"
#include "brvean/interaction_solver.h"
#include "brvean/natural_modes.h"
#include "brvean/slab_girder_model.h"
#include "brvean/sparse_solver.h"
#include "test_decks.h"

namespace brvean {
namespace {

using test_decks::BeamOf;
using test_decks::Composite;
using test_decks::CompositeOf;
using test_decks::Deck;

// The first `count` modes whose deflection is of one sign across the deck at
// the quarter point of the first span, and the same on the outer girders
// (bending, not torsion or plate modes).
std::vector<double> BendingFrequencies(const BridgeModel& model, int count, double x) {
  const NaturalModes modes = SolveNaturalModes(model, 16, false);
  std::vector<double> out;
  const auto left = model.deflection(x, 0.933), right = model.deflection(x, 8.393), centre = model.deflection(x, 4.663);
  for (int k = 0; k < modes.omega.size() && static_cast<int>(out.size()) < count; ++k) {
    const Vector phi = modes.shapes.col(k);
    const double l = left.evaluate(phi), r = right.evaluate(phi), c = centre.evaluate(phi);
    if (std::abs(l - r) < 0.2 * std::abs(c) && std::abs(c) > 0) out.push_back(modes.frequencies_hz()(k));
  }
  return out;
}

// Two equal continuous spans of 28 m. The antisymmetric mode has no moment
// over the pier: it is the one-span deck's first mode (same mesh), up to
// the longitudinal restraint: the deck is held in x at x = 0 only (not at
// the pier), so the two-span structure is not exactly symmetric and the
// deck's longitudinal inertia (composite bending moves the mid-plane in x)
// mixes a little of the symmetric class in. Measured: 0.03% apart (the two
// spans' amplitudes 1.3% apart). Both bending modes against the composite beam's closed forms
// f = (lambda L)^2 / (2 pi L^2) sqrt(EI / m), lambda L = pi and 3.9266
// (the continuous beam's closed form). Measured: the deck is 1.1% and 2.7% below the
// Euler-Bernoulli beam (the girders' shear deformation and the 9.3 m
// flange's shear lag lower the symmetric mode, whose half-waves are shorter,
// more), so f2 / f1 = 1.537 against the beam's 1.5622.
TEST(MultiSpanDeck, TwoSpanFrequenciesFollowTheCompositeBeam) {
  const BridgeConfig deck = Deck({28.0, 28.0}, Continuity::kContinuous, 40);
  const auto model = BuildBridgeModel(deck, {});
  const auto f = BendingFrequencies(*model, 2, 7.0);
  ASSERT_EQ(f.size(), 2u);
  const auto one = BuildBridgeModel(Deck({28.0}, Continuity::kContinuous, 20), {});
  const double single = BendingFrequencies(*one, 1, 7.0).at(0);
  EXPECT_NEAR(f[0], single, 1e-3 * single);

  const Composite c = CompositeOf(deck);
  const double base = std::sqrt(c.ei / c.mass) / (2 * M_PI * 28.0 * 28.0);
  const double f1 = M_PI * M_PI * base, f2 = 3.926602312 * 3.926602312 * base;
  std::printf("two 28 m spans: deck %.4f %.4f Hz, composite beam %.4f %.4f Hz (%+.2f%%, %+.2f%%), f2/f1 %.4f\n", f[0],
              f[1], f1, f2, 100 * (f[0] / f1 - 1), 100 * (f[1] / f2 - 1), f[1] / f[0]);
  EXPECT_NEAR(f[0], f1, 0.02 * f1);
  EXPECT_NEAR(f[1], f2, 0.04 * f2);
  EXPECT_LT(f[1] / f[0], 1.5622);
  EXPECT_GT(f[1] / f[0], 0.97 * 1.5622);
}

// Uniform load q (N/m^2) on two equal continuous spans L: end reactions
// 3/8 q W L, pier 10/8 q W L, pier moment -q W L^2 / 8 (three-moment
// equation for a prismatic beam: independent of EI). The deck within 1%
// (shear deformation of the girders shifts a little load off the pier).
TEST(MultiSpanDeck, TwoSpanUniformLoadReactionsAndPierMoment) {
  const double L = 28.0, q = 1e4;
  const BridgeConfig deck = Deck({L, L}, Continuity::kContinuous, 40);
  const auto model = BuildBridgeModel(deck, {L});
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(model->stiffness()));
  const Vector d = solver.solve(model->uniform_load(q));
  const double ql = q * deck.width * L;
  double r[3];
  for (int k = 0; k < 3; ++k) r[k] = model->support_reaction(k, 0, 0).evaluate(d);
  // The loads on the support lines' own nodes go straight into them and are
  // not in uniform_load (constrained dofs): add them, q W h / 2 per line
  // (h the first and last element length; 2 x at the pier).
  const double h = L / 20;
  r[0] += q * deck.width * h / 2, r[2] += q * deck.width * h / 2, r[1] += q * deck.width * h;
  const double m = model->section_moment(L).evaluate(d);
  std::printf("two spans, uniform load: reactions %.5f %.5f %.5f q W L (beam 0.375 1.25 0.375), pier moment %.5f q W L^2 "
              "(beam -0.125)\n",
              r[0] / ql, r[1] / ql, r[2] / ql, m / (ql * L));
  EXPECT_NEAR(r[0] + r[1] + r[2], 2 * ql, 1e-9 * ql);
  EXPECT_NEAR(r[1] / ql, 1.25, 0.01 * 1.25);
  EXPECT_NEAR(r[0] / ql, 0.375, 0.01 * 1.25);
  EXPECT_NEAR(m / (ql * L), -0.125, 0.01 * 0.125);
}

// Point loads on three continuous spans: the reactions (with the loads'
// shares on support nodes, through the cuts) sum to the applied load, and
// the section moment at any line equals the free body's: R_0 x - sum of
// the loads left of x times their arm, both to round-off.
TEST(MultiSpanDeck, ReactionsAndMomentsByEquilibrium) {
  for (Continuity c : {Continuity::kContinuous, Continuity::kSimple}) {
    const BridgeConfig deck = Deck({20.0, 25.0, 20.0}, c, 26);
    const std::vector<double> sections = {7.0, 20.0, 31.0, 45.0};
    const auto model = BuildBridgeModel(deck, sections);
    SparseSpdSolver solver;
    ASSERT_TRUE(solver.factor(model->stiffness()));
    struct Load { double x, y, p; };
    const Load loads[] = {{0.4, 2.0, 9e4}, {11.3, 5.5, 1.2e5}, {27.9, 8.0, 7e4}, {52.0, 1.0, 6e4}};
    Vector f = Vector::Zero(model->dof_count());
    std::vector<LoadSite> sites;
    for (const Load& l : loads) {
      sites.push_back(model->vertical_load(l.x, l.y));
      f += l.p * sites.back().load.dense(model->dof_count());
    }
    const Vector d = solver.solve(f);
    auto reaction = [&](int k) {
      const ResponseFunctional r = model->support_reaction(k, 0, 0);
      double v = r.evaluate(d);
      for (size_t i = 0; i < sites.size(); ++i) v += r.load_term(sites[i], loads[i].p);
      return v;
    };
    double total = 0, applied = 0;
    for (int k = 0; k < 4; ++k) total += reaction(k);
    for (const Load& l : loads) applied += l.p;
    EXPECT_NEAR(total, applied, 1e-9 * applied);
    for (double x : sections) {
      double expected = 0;
      for (int k = 0; k < 4; ++k)
        if (model->extent().supports()[k] < x - 1e-9) expected += reaction(k) * (x - model->extent().supports()[k]);
      for (const Load& l : loads)
        if (l.x < x) expected -= l.p * (x - l.x);
      const double m = model->section_moment(x).evaluate(d);
      EXPECT_NEAR(m, expected, 1e-8 * applied * 20) << "x = " << x;
      if (c == Continuity::kSimple && (x == 20.0 || x == 45.0)) {
        EXPECT_EQ(m, 0.0) << "a joint carries no moment";
      }
    }
    if (c == Continuity::kSimple) {
      // Each span is its own statically determinate structure: moments about
      // the far support line give the near line's reaction, R_0 = sum P (20 -
      // x) / 20 for span 1's loads, R_3 = P (52 - 45) / 20 for span 3's.
      EXPECT_NEAR(reaction(0), (9e4 * 19.6 + 1.2e5 * 8.7) / 20, 1e-9 * applied);
      EXPECT_NEAR(reaction(3), 6e4 * 7.0 / 20, 1e-9 * applied);
    }
  }
}

// Two equal simple spans are two identical structures: every frequency
// comes twice (to solver precision), and the first equals the one-span deck's.
TEST(MultiSpanDeck, SimpleSpansAreIndependentStructures) {
  const auto two = BuildBridgeModel(Deck({20.0, 20.0}, Continuity::kSimple, 40), {});
  const auto one = BuildBridgeModel(Deck({20.0}, Continuity::kContinuous, 20), {});
  const NaturalModes m2 = SolveNaturalModes(*two, 4, false), m1 = SolveNaturalModes(*one, 2, false);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(m2.omega(2 * k), m2.omega(2 * k + 1), 1e-7 * m2.omega(2 * k));
    EXPECT_NEAR(m2.omega(2 * k), m1.omega(k), 1e-7 * m1.omega(k));
  }
}

// Elastic bearings: the first frequency on springs relative to rigid
// supports, deck vs the composite beam model on springs of the whole line's
// stiffness (5 bearings of k). The ratio cancels most of the deck-vs-beam
// difference: within 1%.
TEST(MultiSpanDeck, BearingsLowerTheFrequencyAsTheBeamOnSprings) {
  const double k = 2.0e8;  // per bearing: soft enough to matter (assumed)
  BridgeConfig deck = Deck({20.0, 20.0}, Continuity::kContinuous, 40);
  BridgeConfig beam = BeamOf(deck, 80);
  const double rigid_deck = BendingFrequencies(*BuildBridgeModel(deck, {}), 1, 5.0)[0];
  const double rigid_beam = SolveNaturalModes(*BuildBridgeModel(beam, {}), 1, false).frequencies_hz()(0);
  deck.bearing_stiffness = {k};
  beam.bearing_stiffness = {5 * k};
  const double soft_deck = BendingFrequencies(*BuildBridgeModel(deck, {}), 1, 5.0)[0];
  const double soft_beam = SolveNaturalModes(*BuildBridgeModel(beam, {}), 1, false).frequencies_hz()(0);
  std::printf("bearings: deck %.4f -> %.4f Hz (x%.4f), beam %.4f -> %.4f Hz (x%.4f)\n", rigid_deck, soft_deck,
              soft_deck / rigid_deck, rigid_beam, soft_beam, soft_beam / rigid_beam);
  EXPECT_LT(soft_beam / rigid_beam, 0.97);  // the springs matter
  EXPECT_NEAR(soft_deck / rigid_deck, soft_beam / rigid_beam, 0.01);
}

// Segments: a factor f on the whole length equals the girders' E times f
// (frequencies to 1e-10); a 40% loss of the girders' E over 8 .. 12 m of a
// 20 m span raises the midspan deflection under a central load as the
// composite beam with EI(f) there says (unit-load method: the beam model
// with a segment), within 2%.
TEST(MultiSpanDeck, SegmentsScaleTheGirders) {
  BridgeConfig deck = Deck({20.0}, Continuity::kContinuous, 20);
  deck.segments = {{0.0, 20.0, 0.7}};
  BridgeConfig scaled = Deck({20.0}, Continuity::kContinuous, 20);
  for (double& e : scaled.girders.youngs_modulus) e *= 0.7;
  const NaturalModes a = SolveNaturalModes(*BuildBridgeModel(deck, {}), 3, false);
  const NaturalModes b = SolveNaturalModes(*BuildBridgeModel(scaled, {}), 3, false);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.omega(k), b.omega(k), 1e-10 * b.omega(k));

  auto midspan = [](const BridgeConfig& c) {
    const auto m = BuildBridgeModel(c, {10.0});
    SparseSpdSolver s;
    s.factor(m->stiffness());
    const double y = c.type == BridgeType::kBeam ? 0.0 : 4.663;
    const Vector d = s.solve(Vector(1e5 * m->vertical_load(10.0, y).load.dense(m->dof_count())));
    // the deck: the mean over the girders (the beam's deflection is the section's)
    if (c.type == BridgeType::kBeam) return m->deflection(10.0, 0).evaluate(d);
    double w = 0;
    for (double yg : c.girders.y) w += m->deflection(10.0, yg).evaluate(d) / 5;
    return w;
  };
  BridgeConfig intact = Deck({20.0}, Continuity::kContinuous, 40), damaged = intact;
  damaged.segments = {{8.0, 12.0, 0.6}};
  BridgeConfig beam = BeamOf(intact, 80), beam_damaged = beam;
  beam_damaged.segments = {{8.0, 12.0, CompositeOf(intact, 0.6).ei / CompositeOf(intact).ei}};
  const double deck_ratio = midspan(damaged) / midspan(intact), beam_ratio = midspan(beam_damaged) / midspan(beam);
  std::printf("segment 8-12 m, girders' E x0.6: deck deflection x%.4f, composite beam x%.4f\n", deck_ratio, beam_ratio);
  EXPECT_GT(beam_ratio, 1.05);
  EXPECT_NEAR(deck_ratio, beam_ratio, 0.02 * beam_ratio);
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// mass_factor over the whole deck: the girders' and the slab's density x 1.5
// scale M by 1.5 and leave K, so every frequency / sqrt(1.5) (to round-off);
// over half of it the frequency drops by less.
TEST(MultiSpanDeck, SegmentsMassFactorScalesTheMass) {
  BridgeConfig deck = Deck({20.0}, Continuity::kContinuous, 16);
  const NaturalModes base = SolveNaturalModes(*BuildBridgeModel(deck, {}), 4, false);
  deck.segments = {{0.0, 20.0, 1.0, 1.5}};
  const NaturalModes heavy = SolveNaturalModes(*BuildBridgeModel(deck, {}), 4, false);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(heavy.omega(k), base.omega(k) / std::sqrt(1.5), 1e-8 * base.omega(k));
  deck.segments = {{0.0, 10.0, 1.0, 1.5}};
  const NaturalModes half = SolveNaturalModes(*BuildBridgeModel(deck, {}), 1, false);
  EXPECT_LT(half.omega(0), 0.95 * base.omega(0));
  EXPECT_GT(half.omega(0), 1.02 * heavy.omega(0));
}

// A moving force on two continuous deck spans (20 + 20 m, 25 m/s, over the
// middle girder): the acceleration output against the deflection history of
// the same full run (average-acceleration Newmark makes the second
// difference of d equal (a_{i-1} + 2 a_i + a_{i+1}) / 4: to round-off), and
// the modal method (60 modes) against the full one: deflection within 0.5%
// of its peak, reactions within 1% of P, acceleration within 1.5% of its
// peak (see below; the beam's is within 1%, multispan_beam_test).
TEST(MultiSpanDeck, AccelerationsAndReactionsModalAgainstFull) {
  const double p = 1.0e5;
  Config c;
  c.bridge = Deck({20.0, 20.0}, Continuity::kContinuous, 32);
  c.bridge.mesh_transverse = 6;
  VehicleConfig veh;
  veh.model = "moving_force";
  veh.speed = 25.0;
  veh.centreline_y = 4.663;
  veh.parameters = MovingForceParameters{{0.0}, {p}};
  c.vehicles = {veh};
  c.road.approach = 0.0;
  c.analysis.time_step = 5e-4;
  c.analysis.method = SolverMethod::kFull;
  c.analysis.free_vibration = 0.0;
  c.outputs.deflections = {{"mid", 10.0, 0.933}};
  c.outputs.accelerations = {{"mid", 10.0, 0.933}};
  c.outputs.reactions = {{"r0", 0}, {"r1", 1}, {"r2", 2}};
  const SimulationResult full = Simulate(c);
  ASSERT_EQ(full.output_columns[1], "acceleration:mid");
  const double dt = c.analysis.time_step;
  double peak_a = 0, err_fd = 0;
  for (Eigen::Index i = 1; i + 1 < full.outputs.rows(); ++i) {
    const double fd = (full.outputs(i + 1, 0) - 2 * full.outputs(i, 0) + full.outputs(i - 1, 0)) / (dt * dt);
    const double mean = (full.outputs(i - 1, 1) + 2 * full.outputs(i, 1) + full.outputs(i + 1, 1)) / 4;
    peak_a = std::max(peak_a, std::abs(full.outputs(i, 1)));
    err_fd = std::max(err_fd, std::abs(fd - mean));
  }
  Config modal = c;
  modal.analysis.method = SolverMethod::kModal;
  modal.analysis.modes = 60;
  const SimulationResult m = Simulate(modal);
  // Accelerations and the reactions' inertia part carry the full model's
  // high-frequency content: a point load moving over bilinear shells changes
  // its nodal rates at every mesh line, which excites modes far above any a
  // truncated basis keeps (the difference does not shrink with more modes:
  // 11.2 / 8.5 / 5.4 / 6.8% of the acceleration peak at 30 / 60 / 120 / 240).
  // Compared as an accelerometer record is read, low-passed: a centred
  // 10 ms moving average applied twice (a triangle, first zero at 100 Hz)
  // on both. Measured: 1.16% of the peak at 60 modes, 1.03% at 150: what
  // remains is the truncated modes' quasi-static part, which the modal
  // method adds to displacement functionals but not to accelerations
  // (docs/interface_notes.md).
  auto box = [](const Vector& x) {
    Vector y(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const Eigen::Index lo = std::max<Eigen::Index>(0, i - 10), hi = std::min<Eigen::Index>(x.size() - 1, i + 10);
      y(i) = x.segment(lo, hi - lo + 1).mean();
    }
    return y;
  };
  Matrix fm = m.outputs, ff = full.outputs;
  for (int col = 1; col < 5; ++col) {
    fm.col(col) = box(box(m.outputs.col(col)));
    ff.col(col) = box(box(full.outputs.col(col)));
  }
  double peak_w = 0, err_w = 0, err_a = 0, err_r = 0, raw_a = 0;
  for (Eigen::Index i = 0; i < m.outputs.rows(); ++i) {
    peak_w = std::max(peak_w, std::abs(full.outputs(i, 0)));
    err_w = std::max(err_w, std::abs(m.outputs(i, 0) - full.outputs(i, 0)));
    raw_a = std::max(raw_a, std::abs(m.outputs(i, 1) - full.outputs(i, 1)));
    err_a = std::max(err_a, std::abs(fm(i, 1) - ff(i, 1)));
    for (int r = 2; r < 5; ++r) err_r = std::max(err_r, std::abs(fm(i, r) - ff(i, r)));
  }
  std::printf("deck, moving force: acceleration peak %.4f m/s^2, FD error %.4f%%; modal vs full: deflection %.3f%%, "
              "acceleration %.3f%% of peak (unfiltered %.3f%%), reactions %.3f%% of P (both low-passed)\n",
              peak_a, 100 * err_fd / peak_a, 100 * err_w / peak_w, 100 * err_a / peak_a, 100 * raw_a / peak_a,
              100 * err_r / p);
  EXPECT_GT(peak_a, 0.0);
  EXPECT_LT(err_fd, 0.01 * peak_a);
  EXPECT_LT(err_w, 0.005 * peak_w);
  EXPECT_LT(err_a, 0.015 * peak_a);
  EXPECT_LT(err_r, 0.01 * p);
}

}  // namespace
}  // namespace brvean
