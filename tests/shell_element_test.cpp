// Flat shell element: patch tests, and simply supported plates against
// Leissa (NASA SP-160) and Timoshenko & Woinowsky-Krieger.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "brvean/natural_modes.h"
#include "shell_element.h"
#include "brvean/slab_girder_model.h"
#include "brvean/sparse_solver.h"

namespace brvean {
namespace {

ShellSection Concrete(double t) {
  ShellSection s;
  s.thickness = t;
  s.youngs_modulus = 3.0e10;
  s.poisson_ratio = 0.3;
  s.density = 2400;
  return s;
}

// MacNeal & Harder (1985) patch: a 0.24 x 0.12 rectangle with four distorted
// interior nodes and five elements. Boundary nodes take the exact dofs of a
// field the element must represent exactly; the interior nodes, solved for,
// must reproduce it (to round-off).
struct Patch {
  std::vector<Eigen::Vector2d> nodes = {{0, 0},       {0.24, 0},    {0.24, 0.12}, {0, 0.12},
                                        {0.04, 0.02}, {0.18, 0.03}, {0.16, 0.08}, {0.08, 0.08}};
  std::vector<std::array<int, 4>> elements = {
      {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
};

// Solves the patch with boundary dofs from `exact(x, y)` (6 values a node) and
// returns the largest interior error relative to the field's size.
template <typename Field>
double PatchError(const ShellSection& section, Field exact) {
  const Patch p;
  const int n = static_cast<int>(p.nodes.size());
  Matrix k = Matrix::Zero(6 * n, 6 * n);
  for (const auto& e : p.elements) {
    QuadCoords xy;
    for (int a = 0; a < 4; ++a) xy.row(a) = p.nodes[e[a]].transpose();
    const ShellMatrix ke = ShellStiffness(xy, section);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        k.block<6, 6>(6 * e[a], 6 * e[b]) += ke.block<6, 6>(6 * a, 6 * b);
  }
  Vector d_exact(6 * n);
  for (int i = 0; i < n; ++i) d_exact.segment<6>(6 * i) = exact(p.nodes[i](0), p.nodes[i](1));
  // Boundary: nodes 0-3; interior: 4-7.
  const Matrix kii = k.block(24, 24, 24, 24);
  const Matrix kib = k.block(24, 0, 24, 24);
  const Vector di = kii.ldlt().solve(-kib * d_exact.head(24));
  return (di - d_exact.tail(24)).cwiseAbs().maxCoeff() / d_exact.cwiseAbs().maxCoeff();
}

// Constant membrane strain: u = 1e-3 (x + y/2), v = 1e-3 (y + x/2); the in-plane
// rotation (v_x - u_y)/2 is zero, so theta_z = 0 is exact too.
TEST(ShellElement, PassesMembranePatchTest) {
  const double err = PatchError(Concrete(0.2), [](double x, double y) {
    Eigen::Matrix<double, 6, 1> d;
    d << 1e-3 * (x + y / 2), 1e-3 * (y + x / 2), 0, 0, 0, 0;
    return d;
  });
  EXPECT_LT(err, 1e-9);
}

// Constant curvature with zero transverse shear (Kirchhoff field):
// w = 1e-3 (x^2 + x y + y^2) / 2, theta_x = w_y, theta_y = -w_x.
TEST(ShellElement, PassesBendingPatchTest) {
  for (const double t : {0.2, 0.002}) {  // moderately thick and very thin: no shear locking
    const double err = PatchError(Concrete(t), [](double x, double y) {
      Eigen::Matrix<double, 6, 1> d;
      const double wx = 1e-3 * (x + y / 2), wy = 1e-3 * (y + x / 2);
      d << 0, 0, 1e-3 * (x * x + x * y + y * y) / 2, wy, -wx, 0;
      return d;
    });
    EXPECT_LT(err, 1e-8) << "t = " << t;
  }
}

// A rigid-body motion of a distorted element stores no energy.
TEST(ShellElement, RigidBodyModesAreStressFree) {
  QuadCoords xy;
  xy << 0, 0, 1.1, 0.1, 1.3, 0.9, -0.1, 1.2;
  const ShellMatrix k = ShellStiffness(xy, Concrete(0.2));
  const Eigen::SelfAdjointEigenSolver<ShellMatrix> eig(k);
  // Six rigid-body modes (3 translations, 3 rotations incl. the in-plane one
  // with theta_z following it): six eigenvalues at round-off.
  const double largest = eig.eigenvalues().maxCoeff();
  int zero = 0;
  for (int i = 0; i < 24; ++i) zero += eig.eigenvalues()(i) < 1e-10 * largest;
  EXPECT_EQ(zero, 6);
}

std::unique_ptr<SlabGirderModel> SimplySupportedPlate(double a, double b, double t, int na,
                                                      int nb) {
  SlabGirderSpec spec;
  spec.span = a;
  spec.width = b;
  spec.deck = Concrete(t);
  spec.x_lines = MeshLines(0, a, na, {});
  spec.y_lines = MeshLines(0, b, nb, {});
  spec.support_long_edges = true;
  return std::make_unique<SlabGirderModel>(spec);
}

// Leissa: w_mn = pi^2 [(m/a)^2 + (n/b)^2] sqrt(D / (rho h)), D = E h^3 / 12(1 - nu^2),
// here a 10 x 6 m plate, h = 0.1 m (thin: Mindlin and Kirchhoff agree to ~0.1%).
TEST(ShellElement, SimplySupportedPlateFrequenciesMatchLeissa) {
  const double a = 10, b = 6, h = 0.1;
  const ShellSection s = Concrete(h);
  const double d = s.youngs_modulus * h * h * h / (12 * (1 - s.poisson_ratio * s.poisson_ratio));
  auto leissa = [&](int m, int n) {
    return M_PI * M_PI * (std::pow(m / a, 2) + std::pow(n / b, 2)) *
           std::sqrt(d / (s.density * h)) / (2 * M_PI);
  };
  // Expected lowest four (m, n): (1,1), (2,1), (3,1), (1,2) for a/b = 5/3.
  std::vector<double> expected = {leissa(1, 1), leissa(2, 1), leissa(3, 1), leissa(1, 2)};
  std::sort(expected.begin(), expected.end());
  double previous_error = 1e9;
  for (const int refine : {1, 2, 4}) {
    const auto plate = SimplySupportedPlate(a, b, h, 10 * refine, 6 * refine);
    const NaturalModes modes = SolveNaturalModes(*plate, 10);
    // In-plane modes of the membrane are far higher; take the bending ones.
    std::vector<double> f;
    for (int k = 0; k < modes.omega.size() && f.size() < 4; ++k)
      if (modes.labels[k].kind != "in_plane") f.push_back(modes.frequencies_hz()(k));
    ASSERT_EQ(f.size(), 4u);
    double worst = 0;
    for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(f[k] / expected[k] - 1));
    if (refine == 4) {
      EXPECT_LT(worst, 0.02);  // 40 x 24 elements
      // Bilinear elements converge as h^2: halving h cuts the error ~4x.
      EXPECT_GT(previous_error / worst, 3.0);
    }
    EXPECT_LT(worst, previous_error);  // converges under refinement
    previous_error = worst;
  }
}

// Timoshenko & Woinowsky-Krieger, Table 8: uniformly loaded simply supported
// square plate, w_max = 0.00406 q a^4 / D (nu = 0.3).
TEST(ShellElement, UniformlyLoadedSquarePlateMatchesTimoshenko) {
  const double a = 8, h = 0.08, q = 1.0e4;
  const ShellSection s = Concrete(h);
  const double d = s.youngs_modulus * h * h * h / (12 * (1 - s.poisson_ratio * s.poisson_ratio));
  const double expected = 0.00406 * q * a * a * a * a / d;
  double previous_error = 1e9;
  for (const int n : {8, 16}) {
    const auto plate = SimplySupportedPlate(a, a, h, n, n);
    SparseSpdSolver solver;
    ASSERT_TRUE(solver.factor(plate->stiffness()));
    const Vector load = plate->uniform_load(q);
    const Vector disp = solver.solve(load);
    const double w = plate->deflection(a / 2, a / 2).evaluate(disp);
    const double error = std::abs(w / expected - 1);
    if (n == 16) {
      EXPECT_LT(error, 0.02);
    }
    EXPECT_LT(error, previous_error);
    previous_error = error;
    // The supports carry what the free nodes are loaded with (the share of q on
    // the edge nodes goes straight into the supports and is not in `load`).
    EXPECT_NEAR(plate->vertical_reaction_sum(disp), -load.sum(), 1e-8 * q * a * a);
    EXPECT_GT(-load.sum(), 0.7 * q * a * a);
  }
}

}  // namespace
}  // namespace brvean
