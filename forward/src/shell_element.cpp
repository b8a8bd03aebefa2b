// Flat shell element: QM6 membrane + MITC4 plate + drilling penalty.
// See shell_element.h for the formulation and its sources.
#include "shell_element.h"

#include <Eigen/Dense>
#include <cmath>

#include "brvean/errors.h"

namespace brvean {
namespace {

constexpr double kXi[4] = {-1.0, 1.0, 1.0, -1.0};
constexpr double kEta[4] = {-1.0, -1.0, 1.0, 1.0};
const double kGauss = 1.0 / std::sqrt(3.0);
constexpr double kDrillingFactor = 1.0e-3;  // gamma / (G t)
constexpr double kShearCorrection = 5.0 / 6.0;

// Local dof index of field f (0 u, 1 v, 2 w, 3 tx, 4 ty, 5 tz) at node a.
inline int Dof(int a, int f) { return 6 * a + f; }

struct ShapeData {
  Eigen::Vector4d n;
  Eigen::Vector4d dn_dxi, dn_deta;
};

ShapeData Shape(double xi, double eta) {
  ShapeData s;
  for (int a = 0; a < 4; ++a) {
    s.n(a) = 0.25 * (1 + xi * kXi[a]) * (1 + eta * kEta[a]);
    s.dn_dxi(a) = 0.25 * kXi[a] * (1 + eta * kEta[a]);
    s.dn_deta(a) = 0.25 * kEta[a] * (1 + xi * kXi[a]);
  }
  return s;
}

// J = [[x_xi, y_xi], [x_eta, y_eta]].
Eigen::Matrix2d Jacobian(const QuadCoords& xy, const ShapeData& s) {
  Eigen::Matrix2d j;
  j(0, 0) = s.dn_dxi.dot(xy.col(0));
  j(0, 1) = s.dn_dxi.dot(xy.col(1));
  j(1, 0) = s.dn_deta.dot(xy.col(0));
  j(1, 1) = s.dn_deta.dot(xy.col(1));
  return j;
}

Eigen::Matrix3d PlaneStressMatrix(double e, double nu) {
  Eigen::Matrix3d d;
  d << 1, nu, 0, nu, 1, 0, 0, 0, (1 - nu) / 2;
  return d * (e / (1 - nu * nu));
}

// Covariant transverse shear strain along natural direction `dir` (0: xi,
// 1: eta) at (xi, eta), as a row over the 24 element dofs:
// gamma_dir = w_,dir + x_,dir * theta_y - y_,dir * theta_x.
Eigen::Matrix<double, 1, 24> CovariantShearRow(const QuadCoords& xy, double xi, double eta,
                                               int dir) {
  const ShapeData s = Shape(xi, eta);
  const Eigen::Matrix2d j = Jacobian(xy, s);
  const Eigen::Vector4d& dn = dir == 0 ? s.dn_dxi : s.dn_deta;
  const double x_d = j(dir, 0), y_d = j(dir, 1);
  Eigen::Matrix<double, 1, 24> row = Eigen::Matrix<double, 1, 24>::Zero();
  for (int a = 0; a < 4; ++a) {
    row(Dof(a, 2)) = dn(a);
    row(Dof(a, 4)) = x_d * s.n(a);
    row(Dof(a, 3)) = -y_d * s.n(a);
  }
  return row;
}

}  // namespace

ShellMatrix ShellStiffness(const QuadCoords& xy, const ShellSection& sec) {
  const double t = sec.thickness, e = sec.youngs_modulus, nu = sec.poisson_ratio;
  const double g = e / (2 * (1 + nu));
  const Eigen::Matrix3d dm = PlaneStressMatrix(e, nu) * t;
  const Eigen::Matrix3d db = PlaneStressMatrix(e, nu) * (t * t * t / 12.0);
  const double ds = kShearCorrection * g * t;
  const double kdrill = kDrillingFactor * g * t;

  // Tying-point covariant shear rows (MITC4).
  const auto g_xi_bottom = CovariantShearRow(xy, 0, -1, 0);
  const auto g_xi_top = CovariantShearRow(xy, 0, 1, 0);
  const auto g_eta_left = CovariantShearRow(xy, -1, 0, 1);
  const auto g_eta_right = CovariantShearRow(xy, 1, 0, 1);

  const ShapeData s0 = Shape(0, 0);
  const Eigen::Matrix2d j0 = Jacobian(xy, s0);
  const double det0 = j0.determinant();
  const Eigen::Matrix2d j0inv = j0.inverse();

  ShellMatrix k = ShellMatrix::Zero();
  Eigen::Matrix<double, 24, 4> k_ci = Eigen::Matrix<double, 24, 4>::Zero();
  Eigen::Matrix4d k_ii = Eigen::Matrix4d::Zero();

  for (int gi = 0; gi < 2; ++gi) {
    for (int gj = 0; gj < 2; ++gj) {
      const double xi = (gi == 0 ? -kGauss : kGauss), eta = (gj == 0 ? -kGauss : kGauss);
      const ShapeData s = Shape(xi, eta);
      const Eigen::Matrix2d j = Jacobian(xy, s);
      const double det = j.determinant();
      BRVEAN_CHECK(det > 0, "shell element is inverted or degenerate");
      const Eigen::Matrix2d jinv = j.inverse();
      Eigen::Vector4d dn_dx, dn_dy;
      for (int a = 0; a < 4; ++a) {
        const Eigen::Vector2d d = jinv * Eigen::Vector2d(s.dn_dxi(a), s.dn_deta(a));
        dn_dx(a) = d(0);
        dn_dy(a) = d(1);
      }
      // Membrane (compatible part).
      Eigen::Matrix<double, 3, 24> bm = Eigen::Matrix<double, 3, 24>::Zero();
      for (int a = 0; a < 4; ++a) {
        bm(0, Dof(a, 0)) = dn_dx(a);
        bm(1, Dof(a, 1)) = dn_dy(a);
        bm(2, Dof(a, 0)) = dn_dy(a);
        bm(2, Dof(a, 1)) = dn_dx(a);
      }
      // Incompatible modes P1 = 1 - xi^2, P2 = 1 - eta^2 with the centre
      // Jacobian and the det0/det scaling that restores the patch test.
      Eigen::Matrix<double, 3, 4> bi = Eigen::Matrix<double, 3, 4>::Zero();
      {
        const Eigen::Vector2d d1 = j0inv * Eigen::Vector2d(-2 * xi, 0) * (det0 / det);
        const Eigen::Vector2d d2 = j0inv * Eigen::Vector2d(0, -2 * eta) * (det0 / det);
        // internal dofs: [u1, u2, v1, v2]
        bi(0, 0) = d1(0);
        bi(0, 1) = d2(0);
        bi(1, 2) = d1(1);
        bi(1, 3) = d2(1);
        bi(2, 0) = d1(1);
        bi(2, 1) = d2(1);
        bi(2, 2) = d1(0);
        bi(2, 3) = d2(0);
      }
      k += bm.transpose() * dm * bm * det;
      k_ci += bm.transpose() * dm * bi * det;
      k_ii += bi.transpose() * dm * bi * det;

      // Bending: kappa = [ty_x, -tx_y, ty_y - tx_x].
      Eigen::Matrix<double, 3, 24> bb = Eigen::Matrix<double, 3, 24>::Zero();
      for (int a = 0; a < 4; ++a) {
        bb(0, Dof(a, 4)) = dn_dx(a);
        bb(1, Dof(a, 3)) = -dn_dy(a);
        bb(2, Dof(a, 4)) = dn_dy(a);
        bb(2, Dof(a, 3)) = -dn_dx(a);
      }
      k += bb.transpose() * db * bb * det;

      // MITC4 shear: interpolate covariant strains from the tying points,
      // then [gx, gy] = J^-1 [g_xi, g_eta].
      Eigen::Matrix<double, 2, 24> bcov;
      bcov.row(0) = 0.5 * (1 - eta) * g_xi_bottom + 0.5 * (1 + eta) * g_xi_top;
      bcov.row(1) = 0.5 * (1 - xi) * g_eta_left + 0.5 * (1 + xi) * g_eta_right;
      const Eigen::Matrix<double, 2, 24> bs = jinv * bcov;
      k += bs.transpose() * bs * (ds * det);

      // Drilling penalty: theta_z - (v_x - u_y)/2.
      Eigen::Matrix<double, 1, 24> bd = Eigen::Matrix<double, 1, 24>::Zero();
      for (int a = 0; a < 4; ++a) {
        bd(Dof(a, 5)) = s.n(a);
        bd(Dof(a, 1)) = -0.5 * dn_dx(a);
        bd(Dof(a, 0)) = 0.5 * dn_dy(a);
      }
      k += bd.transpose() * bd * (kdrill * det);
    }
  }
  // Static condensation of the incompatible modes.
  k -= k_ci * k_ii.ldlt().solve(k_ci.transpose());
  return 0.5 * (k + k.transpose());
}

ShellMatrix ShellConsistentMass(const QuadCoords& xy, const ShellSection& sec) {
  const double t = sec.thickness;
  const double m_trans = sec.density * t + sec.added_mass;
  const double m_rot = sec.density * t * t * t / 12.0;
  ShellMatrix m = ShellMatrix::Zero();
  for (int gi = 0; gi < 2; ++gi) {
    for (int gj = 0; gj < 2; ++gj) {
      const double xi = (gi == 0 ? -kGauss : kGauss), eta = (gj == 0 ? -kGauss : kGauss);
      const ShapeData s = Shape(xi, eta);
      const double det = Jacobian(xy, s).determinant();
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          const double nn = s.n(a) * s.n(b) * det;
          for (int f = 0; f < 3; ++f) m(Dof(a, f), Dof(b, f)) += m_trans * nn;
          // Rotary inertia; theta_z gets the same (fictitious, tiny) value so
          // that M is positive definite for the eigen solver.
          for (int f = 3; f < 6; ++f) m(Dof(a, f), Dof(b, f)) += m_rot * nn;
        }
      }
    }
  }
  return m;
}

bool ShellShapeAt(const QuadCoords& xy, double x, double y, Eigen::Vector4d* shape) {
  double xi = 0, eta = 0;
  for (int it = 0; it < 30; ++it) {
    const ShapeData s = Shape(xi, eta);
    const Eigen::Vector2d r(s.n.dot(xy.col(0)) - x, s.n.dot(xy.col(1)) - y);
    const Eigen::Matrix2d j = Jacobian(xy, s);
    // d(x,y)/d(xi,eta) = J^T
    const Eigen::Vector2d step = j.transpose().partialPivLu().solve(r);
    xi -= step(0);
    eta -= step(1);
    if (step.norm() < 1e-14) break;
  }
  constexpr double kTol = 1e-9;
  if (std::abs(xi) > 1 + kTol || std::abs(eta) > 1 + kTol) return false;
  *shape = Shape(xi, eta).n;
  return true;
}

Eigen::Vector4d ShellPressureLoad(const QuadCoords& xy, double q) {
  Eigen::Vector4d f = Eigen::Vector4d::Zero();
  for (int gi = 0; gi < 2; ++gi) {
    for (int gj = 0; gj < 2; ++gj) {
      const double xi = (gi == 0 ? -kGauss : kGauss), eta = (gj == 0 ? -kGauss : kGauss);
      const ShapeData s = Shape(xi, eta);
      f += s.n * (q * Jacobian(xy, s).determinant());
    }
  }
  return f;
}

}  // namespace brvean
