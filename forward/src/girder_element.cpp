// Eccentric girder element: linear Timoshenko 3-D beam at the centroid,
// transformed to the deck nodes through the rigid offset. See girder_element.h.
#include "girder_element.h"

namespace brvean {
namespace {
constexpr double kShearAreaFactor = 5.0 / 6.0;
// Field f (0 u, 1 v, 2 w, 3 tx, 4 ty, 5 tz) at end a (0, 1).
inline int Dof(int a, int f) { return 6 * a + f; }
}  // namespace

GirderMatrix GirderCentroidStiffness(double l, const GirderSection& s) {
  GirderMatrix k = GirderMatrix::Zero();
  auto add_bar = [&](int f, double stiffness) {  // stiffness/l * [1 -1; -1 1] on field f
    const double c = stiffness / l;
    k(Dof(0, f), Dof(0, f)) += c;
    k(Dof(1, f), Dof(1, f)) += c;
    k(Dof(0, f), Dof(1, f)) -= c;
    k(Dof(1, f), Dof(0, f)) -= c;
  };
  const double ea = s.youngs_modulus * s.area;
  const double gas = s.shear_modulus * s.area * kShearAreaFactor;
  add_bar(0, ea);                                  // axial
  add_bar(3, s.torsional_rigidity);                // torsion
  add_bar(4, s.youngs_modulus * s.inertia);        // vertical bending, kappa = theta_y,x
  add_bar(5, s.youngs_modulus * s.inertia_lateral);  // lateral bending, kappa = theta_z,x
  // Shear, one-point integration at mid-length:
  // vertical gamma_xz = w_,x + theta_y; lateral gamma_xy = v_,x - theta_z.
  auto add_shear = [&](int disp, int rot, double rot_sign) {
    Eigen::Matrix<double, 1, 12> b = Eigen::Matrix<double, 1, 12>::Zero();
    b(Dof(0, disp)) = -1.0 / l;
    b(Dof(1, disp)) = 1.0 / l;
    b(Dof(0, rot)) = 0.5 * rot_sign;
    b(Dof(1, rot)) = 0.5 * rot_sign;
    k += b.transpose() * b * (gas * l);
  };
  add_shear(2, 4, +1.0);
  add_shear(1, 5, -1.0);
  return k;
}

GirderMatrix GirderOffsetTransform(double e) {
  GirderMatrix t = GirderMatrix::Identity();
  for (int a = 0; a < 2; ++a) {
    t(Dof(a, 0), Dof(a, 4)) = -e;  // u_g = u - e*theta_y
    t(Dof(a, 1), Dof(a, 3)) = e;   // v_g = v + e*theta_x
  }
  return t;
}

GirderMatrix GirderStiffness(double l, const GirderSection& s) {
  const GirderMatrix t = GirderOffsetTransform(s.eccentricity);
  return t.transpose() * GirderCentroidStiffness(l, s) * t;
}

GirderMatrix GirderConsistentMass(double l, const GirderSection& s) {
  GirderMatrix m = GirderMatrix::Zero();
  auto add_linear = [&](int f, double per_length) {  // per_length*l/6 [2 1; 1 2]
    const double c = per_length * l / 6.0;
    m(Dof(0, f), Dof(0, f)) += 2 * c;
    m(Dof(1, f), Dof(1, f)) += 2 * c;
    m(Dof(0, f), Dof(1, f)) += c;
    m(Dof(1, f), Dof(0, f)) += c;
  };
  const double rho = s.density;
  for (int f = 0; f < 3; ++f) add_linear(f, rho * s.area);
  add_linear(3, rho * (s.inertia + s.inertia_lateral));  // polar
  add_linear(4, rho * s.inertia);
  add_linear(5, rho * s.inertia_lateral);
  const GirderMatrix t = GirderOffsetTransform(s.eccentricity);
  return t.transpose() * m * t;
}

}  // namespace brvean
