// The modal oscillators in state-space form. See impulse_response.h.
#include "brvean/impulse_response.h"

#include "brvean/errors.h"

namespace brvean {

ModalStateSpace ModalImpulseStateSpace(const NaturalModes& modes, int nm,
                                       const RayleighCoefficients& damping,
                                       const NewmarkParameters& newmark) {
  if (nm < 1 || nm > modes.omega.size())
    throw InternalError("ModalImpulseStateSpace: mode count out of range");
  const Vector omega = modes.omega.head(nm);
  Vector two_zeta_omega(nm);
  for (int m = 0; m < nm; ++m)
    two_zeta_omega(m) = damping.alpha + damping.beta * omega(m) * omega(m);
  const ModalNewmark bank(newmark, omega, two_zeta_omega);
  // The free step applied to the three unit states of every mode at once
  // (columns: q = 1, q' = 1, q'' = 1), as the crossing's step computes it.
  Matrix q = Matrix::Zero(nm, 3), qd = Matrix::Zero(nm, 3), qdd = Matrix::Zero(nm, 3), next(nm, 3),
         work(nm, 3);
  q.col(0).setOnes();
  qd.col(1).setOnes();
  qdd.col(2).setOnes();
  bank.history(q, qd, qdd, next);
  bank.commit(next, q, qd, qdd, work);
  ModalStateSpace s;
  s.step.resize(3, 3 * nm);
  for (int m = 0; m < nm; ++m)
    for (int c = 0; c < 3; ++c) s.step.col(3 * m + c) << q(m, c), qd(m, c), qdd(m, c);
  // Step 0: the unit load alone from rest (displacement 1 / k_hat).
  Vector q0 = Vector::Zero(nm), qd0 = Vector::Zero(nm), qdd0 = Vector::Zero(nm), w0(nm);
  const Vector first = bank.effective_stiffness().cwiseInverse();
  bank.commit(first, q0, qd0, qdd0, w0);
  s.initial.resize(3 * nm);
  for (int m = 0; m < nm; ++m) s.initial.segment<3>(3 * m) << q0(m), qd0(m), qdd0(m);
  return s;
}

std::vector<Matrix> StepPowers(const Matrix& step, int n) {
  const Eigen::Index nm = step.cols() / 3;
  std::vector<Matrix> p(1, Matrix(3, 3 * nm));
  for (Eigen::Index m = 0; m < nm; ++m) p[0].middleCols<3>(3 * m).setIdentity();
  for (int k = 1; k <= n; ++k) {
    p.emplace_back(3, 3 * nm);
    for (Eigen::Index m = 0; m < nm; ++m)
      p[k].middleCols<3>(3 * m) = step.middleCols<3>(3 * m) * p[k - 1].middleCols<3>(3 * m);
  }
  return p;
}

}  // namespace brvean
