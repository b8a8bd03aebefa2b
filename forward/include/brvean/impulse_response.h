// The bridge's modal oscillators in state-space form, for the moving-force
// operator of identification: the same oscillators, Rayleigh damping and
// Newmark constants as the modal crossing (bridge_dynamics). A mode's state
// is (q, q', q'') after a Newmark step; a step without load is a linear map
// of it, so the response to a unit modal load in step 0 is
//   q_m(l dt) = e_1 . step_m^l initial_m,
// and any load history's response from a time on is the state then carried
// forward by powers of step_m.
#pragma once

#include <vector>

#include "brvean/linear_algebra.h"
#include "brvean/natural_modes.h"
#include "brvean/newmark.h"

namespace brvean {

struct ModalStateSpace {
  Matrix step;     // 3 x 3 modes: mode m's free step in columns 3m .. 3m + 2
  Vector initial;  // 3 modes: mode m's state after a unit modal load in step 0, from rest
};

// States x (3 modes rows, one state a column) carried by per-mode maps p
// (3 x 3 modes, as ModalStateSpace::step): mode by mode, p_m x_m.
template <typename X>
X AdvanceModes(const Matrix& p, const X& x) {
  X y(x.rows(), x.cols());
  for (Eigen::Index m = 0; m < p.cols() / 3; ++m)
    y.template middleRows<3>(3 * m) = p.middleCols<3>(3 * m) * x.template middleRows<3>(3 * m);
  return y;
}

ModalStateSpace ModalImpulseStateSpace(const NaturalModes& modes, int mode_count,
                                       const RayleighCoefficients& damping,
                                       const NewmarkParameters& newmark);

// s^0 .. s^n for the step s of every mode, by repeated products (each 3 x 3
// modes, as s).
std::vector<Matrix> StepPowers(const Matrix& step, int n);

}  // namespace brvean
