// Modal impulse responses. See impulse_response.h.
#include "brvean/impulse_response.h"

namespace brvean {

Matrix ModalImpulseResponses(const NaturalModes& modes, int nm, const RayleighCoefficients& damping,
                             const NewmarkParameters& newmark, int steps) {
  const Vector omega = modes.omega.head(nm);
  Vector two_zeta_omega(nm);
  for (int m = 0; m < nm; ++m) two_zeta_omega(m) = damping.alpha + damping.beta * omega(m) * omega(m);
  const ModalNewmark bank(newmark, omega, two_zeta_omega);
  Vector q = Vector::Zero(nm), qd = Vector::Zero(nm), qdd = Vector::Zero(nm), next(nm), work(nm);
  Matrix h(steps, nm);
  // Step 0: the unit load alone (1 / k_hat), from rest.
  next = bank.effective_stiffness().cwiseInverse();
  bank.commit(next, q, qd, qdd, work);
  h.row(0) = q.transpose();
  for (int l = 1; l < steps; ++l) {
    bank.history(q, qd, qdd, next);
    bank.commit(next, q, qd, qdd, work);
    h.row(l) = q.transpose();
  }
  return h;
}

}  // namespace brvean
