// Two-node eccentric 3-D beam stiffener along x, tied to the deck nodes above
// it by a rigid link of length e (its centroid lies e below the deck
// mid-plane). With the offset r = (0, 0, -e) the centroid displacements are
// u_g = u - e*theta_y, v_g = v + e*theta_x, w_g = w, rotations equal, so the
// axial force of the girder and the membrane force of the deck act with a
// lever arm and the composite neutral-axis shift comes out of the model.
//
// Interpolation is linear for every field with one-point (reduced) shear
// integration (Timoshenko; the same order as the MITC4 deck, so the girder's
// axial strain u_x - e*theta_y,x is constant per element in both parts and the
// two stay compatible along the shared edge). Shear area 5/6 of the area.
#pragma once

#include <Eigen/Core>

#include "brvean/sections.h"

namespace brvean {

using GirderMatrix = Eigen::Matrix<double, 12, 12>;

// Matrices over the two *deck* nodes' 6 dofs each (rigid link applied).
GirderMatrix GirderStiffness(double length, const GirderSection& section);
GirderMatrix GirderConsistentMass(double length, const GirderSection& section);
// Rigid-link transformation from deck-node dofs to centroid dofs (12x12).
GirderMatrix GirderOffsetTransform(double eccentricity);
// Centroid-dof stiffness without the offset (for internal-force recovery).
GirderMatrix GirderCentroidStiffness(double length, const GirderSection& section);

}  // namespace brvean
