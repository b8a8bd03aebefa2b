// Cross-section data of the slab-on-girder deck's elements (plain values,
// SI): the deck shell and the eccentric girders (and diaphragms). The element
// kernels that use them are internal (src/shell_element.h, src/girder_element.h).
#pragma once

namespace brvean {

struct ShellSection {
  double thickness = 0.0;
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.0;
  double density = 0.0;
  double added_mass = 0.0;  // kg/m^2, translational only
};

struct GirderSection {
  double eccentricity = 0.0;
  double area = 0.0;
  double inertia = 0.0;             // vertical bending (about y)
  double inertia_lateral = 0.0;     // lateral bending (about z)
  double torsional_rigidity = 0.0;  // GJ
  double youngs_modulus = 0.0;
  double shear_modulus = 0.0;
  double density = 0.0;
  double bottom_fibre = 0.0;
};

}  // namespace brvean
