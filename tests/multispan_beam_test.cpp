// Beams on several spans and on elastic bearings, against closed
// forms and an independent exact-dynamic-stiffness solution written here:
// frequencies of two and three equal continuous spans, a point load's
// reactions and pier moment by the three-moment equation, simple spans, a
// beam on two springs (frequency equation and static deflection), equilibrium
// of the reactions, and a moving force on two continuous spans against modal
// superposition with the exact continuous-beam modes (deflection, total
// reaction, acceleration).
#include <gtest/gtest.h>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "brvean/bridge_model.h"
#include "brvean/interaction_solver.h"
#include "brvean/natural_modes.h"
#include "brvean/outputs.h"

namespace brvean {
namespace {

constexpr double kEI = 2.0e10, kMass = 8000.0;  // a 20 m class concrete girder (assumed values)

BridgeConfig Beam(std::vector<double> spans, Continuity continuity, int elements) {
  BridgeConfig b;
  b.type = BridgeType::kBeam;
  b.spans = spans;
  b.span = 0;
  for (double s : spans) b.span += s;
  b.continuity = continuity;
  b.flexural_rigidity = kEI;
  b.mass_per_length = kMass;
  b.mesh_longitudinal = elements;
  return b;
}

// Roots of f in (lo, hi) by scanning and bisection; `accept` filters out
// sign changes at poles.
std::vector<double> Roots(const std::function<double(double)>& f, double lo, double hi, int scan,
                          const std::function<bool(double)>& accept) {
  std::vector<double> roots;
  double a = lo, fa = f(lo);
  for (int i = 1; i <= scan; ++i) {
    const double b = lo + (hi - lo) * i / scan, fb = f(b);
    if (std::signbit(fa) != std::signbit(fb)) {
      double x0 = a, x1 = b, f0 = fa;
      for (int k = 0; k < 200; ++k) {
        const double m = 0.5 * (x0 + x1), fm = f(m);
        if (std::signbit(fm) == std::signbit(f0)) x0 = m, f0 = fm;
        else x1 = m;
      }
      const double r = 0.5 * (x0 + x1);
      if (accept(r)) roots.push_back(r);
    }
    a = b, fa = fb;
  }
  return roots;
}

// Exact frequencies (rad/s) of a uniform beam continuous over n equal spans L
// on rigid pinned supports, by the exact dynamic stiffness of a span with
// w = 0 at both ends (the rotations at the n + 1 supports are the unknowns):
//   k_aa = EI l (cosh lL sin lL - sinh lL cos lL) / (1 - cosh lL cos lL),
//   k_ab = EI l (sinh lL - sin lL) / (1 - cosh lL cos lL),
// which tend to 4EI/L and 2EI/L as l -> 0 (slope-deflection). A frequency is
// a root of det K(l); K has poles where 1 - cosh cos = 0 (clamped-clamped
// spans), whose sign changes are recognised by a large |det| and skipped.
std::vector<double> ContinuousBeamOmegas(int n, double L, int count) {
  auto det = [&](double l) {
    const double x = l * L, c = 1 - std::cosh(x) * std::cos(x);
    const double kaa = l * (std::cosh(x) * std::sin(x) - std::sinh(x) * std::cos(x)) / c;
    const double kab = l * (std::sinh(x) - std::sin(x)) / c;
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n + 1, n + 1);
    for (int s = 0; s < n; ++s) {
      k(s, s) += kaa, k(s + 1, s + 1) += kaa;
      k(s, s + 1) += kab, k(s + 1, s) += kab;
    }
    return k.determinant() * std::pow(L, n + 1);  // dimensionless
  };
  std::vector<double> lambdas =
      Roots(det, 0.5 / L, 12.0 / L, 20000, [&](double l) { return std::abs(det(l)) < 1e-6; });
  std::vector<double> omegas;
  for (double l : lambdas)
    if (static_cast<int>(omegas.size()) < count) omegas.push_back(l * l * std::sqrt(kEI / kMass));
  return omegas;
}

// Two and three equal continuous spans: the lowest modes against the exact
// ones, and fourth-order convergence of the Hermite elements (the error
// falls ~16x when the elements per span double). Cross-checks of the exact
// solution: the two-span second mode is the clamped-pinned span (lL =
// 3.92660231, tan lL = tanh lL); for n equal spans the support rotations
// theta_i = cos(i mu) solve the interior equations k_ab (theta_{i-1} +
// theta_{i+1}) + 2 k_aa theta_i = 0 with cos mu = -k_aa / k_ab, and the
// pinned ends ask n mu = j pi, so the first band is cos(j pi / n) =
// -k_aa / k_ab: for three spans lL = pi (j = 3), 3.5564 (j = 2), 4.2975 (j = 1).
TEST(MultiSpanBeam, ContinuousFrequenciesMatchExactSolution) {
  const double L = 20.0;
  const std::vector<double> two = ContinuousBeamOmegas(2, L, 4), three = ContinuousBeamOmegas(3, L, 4);
  ASSERT_EQ(two.size(), 4u);
  ASSERT_EQ(three.size(), 4u);
  EXPECT_NEAR(std::sqrt(two[1] / std::sqrt(kEI / kMass)) * L, 3.92660231, 1e-6);
  for (const int j : {2, 1}) {
    auto band = [&](double x) {
      return -(std::cosh(x) * std::sin(x) - std::sinh(x) * std::cos(x)) / (std::sinh(x) - std::sin(x)) -
             std::cos(j * M_PI / 3);
    };
    const std::vector<double> root = Roots(band, 3.15, 4.6, 4000, [](double) { return true; });
    ASSERT_EQ(root.size(), 1u) << j;
    EXPECT_NEAR(std::sqrt(three[3 - j] / std::sqrt(kEI / kMass)) * L, root[0], 1e-9) << j;
  }
  EXPECT_NEAR(std::sqrt(three[1] / std::sqrt(kEI / kMass)) * L, 3.5564, 1e-4);
  EXPECT_NEAR(std::sqrt(three[2] / std::sqrt(kEI / kMass)) * L, 4.2975, 1e-4);
  for (const auto& [spans, exact] : {std::pair{std::vector<double>{L, L}, two}, {{L, L, L}, three}}) {
    double previous = 0;
    for (const int per_span : {8, 16, 32}) {
      const auto model = BuildBridgeModel(Beam(spans, Continuity::kContinuous, per_span * int(spans.size())), {});
      const NaturalModes modes = SolveNaturalModes(*model, 6, false);
      double worst = 0;
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(modes.omega(k) / exact[k] - 1));
      std::printf("%zu spans, %2d elements a span: worst frequency error %.2e\n", spans.size(), per_span, worst);
      if (per_span == 32) {
        EXPECT_LT(worst, 2e-6);
      }
      if (previous > 0) {
        EXPECT_GT(previous / worst, 11.0);  // order 4: 16
        EXPECT_LT(previous / worst, 20.0);
      }
      previous = worst;
    }
  }
}

// Static response to a point load: K d = f solved directly, reactions and
// the moment read through the model's functionals.
struct Static {
  std::unique_ptr<BridgeModel> model;
  Vector d;
  LoadSite site;
  double p;
  double read(const ResponseFunctional& f) const { return f.row.dot(d) + f.load_term(site, p); }
};
Static SolveStatic(const BridgeConfig& b, double x, double p, const std::vector<double>& lines) {
  Static s{BuildBridgeModel(b, lines), {}, {}, p};
  s.site = s.model->vertical_load(x, 0);
  const Vector f = p * s.site.load.dense(s.model->dof_count());
  Eigen::SimplicialLDLT<SparseMatrix> solver(s.model->stiffness());
  s.d = solver.solve(f);
  return s;
}

// Two equal continuous spans L, load P at a from the left end (inside an
// element). Three-moment equation (M_A = M_C = 0): the pier moment is
// M_B = -P a (L^2 - a^2) / (4 L^2) (hogging; -3PL/32 at a = L/2), and from
// the free bodies R_A = P (L - a) / L + M_B / L, R_C = M_B / L (the far end
// holds the beam down), R_B = P - R_A - R_C. To 1e-8: Hermite elements are
// exact at the nodes for point loads.
TEST(MultiSpanBeam, PointLoadOnTwoContinuousSpansByThreeMomentEquation) {
  const double L = 20.0, p = 1.0e5;
  for (const double a : {7.3, 10.0, 16.1}) {
    const Static s = SolveStatic(Beam({L, L}, Continuity::kContinuous, 40), a, p, {L});
    const double mb = -p * a * (L * L - a * a) / (4 * L * L);
    const double ra = p * (L - a) / L + mb / L, rc = mb / L, rb = p - ra - rc;
    EXPECT_NEAR(s.read(s.model->section_moment(L)), mb, 1e-8 * std::abs(mb)) << a;
    EXPECT_NEAR(s.read(s.model->support_reaction(0, 0, 0)), ra, 1e-8 * p) << a;
    EXPECT_NEAR(s.read(s.model->support_reaction(1, 0, 0)), rb, 1e-8 * p) << a;
    EXPECT_NEAR(s.read(s.model->support_reaction(2, 0, 0)), rc, 1e-8 * p) << a;
  }
  // Equilibrium for loads anywhere, on three unequal spans, including
  // over a pier and in the elements next to the supports: sum R = P to 1e-9.
  const BridgeConfig three = Beam({15.0, 22.0, 18.0}, Continuity::kContinuous, 33);
  for (const double x : {0.0, 0.2, 7.0, 15.0, 15.3, 30.0, 37.0, 54.9, 55.0}) {
    const Static s = SolveStatic(three, x, p, {});
    double sum = 0;
    for (int k = 0; k < 4; ++k) sum += s.read(s.model->support_reaction(k, 0, 0));
    EXPECT_NEAR(sum, p, 1e-9 * p) << "load at " << x;
  }
}

// Simple spans: each span on its own bearings. A load on the first span:
// R_A = P b / L1 and R_B = P a / L1 (the first span alone), nothing reaches
// the second span's far end, no moment at the joint; the frequencies are
// those of each simply supported span (pi/L)^2 sqrt(EI/m), one per span.
TEST(MultiSpanBeam, SimpleSpansAreIndependentBeams) {
  const double l1 = 20.0, l2 = 25.0, p = 1.0e5, a = 7.3;
  const Static s = SolveStatic(Beam({l1, l2}, Continuity::kSimple, 45), a, p, {});
  EXPECT_NEAR(s.read(s.model->support_reaction(0, 0, 0)), p * (l1 - a) / l1, 1e-9 * p);
  EXPECT_NEAR(s.read(s.model->support_reaction(1, 0, 0)), p * a / l1, 1e-9 * p);
  EXPECT_NEAR(s.read(s.model->support_reaction(2, 0, 0)), 0.0, 1e-9 * p);
  EXPECT_EQ(s.read(s.model->section_moment(l1)), 0.0);
  const auto model = BuildBridgeModel(Beam({l1, l2}, Continuity::kSimple, 90), {});
  const NaturalModes modes = SolveNaturalModes(*model, 4, false);
  const double w1 = std::pow(M_PI / l2, 2) * std::sqrt(kEI / kMass), w2 = std::pow(M_PI / l1, 2) * std::sqrt(kEI / kMass);
  EXPECT_NEAR(modes.omega(0) / w1, 1.0, 1e-6);
  EXPECT_NEAR(modes.omega(1) / w2, 1.0, 1e-6);
}

// One span on two bearings of stiffness k. Static: P at midspan deflects
// P L^3 / 48 EI (bending) + P / 2k (each bearing carries P/2). Frequency of
// the symmetric first mode (xi from midspan, w = A cos l xi + B cosh l xi,
// M = 0 and EI w''' = k w at xi = L/2, the variational end condition):
//   EI l^3 (sin lh + cos lh tanh lh) = 2 k cos lh,  h = L/2,
// which gives lL = pi for k -> infinity and the free-free lL = 4.730 for k -> 0.
TEST(MultiSpanBeam, BeamOnTwoSpringsMatchesClosedForm) {
  const double L = 20.0, p = 1.0e5, k = 30 * kEI / (L * L * L);
  BridgeConfig b = Beam({L}, Continuity::kContinuous, 40);
  b.bearing_stiffness = {k};
  const Static s = SolveStatic(b, L / 2, p, {});
  const double w = p * L * L * L / (48 * kEI) + p / (2 * k);
  EXPECT_NEAR(s.read(s.model->deflection(L / 2, 0)), w, 1e-9 * w);
  EXPECT_NEAR(s.read(s.model->support_reaction(0, 0, 0)), p / 2, 1e-9 * p);
  EXPECT_NEAR(s.read(s.model->support_reaction(1, 0, 0)), p / 2, 1e-9 * p);
  const double h = L / 2;
  auto f = [&](double l) {
    return kEI * l * l * l * (std::sin(l * h) + std::cos(l * h) * std::tanh(l * h)) - 2 * k * std::cos(l * h);
  };
  const std::vector<double> roots = Roots(f, 0.1 / L, M_PI / L, 2000, [](double) { return true; });
  ASSERT_EQ(roots.size(), 1u);
  const double exact = roots[0] * roots[0] * std::sqrt(kEI / kMass);
  EXPECT_LT(roots[0] * L, 0.95 * M_PI);  // the bearings matter here
  const NaturalModes modes = SolveNaturalModes(*BuildBridgeModel(b, {}), 3, false);
  std::printf("beam on springs: lL = %.6f, FE / exact - 1 = %.2e\n", roots[0] * L, modes.omega(0) / exact - 1);
  EXPECT_NEAR(modes.omega(0) / exact, 1.0, 1e-6);
}

// The exact modes of two equal continuous spans (0 <= x <= 2L, pier at L):
// antisymmetric, each span a simply supported mode, sin(n pi x / L) on the
// first and its negative mirror on the second (slopes match at the pier,
// moment 0 there); symmetric, each span clamped-pinned by symmetry,
// sin(l x) - (sin lL / sinh lL) sinh(l x) on the first and its mirror, with
// tan lL = tanh lL.
struct TwoSpanMode {
  double lambda = 0;
  bool symmetric = false;
  double L = 0;
  double shape(double x) const {
    const double xi = x <= L ? x : 2 * L - x, sign = x <= L || symmetric ? 1.0 : -1.0;
    const double v = symmetric ? std::sin(lambda * xi) - std::sin(lambda * L) / std::sinh(lambda * L) * std::sinh(lambda * xi)
                               : std::sin(lambda * xi);
    return sign * v;
  }
  double omega() const { return lambda * lambda * std::sqrt(kEI / kMass); }
};

std::vector<TwoSpanMode> TwoSpanModes(double L, int per_family) {
  std::vector<TwoSpanMode> modes;
  for (int n = 1; n <= per_family; ++n) modes.push_back({n * M_PI / L, false, L});
  auto cp = [&](double x) { return std::tan(x) - std::tanh(x); };
  for (int n = 1; n <= per_family; ++n) {  // one root in (n pi, n pi + pi/2)
    double lo = n * M_PI + 1e-9, hi = n * M_PI + M_PI / 2 - 1e-9;
    for (int k = 0; k < 200; ++k) {
      const double m = 0.5 * (lo + hi);
      (cp(lo) < 0) == (cp(m) < 0) ? lo = m : hi = m;
    }
    modes.push_back({0.5 * (lo + hi) / L, true, L});
  }
  return modes;
}

// A moving force P at speed v over two continuous equal spans with 2% Rayleigh
// damping at modes 1 and 2 (C = alpha M + beta K, so 2 zeta_n w_n = alpha +
// beta w_n^2 in every exact mode), against modal superposition with the
// exact modes above (each oscillator q'' + (alpha + beta w^2) q' + w^2 q =
// P phi(vt) / M_n integrated by RK4 at 4 us; M_n and the integral of phi by
// Simpson's rule on 4000 intervals; 20 modes of each family):
//  - the first span's midspan deflection, sum phi_n(L/2) q_n, within 0.5% of its peak;
//  - the sum of the three dynamic support reactions, which by equilibrium is
//    P - integral of m (w'' + alpha w') (the beta K part of the damping sums
//    to zero over a rigid translation) = P - sum m (integral phi_n)
//    (q_n'' + alpha q_n'), within 1% of P;
//  - the midspan acceleration against the second difference of the
//    deflection history of the same run (within 1% of its peak), and the
//    modal method (40 modes) against the full one (within 1%).
TEST(MultiSpanBeam, MovingForceOnTwoContinuousSpansMatchesExactModes) {
  const double L = 20.0, p = 1.0e5, v = 25.0;
  Config c;
  c.bridge = Beam({L, L}, Continuity::kContinuous, 80);
  c.bridge.damping.ratio = 0.02;
  VehicleConfig veh;
  veh.model = "moving_force";
  veh.speed = v;
  veh.parameters = MovingForceParameters{{0.0}, {p}};
  c.vehicles = {veh};
  c.road.approach = 0.0;
  c.analysis.time_step = 2e-4;
  c.analysis.method = SolverMethod::kFull;
  c.analysis.free_vibration = 0.0;
  c.outputs.deflections = {{"mid", L / 2, 0.0}};
  c.outputs.accelerations = {{"mid", L / 2, 0.0}};
  c.outputs.reactions = {{"r0", 0}, {"r1", 1}, {"r2", 2}};
  const SimulationResult full = Simulate(c);
  ASSERT_EQ(full.output_columns.size(), 5u);
  EXPECT_EQ(full.output_columns[1], "acceleration:mid");
  EXPECT_EQ(full.output_columns[4], "reaction:r2");

  const std::vector<TwoSpanMode> modes = TwoSpanModes(L, 20);
  const int nm = static_cast<int>(modes.size()), intervals = 4000;
  std::vector<double> mass(nm), integral(nm);
  for (int n = 0; n < nm; ++n) {
    double m2 = 0, m1 = 0;
    for (int i = 0; i <= intervals; ++i) {
      const double x = 2 * L * i / intervals, w = (i == 0 || i == intervals) ? 1 : (i % 2 ? 4 : 2);
      const double phi = modes[n].shape(x);
      m2 += w * phi * phi, m1 += w * phi;
    }
    mass[n] = kMass * m2 * (2 * L / intervals) / 3;
    integral[n] = kMass * m1 * (2 * L / intervals) / 3;
  }
  std::vector<double> q(nm, 0.0), qd(nm, 0.0);
  const double o1 = modes[0].omega(), o2 = modes[nm / 2].omega();  // lL = pi and 3.9266: modes 1 and 2
  const double alpha = 2 * 0.02 * o1 * o2 / (o1 + o2), beta = 2 * 0.02 / (o1 + o2);
  const double h = 4e-6, t_end = 2 * L / v;
  double err_w = 0, peak_w = 0, err_r = 0;
  size_t k = 0;
  for (int step = 0; k < full.time.size(); ++step) {
    const double t = step * h;
    if (std::abs(t - full.time[k]) < 0.5 * h) {
      double w = 0, inertia = 0;
      for (int n = 0; n < nm; ++n) {
        const double wn2 = std::pow(modes[n].omega(), 2);
        const double qdd = (t <= t_end ? p * modes[n].shape(v * t) / mass[n] : 0.0) - wn2 * q[n] - (alpha + beta * wn2) * qd[n];
        w += modes[n].shape(L / 2) * q[n];
        inertia += integral[n] * (qdd + alpha * qd[n]);
      }
      const double reactions = full.outputs(k, 2) + full.outputs(k, 3) + full.outputs(k, 4);
      const double load = t < t_end ? p : 0.0;
      if (t > 0.01 && t < t_end - 0.01) {  // off the instants the load enters and leaves
        err_w = std::max(err_w, std::abs(full.outputs(k, 0) - w));
        err_r = std::max(err_r, std::abs(reactions - (load - inertia)));
      }
      peak_w = std::max(peak_w, std::abs(w));
      ++k;
    }
    for (int n = 0; n < nm; ++n) {  // RK4
      const double w2 = std::pow(modes[n].omega(), 2);
      const double c2 = alpha + beta * w2;
      auto f = [&](double tt, double y, double yd) {
        return (tt <= t_end ? p * modes[n].shape(v * tt) / mass[n] : 0.0) - w2 * y - c2 * yd;
      };
      const double k1q = qd[n], k1v = f(t, q[n], k1q);
      const double k2q = qd[n] + 0.5 * h * k1v, k2v = f(t + 0.5 * h, q[n] + 0.5 * h * k1q, k2q);
      const double k3q = qd[n] + 0.5 * h * k2v, k3v = f(t + 0.5 * h, q[n] + 0.5 * h * k2q, k3q);
      const double k4q = qd[n] + h * k3v, k4v = f(t + h, q[n] + h * k3q, k4q);
      q[n] += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd[n] += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  std::printf("two continuous spans, moving force: deflection error %.3f%% of peak, reaction-sum error %.3f%% of P\n",
              100 * err_w / peak_w, 100 * err_r / p);
  EXPECT_LT(err_w, 0.005 * peak_w);
  EXPECT_LT(err_r, 0.01 * p);

  // The acceleration output against the deflection history's second difference.
  const double dt = c.analysis.time_step;
  double peak_a = 0, err_a = 0;
  for (Eigen::Index i = 1; i + 1 < full.outputs.rows(); ++i) {
    const double fd = (full.outputs(i + 1, 0) - 2 * full.outputs(i, 0) + full.outputs(i - 1, 0)) / (dt * dt);
    // Newmark (beta 1/4): the second difference is the mean (a_{i-1} + 2 a_i + a_{i+1}) / 4.
    const double mean = (full.outputs(i - 1, 1) + 2 * full.outputs(i, 1) + full.outputs(i + 1, 1)) / 4;
    peak_a = std::max(peak_a, std::abs(full.outputs(i, 1)));
    err_a = std::max(err_a, std::abs(fd - mean));
  }
  EXPECT_GT(peak_a, 0.0);
  EXPECT_LT(err_a, 0.01 * peak_a);
  Config modal = c;
  modal.analysis.method = SolverMethod::kModal;
  modal.analysis.modes = 40;
  const SimulationResult m = Simulate(modal);
  double err_modal = 0, err_reaction = 0;
  for (Eigen::Index i = 0; i < m.outputs.rows(); ++i) {
    err_modal = std::max(err_modal, std::abs(m.outputs(i, 1) - full.outputs(i, 1)));
    for (int r = 2; r < 5; ++r) err_reaction = std::max(err_reaction, std::abs(m.outputs(i, r) - full.outputs(i, r)));
  }
  std::printf("midspan acceleration: peak %.3f m/s^2, FD error %.3f%%, modal vs full %.3f%% of peak; reactions "
              "modal vs full %.3f%% of P\n",
              peak_a, 100 * err_a / peak_a, 100 * err_modal / peak_a, 100 * err_reaction / p);
  EXPECT_LT(err_modal, 0.01 * peak_a);
  EXPECT_LT(err_reaction, 0.01 * p);
}

// Segments: EI x factor over [from, to]. Independent solution by the
// unit-load method on the statically determinate simply supported beam of
// length l, delta(x; a) = integral of M_a(s) m_x(s) / EI(s) ds (the moments of
// a unit load at a and at x: piecewise linear, so the integrand is piecewise
// quadratic and Simpson's rule between the breakpoints is exact).
double UnitLoadDeflection(double l, double a, double x, const std::vector<BridgeConfig::Segment>& segs) {
  auto moment = [l](double at, double s) { return s <= at ? s * (l - at) / l : at * (l - s) / l; };
  auto ei = [&](double s) {
    double e = kEI;
    for (const auto& g : segs)
      if (s > g.from && s < g.to) e *= g.stiffness_factor;
    return e;
  };
  std::vector<double> breaks = {0.0, l, a, x};
  for (const auto& g : segs) breaks.push_back(g.from), breaks.push_back(g.to);
  std::sort(breaks.begin(), breaks.end());
  double sum = 0;
  for (size_t k = 1; k < breaks.size(); ++k) {
    const double s0 = breaks[k - 1], s1 = breaks[k], sm = 0.5 * (s0 + s1);
    if (s1 - s0 < 1e-12) continue;
    auto f = [&](double s) { return moment(a, s) * moment(x, s) / ei(sm); };
    sum += (s1 - s0) / 6 * (f(s0) + 4 * f(sm) + f(s1));
  }
  return sum;
}

// A simply supported beam with a softened segment [6, 10] (factor 0.5):
// midspan deflection under P at 7 m by the unit-load method, to 1e-9; the
// gauge strain inside the segment is M c / (0.5 EI) with the static moment
// M = P a (l - x) / l. Two continuous spans with a segment over the pier
// (the redundant pier reaction by compatibility, R_B = delta(B; a) / delta(B; B)
// on the 2L simply supported beam): the FE pier reaction to 1e-9.
TEST(MultiSpanBeam, SegmentsChangeTheStiffnessWhereTheyAre) {
  const double l = 20.0, p = 1.0e5, a = 7.0;
  const std::vector<BridgeConfig::Segment> segs = {{6.0, 10.0, 0.5}};
  BridgeConfig b = Beam({l}, Continuity::kContinuous, 40);
  b.segments = segs;
  b.bottom_fibre = 0.8;
  const Static s = SolveStatic(b, a, p, {8.0});
  const double w = p * UnitLoadDeflection(l, a, l / 2, segs);
  EXPECT_NEAR(s.read(s.model->deflection(l / 2, 0)), w, 1e-9 * w);
  EXPECT_GT(w, p * UnitLoadDeflection(l, a, l / 2, {}) * 1.05);  // the segment matters
  const double strain = p * a * (l - 8.0) / l * 0.8 / (0.5 * kEI);
  EXPECT_NEAR(s.read(s.model->gauge_strain(8.0, {})), strain, 1e-9 * strain);

  const std::vector<BridgeConfig::Segment> pier = {{17.0, 23.0, 0.6}};
  BridgeConfig two = Beam({l, l}, Continuity::kContinuous, 40);
  two.segments = pier;
  const Static t = SolveStatic(two, a, p, {});
  const double rb = p * UnitLoadDeflection(2 * l, a, l, pier) / UnitLoadDeflection(2 * l, l, l, pier);
  EXPECT_NEAR(t.read(t.model->support_reaction(1, 0, 0)), rb, 1e-9 * p);
  const double rb_uniform = p * UnitLoadDeflection(2 * l, a, l, {}) / UnitLoadDeflection(2 * l, l, l, {});
  EXPECT_GT(std::abs(rb - rb_uniform), 1e-3 * p);  // and here too
}

// mass_factor: over the whole span m x 1.5 scales every frequency by
// 1 / sqrt(1.5) exactly (K unchanged, M x 1.5) and leaves the statics. Over
// [8, 12] with m x (1 + e), e = 0.01, first-order perturbation of the first
// mode phi = sin(pi x / L): d(omega^2) / omega^2 = -e int_a^b phi^2 / int_0^L phi^2,
// int_a^b sin^2 = (b - a) / 2 - L / (4 pi) (sin(2 pi b / L) - sin(2 pi a / L));
// the second-order rest is O(e) of the shift: within 3% of it.
TEST(MultiSpanBeam, SegmentsMassFactorChangesTheMassWhereItIs) {
  const double l = 20.0;
  BridgeConfig b = Beam({l}, Continuity::kContinuous, 40);
  const NaturalModes base = SolveNaturalModes(*BuildBridgeModel(b, {}), 3, false);
  b.segments = {{0.0, l, 1.0, 1.5}};
  const NaturalModes heavy = SolveNaturalModes(*BuildBridgeModel(b, {}), 3, false);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(heavy.omega(k), base.omega(k) / std::sqrt(1.5), 1e-9 * base.omega(k));
  const Static s = SolveStatic(b, 7.0, 1e5, {});
  BridgeConfig plain = Beam({l}, Continuity::kContinuous, 40);
  const Static t = SolveStatic(plain, 7.0, 1e5, {});
  EXPECT_NEAR(s.read(s.model->deflection(10.0, 0)), t.read(t.model->deflection(10.0, 0)), 1e-12);

  const double a = 8.0, c = 12.0, e = 0.01;
  b.segments = {{a, c, 1.0, 1.0 + e}};
  const NaturalModes part = SolveNaturalModes(*BuildBridgeModel(b, {}), 1, false);
  const double share = ((c - a) / 2 - l / (4 * M_PI) * (std::sin(2 * M_PI * c / l) - std::sin(2 * M_PI * a / l))) / (l / 2);
  const double expected = -e * share, got = std::pow(part.omega(0) / base.omega(0), 2) - 1;
  EXPECT_NEAR(got, expected, 0.03 * std::abs(expected));
  EXPECT_GT(share, 0.35);  // the middle fifth carries over a third of the mode's mass
}

}  // namespace
}  // namespace brvean
