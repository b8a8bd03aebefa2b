// Skewed decks and diaphragms, against results computed without
// the finite-element path:
// - frequencies of simply supported parallelogram plates against a
//   Rayleigh-Ritz solution written here (Kirchhoff plate, Legendre
//   polynomials times the bubble xi(1-xi)eta(1-eta): w = 0 on all edges, the
//   moment condition natural), the accuracy of the deck's shell mesh
//   measured per skew angle (the table the issue asks for);
// - Morley's rhombic plate (1963; acute angle 30 degrees, simply supported,
//   uniform load): centre deflection 0.408e-3 q a^4 / D for nu = 0.3, the
//   standard published check of skewed plate elements;
// - the reaction distribution of a skewed deck on bearings (the obtuse
//   corner's bearing takes more as the skew grows), equilibrium, and the
//   section moment by the free-body cut;
// - a diaphragm as a simply supported transverse beam between two stiff
//   girders, square and skewed (P l^3 / 48 EI + P l / 4 kGA).
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

#include "brvean/natural_modes.h"
#include "brvean/slab_girder_model.h"
#include "brvean/sparse_solver.h"

namespace brvean {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n).
void Gauss(int n, std::vector<double>* x, std::vector<double>* w) {
  x->resize(n), w->resize(n);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    (*x)[i] = 0.5 * (t + 1);
    (*w)[i] = 1.0 / ((1 - t * t) * dp * dp);  // 2 / ((1 - t^2) P'^2), halved for [0, 1]
  }
}

// f_i(s) = s (1 - s) P_i(2 s - 1) and its first two derivatives.
void Bubble(int p, double s, std::vector<double>* f, std::vector<double>* f1, std::vector<double>* f2) {
  const double t = 2 * s - 1;
  std::vector<double> P(p + 1), dP(p + 1), ddP(p + 1);
  P[0] = 1, dP[0] = 0;
  if (p >= 1) P[1] = t;
  for (int n = 1; n < p; ++n) P[n + 1] = ((2 * n + 1) * t * P[n] - n * P[n - 1]) / (n + 1);
  for (int n = 1; n <= p; ++n) dP[n] = n * (P[n - 1] - t * P[n]) / (1 - t * t);
  for (int n = 0; n <= p; ++n) ddP[n] = (2 * t * dP[n] - n * (n + 1) * P[n]) / (1 - t * t);
  const double b = s - s * s, b1 = 1 - 2 * s, b2 = -2;
  f->resize(p + 1), f1->resize(p + 1), f2->resize(p + 1);
  for (int n = 0; n <= p; ++n) {  // d/ds = 2 d/dt
    (*f)[n] = b * P[n];
    (*f1)[n] = b1 * P[n] + 2 * b * dP[n];
    (*f2)[n] = b2 * P[n] + 4 * b1 * dP[n] + 4 * b * ddP[n];
  }
}

// The simply supported (Kirchhoff) plate on a convex polygon: with straight
// edges w = 0 makes w_ss = 0, so M_n = 0 is w_nn = 0 and the boundary
// conditions are w = 0, Laplacian(w) = 0. Then Laplacian^2 w = lambda w
// splits into two Dirichlet problems: the plate's eigenfunctions are the
// membrane's, and omega sqrt(rho h / D) = mu, mu a Dirichlet Laplacian
// eigenvalue (Navier's argument; it holds for convex polygons). The
// membrane's corner singularity is mild (r^(pi/alpha) in w, not in its
// second derivatives), so a Rayleigh-Ritz solution converges fast.
//
// Membrane Ritz on the parallelogram x = a xi + W (eta - 1/2) tan(skew),
// y = W eta, basis f_m(xi) f_n(eta), f_m(s) = s (1 - s) P_m(2 s - 1):
// w_x = w_xi / a, w_y = -tan w_xi / a + w_eta / W. With the gradient over
// (X = f' f, E = f f'), every term of K = int grad . grad is a Kronecker
// product of one-dimensional Gauss integrals.
struct MembraneRitz {
  Eigen::MatrixXd K, M;  // over the (p+1)^2 basis functions; the area a W left out of both
  Eigen::VectorXd load;  // int phi (unit load), also without a W
  int n1;
};

MembraneRitz Membrane(double a, double w, double skew, int p) {
  const double tn = std::tan(skew);
  std::vector<double> gx, gw;
  Gauss(p + 8, &gx, &gw);
  const int n1 = p + 1;
  Eigen::MatrixXd I[2][2];  // I[d1][d2](m, k) = int f_m^(d1) f_k^(d2) ds on [0, 1]
  for (auto& row : I)
    for (auto& m : row) m = Eigen::MatrixXd::Zero(n1, n1);
  Eigen::VectorXd f0 = Eigen::VectorXd::Zero(n1);
  for (size_t q = 0; q < gx.size(); ++q) {
    std::vector<double> d[3];
    Bubble(p, gx[q], &d[0], &d[1], &d[2]);
    for (int d1 = 0; d1 < 2; ++d1)
      for (int d2 = 0; d2 < 2; ++d2)
        for (int m = 0; m < n1; ++m)
          for (int k = 0; k < n1; ++k) I[d1][d2](m, k) += gw[q] * d[d1][m] * d[d2][k];
    for (int m = 0; m < n1; ++m) f0(m) += gw[q] * d[0][m];
  }
  const Eigen::Vector2d cx(1 / a, 0), cy(-tn / a, 1 / w);
  const Eigen::Matrix2d c = cx * cx.transpose() + cy * cy.transpose();
  const int dxi[2] = {1, 0}, deta[2] = {0, 1};
  auto kron = [&](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    Eigen::MatrixXd k(n1 * n1, n1 * n1);
    for (int i = 0; i < n1; ++i)
      for (int j = 0; j < n1; ++j) k.block(i * n1, j * n1, n1, n1) = x(i, j) * y;
    return k;
  };
  MembraneRitz r;
  r.n1 = n1;
  r.K = Eigen::MatrixXd::Zero(n1 * n1, n1 * n1);
  for (int P = 0; P < 2; ++P)
    for (int Q = 0; Q < 2; ++Q)
      if (c(P, Q) != 0) r.K += c(P, Q) * kron(I[dxi[P]][dxi[Q]], I[deta[P]][deta[Q]]);
  r.M = kron(I[0][0], I[0][0]);
  r.load.resize(n1 * n1);
  for (int m = 0; m < n1; ++m)
    for (int n = 0; n < n1; ++n) r.load(m * n1 + n) = f0(m) * f0(n);
  return r;
}

// omega a^2 sqrt(rho h / D) = mu a^2 of the first `count` modes.
std::vector<double> RitzParallelogram(double a, double w, double skew, int p, int count) {
  const MembraneRitz r = Membrane(a, w, skew, p);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(r.K, r.M);
  std::vector<double> out;
  for (int k = 0; k < count; ++k) out.push_back(eig.eigenvalues()(k) * a * a);
  return out;
}

// Centre deflection of the plate under uniform q, in units of q a^4 / D:
// -Laplacian(v) = q / D, -Laplacian(w) = v, both Dirichlet (Galerkin twice:
// K v = F, K w = M v), w at the centre (xi = eta = 1/2).
double RitzCentreDeflection(double a, double w, double skew, int p) {
  const MembraneRitz r = Membrane(a, w, skew, p);
  const Eigen::LDLT<Eigen::MatrixXd> k(r.K);
  const Eigen::VectorXd v = k.solve(r.load);
  const Eigen::VectorXd d = k.solve(r.M * v);
  std::vector<double> f, f1, f2;
  Bubble(p, 0.5, &f, &f1, &f2);
  double centre = 0;
  for (int m = 0; m < r.n1; ++m)
    for (int n = 0; n < r.n1; ++n) centre += d(m * r.n1 + n) * f[m] * f[n];
  return centre / std::pow(a, 4);
}

ShellSection Plate(double t, double nu) {
  ShellSection s;
  s.thickness = t;
  s.youngs_modulus = 3.0e10;
  s.poisson_ratio = nu;
  s.density = 2500;
  return s;
}

// A parallelogram plate as the deck model: span a along the centre line,
// width w, support lines at `skew` to y, the long edges y = 0, w supported
// too, n x m elements.
std::unique_ptr<SlabGirderModel> SkewPlate(double a, double w, double skew, double t, double nu, int n, int m,
                                           bool hard) {
  SlabGirderSpec spec;
  spec.span = a;
  spec.width = w;
  spec.deck = Plate(t, nu);
  spec.skew = skew;
  spec.x_lines = MeshLines(0, a, n, {});
  spec.y_lines = MeshLines(0, w, m, {});
  spec.support_long_edges = true;
  spec.hard_supports = hard;
  return std::make_unique<SlabGirderModel>(spec);
}

double PlateD(double t, double nu) { return 3.0e10 * t * t * t / (12 * (1 - nu * nu)); }

// The oracle itself: a rectangle has w_mn = pi^2 [(m/a)^2 + (n/b)^2] sqrt(D / rho h)
// (Leissa), and its result must not move as the polynomial degree grows.
TEST(SkewPlateRitz, ReproducesTheRectangleAndConverges) {
  const double a = 10, w = 6;
  const auto r = RitzParallelogram(a, w, 0.0, 10, 2);
  const double exact1 = kPi * kPi * (1 + std::pow(a / w, 2));
  const double exact2 = kPi * kPi * (4 + std::pow(a / w, 2));
  EXPECT_NEAR(r[0], exact1, 1e-8 * exact1);
  EXPECT_NEAR(r[1], exact2, 1e-6 * exact2);
  // Navier's series for the square's centre, (16 / pi^6) sum over odd m, n of
  // (-1)^((m+n)/2 - 1) / (m n (m^2 + n^2)^2) q a^4 / D = 0.00406 (Timoshenko &
  // Woinowsky-Krieger, Table 8).
  double navier = 0;
  for (int m = 1; m < 2000; m += 2)
    for (int n = 1; n < 2000; n += 2)
      navier += ((m + n) / 2 % 2 == 1 ? 1.0 : -1.0) / (m * n * std::pow(m * m + n * n, 2.0));
  navier *= 16 / std::pow(kPi, 6);
  EXPECT_NEAR(navier, 0.00406, 5e-6);
  EXPECT_NEAR(RitzCentreDeflection(a, a, 0.0, 16), navier, 1e-6 * navier);
  for (int p : {12, 16, 20, 24}) {
    const auto r45 = RitzParallelogram(a, w, 45 * kPi / 180, p, 2);
    std::printf("Ritz, 45 deg parallelogram: p = %d %.7f %.7f\n", p, r45[0], r45[1]);
  }
  const auto r20 = RitzParallelogram(a, w, 45 * kPi / 180, 20, 2), r24 = RitzParallelogram(a, w, 45 * kPi / 180, 24, 2);
  EXPECT_NEAR(r20[0], r24[0], 1e-5 * r24[0]);
  EXPECT_NEAR(r20[1], r24[1], 1e-5 * r24[1]);
}

// The accuracy table: the first two frequencies of a 20 x 10 m, 0.1 m thick
// parallelogram plate (support lines at 0-45 degrees, all edges simply
// supported, the Kirchhoff condition: w = 0 only) on a 20 x 10 and a 40 x 20
// mesh against the Ritz solution (converged to 1e-6). A thin Mindlin plate
// is within ~0.1% of Kirchhoff (h/W = 0.01). Measured: the error grows with
// skew (the obtuse corners' singular moments, the elements' distortion),
// +1.0% at 0, +1.5-2.0% at 30, +3.1-3.8% at 45 degrees on the coarse mesh;
// +0.2%, +0.3-0.4%, +1.0% on the fine one.
TEST(SkewPlate, FrequenciesAgainstRitzPerSkewAngle) {
  const double a = 20, w = 10, t = 0.1, nu = 0.3;
  const double scale = std::sqrt(2500 * t / PlateD(t, nu));  // omega a^2 sqrt(rho h / D) per omega a^2
  std::printf("skew  mode  Ritz      mesh 20x10 (err %%)   mesh 40x20 (err %%)\n");
  for (double deg : {0.0, 15.0, 30.0, 45.0}) {
    const double skew = deg * kPi / 180;
    const auto ritz = RitzParallelogram(a, w, skew, 20, 2);
    double err[2][2];
    for (int refine = 0; refine < 2; ++refine) {
      const auto model = SkewPlate(a, w, skew, t, nu, 20 << refine, 10 << refine, false);
      const NaturalModes modes = SolveNaturalModes(*model, 2, false);
      for (int k = 0; k < 2; ++k) err[refine][k] = modes.omega(k) * a * a * scale / ritz[k] - 1;
    }
    for (int k = 0; k < 2; ++k) {
      std::printf("%4.0f  %d     %8.4f  %+.3f              %+.3f\n", deg, k + 1, ritz[k], 100 * err[0][k],
                  100 * err[1][k]);
      EXPECT_LT(std::abs(err[0][k]), 0.045) << deg << " deg, mode " << k + 1;
      EXPECT_LT(std::abs(err[1][k]), 0.012) << deg << " deg, mode " << k + 1;
      EXPECT_LT(std::abs(err[1][k]), std::abs(err[0][k]) + 1e-4) << "refinement must not lose accuracy";
    }
  }
}

// Morley's rhombus: side a = 10 m, acute angle 30 degrees (support lines at
// 60 degrees to y: width a cos 60 = a / 2 along y, span a), uniform q,
// simply supported (w = 0), nu = 0.3: w_centre = 0.408e-3 q a^4 / D (Morley
// 1963, the NAFEMS LE6 geometry), which the Ritz solution reproduces
// (0.4078e-3). A hard support (theta_n = 0 as well) over-constrains the
// corners: it must give less. Measured: the shells converge from below,
// -10.7%, -4.5%, -0.8% on 16, 32, 64 elements a side (the 150-degree
// corners' singular moments make this the hardest skew case there is).
TEST(SkewPlate, MorleyRhombusCentreDeflection) {
  const double a = 10, t = 0.05, nu = 0.3, q = 1000;
  const double skew = 60 * kPi / 180, w = a * std::cos(skew);
  const double published = 0.408e-3;
  const double ritz = RitzCentreDeflection(a, w, skew, 24), ritz_coarse = RitzCentreDeflection(a, w, skew, 18);
  std::printf("Morley rhombus, Ritz: p = 18 %.6g, p = 24 %.6g q a^4 / D (published %.4g)\n", ritz_coarse, ritz, published);
  EXPECT_NEAR(ritz, published, 0.0015 * published);  // the published value has three digits
  const double scale = q * std::pow(a, 4) / PlateD(t, nu);
  double previous = 0;
  for (int n : {16, 32, 64}) {
    double centre[2];
    for (int hard = 0; hard < 2; ++hard) {
      const auto model = SkewPlate(a, w, skew, t, nu, n, n, hard == 1);
      SparseSpdSolver solver;
      ASSERT_TRUE(solver.factor(model->stiffness()));
      const Vector d = solver.solve(model->uniform_load(q));
      centre[hard] = model->deflection(a / 2, w / 2).evaluate(d) / scale;
    }
    std::printf("Morley rhombus, %dx%d shells: soft %.5g (%+.2f%%), hard %.5g\n", n, n, centre[0],
                100 * (centre[0] / ritz - 1), centre[1]);
    EXPECT_LT(centre[1], 0.97 * centre[0]);  // hard supports over-constrain the corners
    EXPECT_GT(centre[0], previous);          // converges from below (a displacement method)
    previous = centre[0];
    if (n == 64) {
      EXPECT_NEAR(centre[0], ritz, 0.03 * ritz);
    }
  }
}

// A 5-girder deck (the Ma Tau Wai sections, 20 m, assumed for the test) on
// stiff bearings, one per girder and support line, under a uniform load.
SlabGirderSpec BearingDeck(double skew_deg, int n) {
  SlabGirderSpec spec;
  spec.span = 20;
  spec.width = 9.326;
  spec.deck.thickness = 0.2;
  spec.deck.youngs_modulus = 3.4e10;
  spec.deck.poisson_ratio = 0.2;
  spec.deck.density = 2400;
  spec.girder_y = {0.933, 2.799, 4.663, 6.527, 8.393};
  for (size_t g = 0; g < spec.girder_y.size(); ++g) {
    GirderSection s;
    s.eccentricity = 0.85, s.area = 0.55, s.inertia = 0.10, s.inertia_lateral = 0.02;
    s.youngs_modulus = 3.4e10, s.shear_modulus = 3.4e10 / 2.4, s.torsional_rigidity = 0.1 * 3.4e10 * 0.10;
    s.density = 2500, s.bottom_fibre = 0.65;
    spec.girders.push_back(s);
  }
  spec.skew = skew_deg * kPi / 180;
  spec.x_lines = MeshLines(0, 20, n, {});
  spec.y_lines = MeshLines(0, 9.326, 10, spec.girder_y);
  spec.bearing_stiffness.assign(2, std::vector<double>(5, 5.0e10));
  SlabGirderSpec::Diaphragm end;
  end.section.eccentricity = 0.6, end.section.area = 0.4, end.section.inertia = 0.05, end.section.inertia_lateral = 0.05;
  end.section.youngs_modulus = 3.4e10, end.section.shear_modulus = 3.4e10 / 2.4;
  end.section.torsional_rigidity = 0.1 * 3.4e10 * 0.05, end.section.density = 2500;
  for (double x : {0.0, 20.0}) {
    end.x = x;
    spec.diaphragms.push_back(end);
  }
  return spec;
}

// Bearing force = k times its compression (the deflection at the bearing).
double BearingForce(const SlabGirderModel& m, const Vector& d, int line, int g) {
  const SlabGirderSpec& s = m.spec();
  const double x = s.supports.empty() ? (line == 0 ? 0 : s.span) : s.supports[line];
  const double y = s.girder_y[g];
  return s.bearing_stiffness[line][g] * m.deflection(x + (y - s.width / 2) * std::tan(s.skew), y).evaluate(d);
}

// Skew moves load toward the obtuse corners (y = width at x = 0 for a
// positive skew: the angle there is 90 + skew). Under a uniform load the
// obtuse-corner bearing's share of its line must grow with the skew, and the
// acute one's fall; equilibrium holds to round-off at every skew.
TEST(SkewDeck, ObtuseCornerReactionRisesWithSkew) {
  double previous_obtuse = 0, previous_acute = 1;
  std::printf("skew  acute share  obtuse share (line 0, 5 bearings)\n");
  for (double deg : {0.0, 15.0, 30.0, 45.0}) {
    const SlabGirderModel model(BearingDeck(deg, 20));
    SparseSpdSolver solver;
    ASSERT_TRUE(solver.factor(model.stiffness()));
    const double q = 1e4;
    const Vector d = solver.solve(model.uniform_load(q));
    double line0 = 0, total = 0;
    for (int line = 0; line < 2; ++line)
      for (int g = 0; g < 5; ++g) {
        const double r = BearingForce(model, d, line, g);
        total += r;
        if (line == 0) line0 += r;
      }
    const double applied = q * 20 * 9.326;  // the parallelogram's area is span x width at any skew
    EXPECT_NEAR(total, applied, 1e-9 * applied) << deg;
    EXPECT_NEAR(model.support_reaction(0, 0, 0).evaluate(d), line0, 1e-9 * applied);
    const double acute = BearingForce(model, d, 0, 0) / line0, obtuse = BearingForce(model, d, 0, 4) / line0;
    std::printf("%4.0f  %.4f       %.4f\n", deg, acute, obtuse);
    if (deg > 0) {
      EXPECT_GT(obtuse, previous_obtuse + 0.005) << deg;
      EXPECT_LT(acute, previous_acute - 0.005) << deg;
    } else {
      EXPECT_NEAR(obtuse, acute, 1e-9);  // the square deck is symmetric
    }
    previous_obtuse = obtuse, previous_acute = acute;
  }
}

// Equilibrium of the free body left of a section (the skewed line through
// (x, width/2)): the sagging moment about the y axis through that point is
// sum over the bearings of line 0 of R_g (x - x_g) minus the point loads
// left of the cut times (x - x_p). Loads kept off the cut's elements (a load
// at a cut node of a skewed line has a lever arm the left elements do not see).
TEST(SkewDeck, SectionMomentByFreeBodyOnBearings) {
  for (double deg : {0.0, 30.0}) {
    const SlabGirderModel model(BearingDeck(deg, 20));
    SparseSpdSolver solver;
    ASSERT_TRUE(solver.factor(model.stiffness()));
    const double tn = std::tan(deg * kPi / 180);
    struct Load { double x, y, p; };
    const Load loads[] = {{4.3, 2.1, 1e5}, {6.7, 7.9, 6e4}, {15.2, 4.0, 8e4}};
    Vector f = Vector::Zero(model.dof_count());
    for (const Load& l : loads) f += l.p * model.vertical_load(l.x + (l.y - 4.663) * tn, l.y).load.dense(model.dof_count());
    const Vector d = solver.solve(f);
    const double xc = 10.0;
    double expected = 0;
    for (int g = 0; g < 5; ++g) {
      const double xg = (model.spec().girder_y[g] - 4.663) * tn;
      expected += BearingForce(model, d, 0, g) * (xc - xg);
    }
    for (const Load& l : loads) {
      const double xp = l.x + (l.y - 4.663) * tn;
      if (l.x < xc) expected -= l.p * (xc - xp);
    }
    const double m = model.section_moment(xc).evaluate(d);
    std::printf("skew %2.0f: section moment %.6g, free body %.6g\n", deg, m, expected);
    EXPECT_NEAR(m, expected, 1e-8 * 2.4e5 * 20);
  }
}

// A diaphragm between two girders that are stiff in bending and free to
// twist, on a deck too soft to take part (E_deck 1e-5 of the beams'), with
// no eccentricity: a simply supported transverse beam of length l = W / cos
// (skew). P at its middle deflects it, relative to its ends, by
// P l^3 / (48 E I) + P l / (4 k G A), k = 5/6 (Timoshenko, the element's
// shear area).
TEST(Diaphragm, ActsAsTransverseBeamBetweenGirders) {
  for (double deg : {0.0, 30.0}) {
    SlabGirderSpec spec;
    spec.span = 20, spec.width = 6;
    spec.deck = Plate(0.2, 0.2);
    spec.deck.youngs_modulus = 3.0e5;
    spec.girder_y = {0.0, 6.0};
    GirderSection g;
    g.area = 1.0, g.inertia = 50.0, g.inertia_lateral = 1.0, g.youngs_modulus = 3.0e10, g.shear_modulus = 1.25e10;
    g.torsional_rigidity = 1e-6 * 3.0e10, g.density = 2500, g.bottom_fibre = 0.5;
    spec.girders = {g, g};
    SlabGirderSpec::Diaphragm dia;
    dia.x = 10.0;
    dia.section.area = 0.3, dia.section.inertia = 0.02, dia.section.inertia_lateral = 0.02;
    dia.section.youngs_modulus = 3.0e10, dia.section.shear_modulus = 1.25e10;
    dia.section.torsional_rigidity = 1e-6 * 3.0e10 * 0.02, dia.section.density = 2500;
    spec.diaphragms = {dia};
    spec.skew = deg * kPi / 180;
    spec.x_lines = MeshLines(0, 20, 20, {10.0});
    spec.y_lines = MeshLines(0, 6, 12, {});
    const SlabGirderModel model(spec);
    SparseSpdSolver solver;
    ASSERT_TRUE(solver.factor(model.stiffness()));
    const double p = 1e5, tn = std::tan(spec.skew);
    const Vector d = solver.solve(Vector(p * model.vertical_load(10.0, 3.0).load.dense(model.dof_count())));
    const double mid = model.deflection(10.0, 3.0).evaluate(d);
    const double ends = 0.5 * (model.deflection(10.0 - 3 * tn, 0.0).evaluate(d) + model.deflection(10.0 + 3 * tn, 6.0).evaluate(d));
    const double l = 6.0 / std::cos(spec.skew);
    const double expected = p * l * l * l / (48 * 3.0e10 * 0.02) + p * l / (4 * (5.0 / 6.0) * 1.25e10 * 0.3);
    std::printf("diaphragm, skew %2.0f: relative deflection %.6g, beam %.6g (%+.3f%%)\n", deg, mid - ends, expected,
                100 * ((mid - ends) / expected - 1));
    EXPECT_NEAR(mid - ends, expected, 0.01 * expected) << deg;
  }
}

}  // namespace
}  // namespace brvean
