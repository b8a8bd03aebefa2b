// Four-node flat shell element in the x-y plane: membrane + Mindlin plate
// bending, 6 dofs per node (u, v, w, theta_x, theta_y, theta_z), z upward.
//
// - Membrane: bilinear Q4 with Taylor's two incompatible modes (QM6: Taylor,
//   Beresford & Wilson 1976), condensed at element level; it passes the
//   membrane patch test and does not lock in in-plane bending, which matters
//   for the composite (membrane-bending) action of an eccentric stiffener.
// - Bending: Mindlin plate with MITC4 assumed transverse shear strains
//   (Dvorkin & Bathe 1984), free of shear locking for thin decks; shear
//   correction factor 5/6.
// - Drilling: a weak penalty tying theta_z to the in-plane rotation
//   (v_x - u_y)/2 (Hughes & Brezzi 1989 in spirit), gamma = 1e-3 G t, so the
//   girders' lateral bending has a well-posed partner dof.
// Kinematics: u(z) = u + z*theta_y, v(z) = v - z*theta_x.
#pragma once

#include <Eigen/Core>

#include "brvean/sections.h"

namespace brvean {

using ShellMatrix = Eigen::Matrix<double, 24, 24>;

// Node coordinates counter-clockwise: row a = (x_a, y_a).
using QuadCoords = Eigen::Matrix<double, 4, 2>;

ShellMatrix ShellStiffness(const QuadCoords& xy, const ShellSection& section);
ShellMatrix ShellConsistentMass(const QuadCoords& xy, const ShellSection& section);

// Bilinear shape functions of the point (x, y) inside the element (Newton
// inversion of the isoparametric map). Returns false if it lies outside.
bool ShellShapeAt(const QuadCoords& xy, double x, double y, Eigen::Vector4d* shape);

// Consistent nodal loads (on w, upward positive) of a uniform upward pressure q.
Eigen::Vector4d ShellPressureLoad(const QuadCoords& xy, double q);

}  // namespace brvean
