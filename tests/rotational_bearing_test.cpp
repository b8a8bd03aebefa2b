// Supports with rotational restraint (partial end fixity) against closed
// forms and equilibrium:
// - the beam's natural frequencies with end springs k against the roots of
//   the transcendental characteristic equation (solved in the test by its
//   own 4 x 4 determinant), from pinned (k = 0) to clamped (k = inf);
// - the static end and span moments under a point load against the
//   flexibility (slope-deflection) closed form, unequal springs;
// - a deck on rotational bearings against the composite beam on the
//   whole line's rotational stiffness, and the deck's section moments by
//   the free body with the end springs' moment.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "brvean/beam_model.h"
#include "brvean/bridge_model.h"
#include "brvean/errors.h"
#include "brvean/natural_modes.h"
#include "brvean/sparse_solver.h"
#include "brvean/validation.h"
#include "test_decks.h"

namespace brvean {
namespace {

std::unique_ptr<BridgeModel> Beam(double span, double ei, double m, int elements, std::vector<double> rotational,
                                  std::vector<double> required = {}) {
  BridgeConfig b;
  b.type = BridgeType::kBeam;
  b.span = span;
  b.flexural_rigidity = ei;
  b.mass_per_length = m;
  b.mesh_longitudinal = elements;
  b.rotational_stiffness = std::move(rotational);
  return BuildBridgeModel(b, required);
}

// Free vibration of a uniform beam, w = A sin bx + B cos bx + C sinh bx +
// D cosh bx, w(0) = w(L) = 0, end springs k0, kL: the moment balance at the
// ends, EI w''(0) = k0 w'(0) and EI w''(L) = -kL w'(L) (k = 0 pinned,
// k -> inf clamped: w' = 0). Written in kappa = k L / EI and z = b L, the
// 4 x 4 determinant in (A, B, C, D); an infinite spring's row is w' = 0.
double CharacteristicDeterminant(double z, double kappa0, double kappaL) {
  const double s = std::sin(z), c = std::cos(z), sh = std::sinh(z), ch = std::cosh(z);
  // Rows scaled by L^n / z^n so that every entry is O(1) (or O(e^z)).
  double m[4][4] = {{0, 1, 0, 1}, {s, c, sh, ch}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  // x = 0: (L^2 w'' - kappa0 L w') / z^2 = -B + D - (kappa0 / z)(A + C)
  if (std::isinf(kappa0)) {
    const double r[4] = {1, 0, 1, 0};  // w'(0) = 0
    std::copy(r, r + 4, m[2]);
  } else {
    const double r[4] = {-kappa0 / z, -1, -kappa0 / z, 1};
    std::copy(r, r + 4, m[2]);
  }
  // x = L: (L^2 w'' + kappaL L w') / z^2
  const double w1[4] = {c, -s, ch, sh};        // L w'(L) / z
  const double w2[4] = {-s, -c, sh, ch};       // L^2 w''(L) / z^2
  for (int j = 0; j < 4; ++j) m[3][j] = std::isinf(kappaL) ? w1[j] : w2[j] + kappaL / z * w1[j];
  // Determinant by cofactors (4 x 4).
  auto det3 = [](double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  double det = 0;
  for (int j = 0; j < 4; ++j) {
    double minor[3][3];
    for (int r = 1; r < 4; ++r)
      for (int q = 0, col = 0; q < 4; ++q)
        if (q != j) minor[r - 1][col++] = m[r][q];
    det += (j % 2 ? -1 : 1) * m[0][j] * det3(minor);
  }
  return det / ch;  // scaled: the roots stay, the growth of cosh goes
}

// The first `count` roots z = b L, by scanning for sign changes and bisection.
std::vector<double> CharacteristicRoots(double kappa0, double kappaL, int count) {
  std::vector<double> roots;
  double a = 0.5, fa = CharacteristicDeterminant(a, kappa0, kappaL);
  for (double b = a + 0.01; static_cast<int>(roots.size()) < count; b += 0.01) {
    const double fb = CharacteristicDeterminant(b, kappa0, kappaL);
    if (fa * fb < 0) {
      double lo = a, hi = b, flo = fa;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi), fm = CharacteristicDeterminant(mid, kappa0, kappaL);
        if (flo * fm <= 0) hi = mid;
        else lo = mid, flo = fm;
      }
      roots.push_back(0.5 * (lo + hi));
    }
    a = b, fa = fb;
  }
  return roots;
}

// omega = z^2 / L^2 sqrt(EI / m). The closed form's own limits: pinned
// z = n pi, clamped 4.7300, 7.8532, 10.9956 (the clamped-clamped beam's
// tabulated roots), pinned-clamped 3.9266. Hermite cubics at 60 elements
// give the first three to well under 1e-6; asserted 1e-5.
TEST(RotationalBearings, BeamFrequenciesFollowTheCharacteristicEquation) {
  const double span = 20, ei = 14.45e9, m = 8613.5;
  const double inf = INFINITY;
  const std::vector<double> z_clamped = CharacteristicRoots(inf, inf, 3);
  EXPECT_NEAR(z_clamped[0], 4.730040745, 1e-7);
  EXPECT_NEAR(z_clamped[2], 10.99560784, 1e-7);
  EXPECT_NEAR(CharacteristicRoots(0, 0, 1)[0], M_PI, 1e-9);
  EXPECT_NEAR(CharacteristicRoots(0, inf, 1)[0], 3.926602312, 1e-7);
  struct Case {
    double kappa0, kappaL;
  };
  for (const Case c : {Case{0, 0}, Case{1, 1}, Case{10, 10}, Case{3, 30}, Case{100, 100}, Case{inf, inf},
                       Case{0, inf}}) {
    const auto beam = Beam(span, ei, m, 60, {c.kappa0 * ei / span, c.kappaL * ei / span});
    const NaturalModes modes = SolveNaturalModes(*beam, 3, false);
    const std::vector<double> z = CharacteristicRoots(c.kappa0, c.kappaL, 3);
    for (int k = 0; k < 3; ++k) {
      const double omega = z[k] * z[k] / (span * span) * std::sqrt(ei / m);
      EXPECT_NEAR(modes.omega(k), omega, 1e-5 * omega) << "kappa " << c.kappa0 << ", " << c.kappaL << " mode " << k;
    }
  }
  // The +17% first frequency of a partially fixed span: kappa = 1 at both
  // ends (z = 3.3985; the FE check above covers kappa = 1).
  const double f_pinned = M_PI * M_PI, f_partial = std::pow(CharacteristicRoots(1.0, 1.0, 1)[0], 2);
  EXPECT_NEAR(f_partial / f_pinned, 1.170, 0.002);
}

// A point load P at a (b = L - a) on a beam whose ends carry springs kA, kB.
// The simply supported beam's end rotations theta_A0 = P a b (L + b) / (6 EI L),
// theta_B0 = P a b (L + a) / (6 EI L); hogging end moments MA, MB turn the
// ends back by MA L / 3EI + MB L / 6EI (at A) and MB L / 3EI + MA L / 6EI (at
// B); each spring carries M = k theta. The 2 x 2 system gives MA, MB; the
// sagging moment at x is then P a (L - x) / L (x >= a) - MA (1 - x / L) - MB x / L,
// at the ends -MA and -MB. Hermite elements are exact at nodes for nodal
// loads: 1e-7 of P L / 4. The clamped limit is checked by the fixed-end
// moments P a b^2 / L^2 and P a^2 b / L^2.
TEST(RotationalBearings, BeamStaticMomentsBySlopeDeflection) {
  const double span = 18, ei = 2.0e9, p = 1.0e5, a = 6.0, b = span - a;
  struct Case {
    double ka, kb;
  };
  for (const Case c : {Case{2 * ei / span, 10 * ei / span}, Case{0.3 * ei / span, 0.0}, Case{INFINITY, INFINITY}}) {
    const auto beam = Beam(span, ei, 5000, 18, {c.ka, c.kb}, {a});
    SparseSpdSolver solver;
    ASSERT_TRUE(solver.factor(beam->stiffness()));
    const LoadSite site = beam->vertical_load(a, 0);
    const Vector d = solver.solve(Vector(p * site.load.dense(beam->dof_count())));
    double ma = 0, mb = 0;
    if (std::isinf(c.ka)) {
      ma = p * a * b * b / (span * span);
      mb = p * a * a * b / (span * span);
    } else {
      const double ta = p * a * b * (span + b) / (6 * ei * span), tb = p * a * b * (span + a) / (6 * ei * span);
      const double f = span / (3 * ei), g = span / (6 * ei);
      // MA (1 + kA f) + MB kA g = kA ta;  MA kB g + MB (1 + kB f) = kB tb
      const double a11 = 1 + c.ka * f, a12 = c.ka * g, a21 = c.kb * g, a22 = 1 + c.kb * f;
      const double det = a11 * a22 - a12 * a21;
      ma = (c.ka * ta * a22 - a12 * c.kb * tb) / det;
      mb = (a11 * c.kb * tb - a21 * c.ka * ta) / det;
    }
    auto moment = [&](double x) {
      const ResponseFunctional r = beam->section_moment(x);
      return r.evaluate(d) + r.load_term(site, p);
    };
    const double scale = p * span / 4;
    EXPECT_NEAR(moment(0.0), -ma, 1e-7 * scale) << c.ka;
    EXPECT_NEAR(moment(span), -mb, 1e-7 * scale) << c.ka;
    EXPECT_NEAR(moment(a), p * a * b / span - ma * b / span - mb * a / span, 1e-7 * scale) << c.ka;
    EXPECT_NEAR(moment(12.0), p * a * (span - 12.0) / span - ma * (1 - 12.0 / span) - mb * 12.0 / span, 1e-7 * scale);
    EXPECT_NEAR(beam->vertical_reaction_sum(d), p, 1e-9 * p);
  }
}

// The library refuses what it cannot build: a negative or NaN rotational
// stiffness, a list of the wrong length, per-girder values on a beam.
TEST(RotationalBearings, ValidationRefusesBadValues) {
  Config config;
  config.bridge.type = BridgeType::kBeam;
  config.bridge.span = 20;
  config.bridge.flexural_rigidity = 1e10;
  config.bridge.mass_per_length = 1e4;
  for (const std::vector<double>& bad : {std::vector<double>{-1.0}, std::vector<double>{NAN},
                                         std::vector<double>{1e9, 1e9, 1e9}}) {
    config.bridge.rotational_stiffness = bad;
    const std::vector<ConfigProblem> problems = BridgeConfigProblems(config);
    bool named = false;
    for (const auto& pr : problems) named = named || pr.path.find("rotational_stiffness") != std::string::npos;
    EXPECT_TRUE(named) << bad.size();
  }
  config.bridge.rotational_stiffness = {};
  config.bridge.rotational_stiffness_per_girder = {{1e9}, {1e9}};
  bool named = false;
  for (const auto& pr : BridgeConfigProblems(config)) named = named || pr.path.find("rotational_stiffness") != std::string::npos;
  EXPECT_TRUE(named);
}

// The Ma Tau Wai-like deck of multispan_deck_test on rotational bearings
// (kr per girder) against the composite beam on 5 kr: the first frequency's
// rise over pinned supports agrees within 1% (the ratio cancels most of the
// deck-vs-beam difference, as for vertical bearings). Then the deck's
// section moments under point loads by the free body: M(x) = M(0) + R0 x -
// sum P (x - a), with M(0) read from the end springs, to round-off.
BridgeConfig Deck(double span) { return test_decks::Deck({span}, Continuity::kContinuous, 24); }

double FirstBendingFrequency(const BridgeModel& model, double x) {
  const NaturalModes modes = SolveNaturalModes(model, 8, false);
  const auto left = model.deflection(x, 0.933), right = model.deflection(x, 8.393), centre = model.deflection(x, 4.663);
  for (int k = 0; k < modes.omega.size(); ++k) {
    const Vector phi = modes.shapes.col(k);
    const double l = left.evaluate(phi), r = right.evaluate(phi), c = centre.evaluate(phi);
    if (std::abs(l - r) < 0.2 * std::abs(c) && std::abs(c) > 0) return modes.frequencies_hz()(k);
  }
  return 0;
}

TEST(RotationalBearings, DeckFollowsTheBeamOnRotationalSprings) {
  const double span = 20;
  BridgeConfig deck = Deck(span);
  const test_decks::Composite composite = test_decks::CompositeOf(deck);
  const double ei = composite.ei, m = composite.mass;
  const double kr = 1.0 * ei / span / 5;  // per girder: kappa = 1 over the line (+17%)
  BridgeConfig beam;
  beam.type = BridgeType::kBeam;
  beam.span = span;
  beam.flexural_rigidity = ei;
  beam.mass_per_length = m;
  beam.mesh_longitudinal = 40;
  const double deck_pinned = FirstBendingFrequency(*BuildBridgeModel(deck, {}), 5.0);
  const double beam_pinned = SolveNaturalModes(*BuildBridgeModel(beam, {}), 1, false).frequencies_hz()(0);
  deck.rotational_stiffness = {kr};
  beam.rotational_stiffness = {5 * kr};
  const double deck_fixed = FirstBendingFrequency(*BuildBridgeModel(deck, {}), 5.0);
  const double beam_fixed = SolveNaturalModes(*BuildBridgeModel(beam, {}), 1, false).frequencies_hz()(0);
  std::printf("rotational bearings: deck %.4f -> %.4f Hz (x%.4f), beam %.4f -> %.4f Hz (x%.4f)\n", deck_pinned,
              deck_fixed, deck_fixed / deck_pinned, beam_pinned, beam_fixed, beam_fixed / beam_pinned);
  EXPECT_GT(beam_fixed / beam_pinned, 1.15);  // the springs matter
  EXPECT_NEAR(deck_fixed / deck_pinned, beam_fixed / beam_pinned, 0.01);
  // Clamped: the beam's (4.7300 / pi)^2 = 2.267. The clamp holds the girders
  // only: the slab's membrane takes its share of the end moment through
  // in-plane shear from the girder lines (shear lag at a concentrated
  // restraint), so the deck's rise is smaller than the beam's and above the
  // partial restraint's; and converged in the mesh (24 -> 48 elements along
  // the span: within 1%).
  deck.rotational_stiffness = {INFINITY};
  const double deck_clamped = FirstBendingFrequency(*BuildBridgeModel(deck, {}), 5.0);
  BridgeConfig fine = deck;
  fine.mesh_longitudinal = 48;
  const double fine_clamped = FirstBendingFrequency(*BuildBridgeModel(fine, {}), 5.0);
  std::printf("clamped deck: x%.4f, 48 elements x%.4f (beam x2.267)\n", deck_clamped / deck_pinned,
              fine_clamped / deck_pinned);
  EXPECT_LT(deck_clamped / deck_pinned, 2.267);
  EXPECT_GT(deck_clamped / deck_pinned, deck_fixed / deck_pinned + 0.5);
  EXPECT_NEAR(fine_clamped, deck_clamped, 0.01 * deck_clamped);
  // A 30 degree skew: the springs act about the skewed support line, so a
  // girder's bending rotation is restrained by k cos^2(skew) directly and
  // through its coupling with the twist; no closed form. Checked: the rise
  // lies between pinned and clamped, and a deck on bearings (nodes in x, y
  // rotations, the spring as sin theta_x + cos theta_y) is softer than on
  // rigid lines (nodes in the support line's basis, the spring on theta_s).
  BridgeConfig skew = Deck(span);
  skew.skew = 30;
  const double skew_pinned = FirstBendingFrequency(*BuildBridgeModel(skew, {}), 10.0);
  skew.rotational_stiffness = {kr};
  const double skew_fixed = FirstBendingFrequency(*BuildBridgeModel(skew, {}), 10.0);
  skew.bearing_stiffness = {2e9};  // on bearings (the nodes keep their x, y rotations)
  const double skew_bearings = FirstBendingFrequency(*BuildBridgeModel(skew, {}), 10.0);
  skew.bearing_stiffness = {};
  skew.rotational_stiffness = {INFINITY};
  const double skew_clamped = FirstBendingFrequency(*BuildBridgeModel(skew, {}), 10.0);
  std::printf("30 deg skew: pinned %.4f Hz, springs x%.4f, on bearings %.4f Hz, clamped x%.4f\n", skew_pinned,
              skew_fixed / skew_pinned, skew_bearings, skew_clamped / skew_pinned);
  EXPECT_GT(skew_fixed / skew_pinned, 1.10);
  EXPECT_LT(skew_fixed / skew_pinned, 1.30);
  EXPECT_LT(skew_bearings, skew_fixed);
  EXPECT_GT(skew_clamped, skew_fixed);
  deck.rotational_stiffness = {};

  // Equilibrium of the deck's cuts, with unequal springs per girder and line.
  deck.rotational_stiffness = {};
  deck.rotational_stiffness_per_girder = {{kr, 2 * kr, kr, 0.5 * kr, kr}, {3 * kr, kr, kr, kr, 2 * kr}};
  const std::vector<double> sections = {0.0, 5.0, 10.0, 15.0, span};
  const auto model = BuildBridgeModel(deck, sections);
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(model->stiffness()));
  struct Load { double x, y, p; };
  const Load loads[] = {{3.3, 2.0, 9e4}, {11.3, 5.5, 1.2e5}, {17.9, 8.0, 7e4}};
  Vector f = Vector::Zero(model->dof_count());
  std::vector<LoadSite> sites;
  for (const Load& l : loads) {
    sites.push_back(model->vertical_load(l.x, l.y));
    f += l.p * sites.back().load.dense(model->dof_count());
  }
  const Vector disp = solver.solve(f);
  auto value = [&](const ResponseFunctional& r) {
    double v = r.evaluate(disp);
    for (size_t i = 0; i < sites.size(); ++i) v += r.load_term(sites[i], loads[i].p);
    return v;
  };
  const double r0 = value(model->support_reaction(0, 0, 0)), m0 = value(model->section_moment(0.0));
  EXPECT_LT(m0, -0.02 * 2.9e5 * span / 4);  // the restraint hogs, and noticeably
  for (double x : sections) {
    if (x == 0.0) continue;
    double expected = m0 + r0 * x;
    for (const Load& l : loads)
      if (l.x < x) expected -= l.p * (x - l.x);
    EXPECT_NEAR(value(model->section_moment(x)), expected, 1e-8 * 2.9e5 * span) << "x = " << x;
  }
}

// bridge.support_twist: free holds only w on the rigid support lines (the
// girders' ends twist freely), held (the default) also the rotation about
// the line's normal, on a square deck theta_x: the girders' twist (a fork
// support). No closed form; the checks are of the physics' sense: freeing a
// restraint can only lower a frequency (Rayleigh's principle: the admissible
// space grows); the first torsion mode drops by more than the first bending
// mode, which w = 0 along the line leaves almost as it was (within 0.5%).
// Measured: torsion -2.4% (square) and -2.2% (30 degrees), bending 0.00% and
// -0.01%; a free-web-end shell model's torsion modes of 30-45 degree decks
// lay 1.6-2.7% below the held support's, of the same order.
double FirstTorsionFrequency(const BridgeModel& model, double x) {
  const NaturalModes modes = SolveNaturalModes(model, 8, false);
  const auto left = model.deflection(x, 0.933), right = model.deflection(x, 8.393);
  for (int k = 0; k < modes.omega.size(); ++k) {
    const Vector phi = modes.shapes.col(k);
    const double l = left.evaluate(phi), r = right.evaluate(phi);
    if (std::abs(l + r) < 0.2 * std::abs(l - r)) return modes.frequencies_hz()(k);
  }
  return 0;
}

TEST(RotationalBearings, SupportTwistFreeAgainstHeld) {
  for (double skew : {0.0, 30.0}) {
    BridgeConfig held = Deck(20);
    held.skew = skew;
    BridgeConfig free = held;
    free.support_twist_free = true;
    const auto mh = BuildBridgeModel(held, {}), mf = BuildBridgeModel(free, {});
    const double bh = FirstBendingFrequency(*mh, 10.0), bf = FirstBendingFrequency(*mf, 10.0);
    const double th = FirstTorsionFrequency(*mh, 10.0), tf = FirstTorsionFrequency(*mf, 10.0);
    std::printf("skew %.0f: bending %.4f -> %.4f Hz (%+.2f%%), torsion %.4f -> %.4f Hz (%+.2f%%)\n", skew, bh, bf,
                100 * (bf / bh - 1), th, tf, 100 * (tf / th - 1));
    ASSERT_GT(bh * th * bf * tf, 0.0);
    EXPECT_LE(bf, bh * (1 + 1e-9));
    EXPECT_LE(tf, th * (1 + 1e-9));
    if (skew == 0.0) {
      EXPECT_GT(bf, 0.995 * bh);
    } else {
      EXPECT_GT(th - tf, 0.002 * th);  // the restraint matters for torsion on the skewed deck
      EXPECT_GT(1 - tf / th, 1 - bf / bh);
    }
  }
}

}  // namespace
}  // namespace brvean
