// The linear rigid-body vehicle of the vehicle prior (vehicle_prior.cpp): a
// body with bounce and pitch on one suspension per axle, an unsprung mass and
// a tyre per axle, every axle on the same road, each a delay behind the
// first: the axles' tyre-force auto- and cross-covariances at any lags.
// Internal to inverse/.
//
// The model, per axle a with static share s_a (> 0) at x_a along the body
// (the centre of gravity where the shares balance, sum s_a x_a = 0):
// sprung mass s_a, unsprung mu s_a, suspension stiffness s_a wb^2 and
// damping 2 zeta wb s_a (so the body bounces at wb = 2 pi body_hz with
// damping ratio zeta, uncoupled from pitch), tyre stiffness mu s_a wh^2 -
// s_a wb^2 (the axle hops at wh = 2 pi hop_hz, as QuarterCarSpectrum); body
// mass M = sum s_a, pitch inertia M d^2 / p^2 with d^2 = sum s_a x_a^2 / M,
// so that p (`pitch_ratio`) is the pitch frequency over the bounce one (a
// two-axle body with p = 1 rides as two independent quarter cars). One
// axle: the quarter car itself, no pitch. The road: its vertical velocity
// white (ISO 8608's displacement PSD falls as n^-2), with a first-order
// corner at kRoadCornerHz so that the absolute displacements are stationary;
// axle a meets it delays[a] after the first axle.
//
// Covariances (w(t) the road velocity under the first axle, unit intensity;
// axle a's input w(t - tau_a), h_ab the impulse response of axle a's tyre
// force to the road under axle b):
//   cov(F_i(t + tau), F_j(t)) = sum_kl H_kl(tau - tau_k + tau_l)_ij,
//   H_kl(u)_ij = int h_ik(s + u) h_jl(s) ds = c_i^T exp(F u) X_kl c_j (u >= 0),
//   H_kl(u)_ij = H_lk(-u)_ji (u < 0),
// with x' = F x + sum_a b_a w_a, F_a = c_a^T x and F X_kl + X_kl F^T +
// b_k b_l^T = 0 (Sylvester equations, solved for all k, l on one complex
// Schur decomposition of F: Bartels-Stewart).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "brvean/force_identification.h"

namespace brvean::identification {

class RigidVehicleCovariance {
 public:
  // valid() is false for a car that is not a stable one with positive tyre
  // stiffnesses, non-positive shares or dt, or delays that are not finite.
  RigidVehicleCovariance(const QuarterCarSpectrum& car, double pitch_ratio, const std::vector<double>& delays,
                         const std::vector<double>& shares, double dt);
  bool valid() const { return valid_; }
  int axles() const { return n_; }
  // cov(F_i(t + offset + m dt), F_j(t)) for m = m_lo .. m_hi. Lags are
  // taken on a grid of dt / 2^30 (a lag error below 2e-11 s at dt = 20 ms).
  // Not thread-safe: it keeps the lag tables it made (one object per
  // evaluation).
  std::vector<double> at(int i, int j, double offset, int m_lo, int m_hi) const;

 private:
  // The tables H_kl(q dt + frac dt / 2^30)_ij for all i, j (column q, row i n
  // + j), q = 0 .. at least `count` - 1.
  struct Table {
    int kl = 0;
    long long frac = 0;
    Eigen::MatrixXd values;
    Eigen::MatrixXd next;  // exp(F (q dt + r)) X_kl C at the first q not yet in values
  };
  const Eigen::MatrixXd& table(int kl, long long frac, int count) const;
  int n_ = 0;
  std::vector<double> delays_;
  Eigen::MatrixXd f_, step_, c_;     // F, exp(F dt), outputs (states x axles)
  std::vector<Eigen::MatrixXd> xc_;  // X_kl c (states x axles), index k * n + l
  double dt_ = 0.0;
  bool valid_ = false;
  mutable std::vector<Table> tables_;
};

// The road's corner (Hz) below which its velocity is no longer white: an
// ASSUMPTION that only keeps the absolute displacements stationary; at
// 0.05 Hz (a 200 m wavelength at 10 m/s) it is two decades below any body
// bounce the prior searches (0.5-6 Hz), where the tyre forces do not feel
// it.
constexpr double kRoadCornerHz = 0.05;

}  // namespace brvean::identification
