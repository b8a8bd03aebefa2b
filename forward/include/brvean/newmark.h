// Newmark's method (Newmark 1959), the one time integrator of brvean: the
// bridge (full FE and modal, Eqs. 19, 23, 24 of the seed paper), the vehicles
// and the identification's impulse responses all step with these constants,
// so that they stay consistent with each other.
//
// For M a + C v + K d = f at t + dt, with the step's acceleration a1:
//   d1 = d + dt v + dt^2 [(1/2 - beta) a + beta a1]
//   v1 = v + dt [(1 - gamma) a + gamma a1]
// Bathe's constants a0..a7 (Finite Element Procedures, 9.2.4) write the step
// as K_eff d1 = f + M (a0 d + a2 v + a3 a) + C (a1 d + a4 v + a5 a),
// K_eff = K + a0 M + a1 C; then a1 = a0 (d1 - d) - a2 v - a3 a and
// v1 = v + a6 a + a7 a1. The predictor / corrector form the vehicles use:
//   d* = d + dt v + predict_d a, v* = v + a6 a;  d1 = d* + correct_d a1, v1 = v* + a7 a1.
#pragma once

#include <Eigen/Core>

namespace brvean {

struct NewmarkParameters {
  double dt = 0.001, beta = 0.25, gamma = 0.5;
};

struct NewmarkConstants {
  double a0, a1, a2, a3, a4, a5, a6, a7;
  double predict_d;  // dt^2 (1/2 - beta)
  double correct_d;  // beta dt^2
  explicit NewmarkConstants(const NewmarkParameters& p) {
    const double dt = p.dt, b = p.beta, g = p.gamma;
    a0 = 1 / (b * dt * dt);
    a1 = g / (b * dt);
    a2 = 1 / (b * dt);
    a3 = 1 / (2 * b) - 1;
    a4 = g / b - 1;
    a5 = dt / 2 * (g / b - 2);
    a6 = dt * (1 - g);
    a7 = g * dt;
    predict_d = dt * dt * (0.5 - b);
    correct_d = b * dt * dt;
  }
};

// A bank of independent single-dof oscillators q'' + 2 zeta_k w_k q' + w_k^2 q = load
// (the bridge's modes), stepped by Newmark with the effective stiffness
// k_hat = w^2 + a0 + a1 2 zeta w. history() is the displacement the step
// would reach without this step's load, a unit load adds 1 / k_hat.
class ModalNewmark {
 public:
  ModalNewmark() = default;
  // omega (rad/s) and 2 zeta_k w_k of each mode.
  ModalNewmark(const NewmarkParameters& p, const Eigen::VectorXd& omega, const Eigen::VectorXd& two_zeta_omega)
      : c_(p), two_zeta_omega_(two_zeta_omega) {
    k_hat_.resize(omega.size());
    for (Eigen::Index k = 0; k < omega.size(); ++k)
      k_hat_(k) = omega(k) * omega(k) + c_.a0 + c_.a1 * two_zeta_omega_(k);
  }
  const NewmarkConstants& constants() const { return c_; }
  const Eigen::VectorXd& effective_stiffness() const { return k_hat_; }
  const Eigen::VectorXd& two_zeta_omega() const { return two_zeta_omega_; }

  // (a0 q + a2 q' + a3 q'' + 2 zeta w (a1 q + a4 q' + a5 q'')) / k_hat, per mode
  // (columns: several load cases at once).
  template <typename Q, typename Out>
  void history(const Q& q, const Q& qd, const Q& qdd, Out&& out) const {
    out = (((c_.a0 * q + c_.a2 * qd + c_.a3 * qdd).array() +
            (c_.a1 * q + c_.a4 * qd + c_.a5 * qdd).array().colwise() * two_zeta_omega_.array())
               .colwise() /
           k_hat_.array())
              .matrix();
  }
  // Ends the step at displacement q_new: q'' and q' follow (Eqs. 23, 24);
  // `work` (same shape) holds the new acceleration on the way.
  template <typename Q, typename W>
  void commit(const Q& q_new, Q& q, Q& qd, Q& qdd, W& work) const {
    work = c_.a0 * (q_new - q) - c_.a2 * qd - c_.a3 * qdd;
    qd += c_.a6 * qdd + c_.a7 * work;
    qdd = work;
    q = q_new;
  }

 private:
  NewmarkConstants c_{NewmarkParameters{}};
  Eigen::VectorXd k_hat_, two_zeta_omega_;
};

}  // namespace brvean
