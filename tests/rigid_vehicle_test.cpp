// The rigid-body vehicle of the vehicle prior (inverse/src/rigid_vehicle.h):
// its axles' tyre-force auto- and cross-covariances, computed in the state
// space (a Sylvester equation per pair of road inputs, exact exponentials),
// against the frequency-domain integral of the vehicle's equations of
// motion solved here at each frequency.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>

#include "rigid_vehicle.h"

namespace brvean {
namespace {

using Complex = std::complex<double>;

struct Vehicle {
  QuarterCarSpectrum car;
  double pitch_ratio;
  std::vector<double> delays, shares;
};

// Axle a's suspension stiffness s_a wb^2 and its tyre's mu s_a wh^2 - s_a wb^2.
double SuspensionStiffness(const Vehicle& v, int a) { return v.shares[a] * std::pow(2 * M_PI * v.car.body_hz, 2); }
double TyreStiffness(const Vehicle& v, int a) {
  return v.car.mass_ratio * v.shares[a] * std::pow(2 * M_PI * v.car.hop_hz, 2) - SuspensionStiffness(v, a);
}

// The axles' tyre forces F_a = kt_a (z_u,a - z_r,a) at circular frequency
// w for a road velocity of unit amplitude under the first axle, e^{i w t}:
// road displacement under axle a z_r,a = e^{-i w tau_a} / (i w + a_r). The
// equations of motion of the model as rigid_vehicle.h states it, assembled
// freedom by freedom (body bounce z and pitch theta about the centre of
// gravity, axle masses z_u):
//   suspension force S_a = (k_a + i w c_a) (z + theta x_a - z_u,a)
//   -w^2 M z = -sum S_a,  -w^2 I theta = -sum x_a S_a,
//   -w^2 m_a z_u,a = S_a - kt_a (z_u,a - z_r,a).
Eigen::VectorXcd TyreForces(const Vehicle& v, double w) {
  const int n = static_cast<int>(v.shares.size());
  const double wb = 2 * M_PI * v.car.body_hz, mu = v.car.mass_ratio;
  double mass = 0, centre = 0;
  for (int a = 0; a < n; ++a) mass += v.shares[a], centre += v.shares[a] * v.delays[a];
  centre /= mass;
  double spread = 0;
  for (int a = 0; a < n; ++a) spread += v.shares[a] * std::pow(v.delays[a] - centre, 2);
  const bool pitch = n > 1;
  const double inertia = pitch ? spread / (v.pitch_ratio * v.pitch_ratio) : 1.0;
  const int m = (pitch ? 2 : 1) + n, axle0 = pitch ? 2 : 1;
  Eigen::MatrixXcd dyn = Eigen::MatrixXcd::Zero(m, m);
  Eigen::VectorXcd load = Eigen::VectorXcd::Zero(m), zr(n);
  dyn(0, 0) = -w * w * mass;
  if (pitch) dyn(1, 1) = -w * w * inertia;
  const Complex iw(0, w);
  auto ks = [&](int a) { return SuspensionStiffness(v, a); };
  for (int a = 0; a < n; ++a) {
    const double x = v.delays[a] - centre, s = v.shares[a];
    const Complex susp = ks(a) + iw * 2.0 * v.car.damping * wb * s;
    const double kt = TyreStiffness(v, a);
    // S_a's coefficients on (z, theta, z_u,a): (1, x, -1); it acts with
    // sign -1, -x on the body and +1 on the axle.
    const int ids[3] = {0, pitch ? 1 : -1, axle0 + a};
    const double geo[3] = {1.0, x, -1.0};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (ids[r] >= 0 && ids[c] >= 0) dyn(ids[r], ids[c]) += susp * geo[r] * geo[c];
    dyn(axle0 + a, axle0 + a) += -w * w * mu * s + kt;
    zr(a) = std::exp(Complex(0, -w * v.delays[a])) / (iw + 2 * M_PI * identification::kRoadCornerHz);
    load(axle0 + a) = kt * zr(a);
  }
  const Eigen::VectorXcd q = dyn.partialPivLu().solve(load);
  Eigen::VectorXcd f(n);
  for (int a = 0; a < n; ++a) {
    f(a) = TyreStiffness(v, a) * (q(axle0 + a) - zr(a));
  }
  return f;
}

// cov(F_i(t + tau), F_j(t)) = (1 / pi) int_0^inf Re[F_i(w) conj(F_j(w)) e^{i w tau}] dw
// for unit white road velocity. At high frequency the axles cannot follow
// the road, F_a -> -kt_a z_r,a: the slow tail kt_i kt_j e^{-i w (tau_i -
// tau_j)} / w^2 is taken out as g = kt_i kt_j e^{-i w (tau_i - tau_j)} /
// (w^2 + A^2) (A = 2 pi x 50 Hz), whose transform is kt_i kt_j exp(-A |tau
// - tau_i + tau_j|) / (2 A) exactly; the remainder falls as w^-3 or faster,
// trapezoidal on 0 .. 2 pi x 800 Hz in steps of 0.01 rad/s (the road's
// corner is 0.31 rad/s wide, cos(w tau) is resolved to tau = 1 s). The
// truncation and the steps: measured 1e-5 of the largest variance; the
// tolerance 1e-4 of it.
TEST(RigidVehiclePrior, CovariancesMatchTheSpectrumIntegral) {
  const Vehicle vehicles[] = {
      // A three-axle rigid truck at 15 m/s (axles 0, 4.2, 5.55 m), its
      // shares as its static loads; a stiff pitch.
      {{1.6, 11.0, 0.25, 0.1}, 1.4, {0.0, 0.28, 0.37}, {0.6, 1.2, 1.2}},
      // Two axles 4.6 m apart at 20 m/s, a soft pitch, light damping.
      {{2.4, 14.0, 0.12, 0.08}, 0.7, {0.0, 0.23}, {0.8, 1.2}},
      // One axle: no pitch.
      {{2.0, 12.0, 0.3, 0.12}, 1.0, {0.0}, {1.0}},
  };
  const double dt = 0.02, a_tail = 2 * M_PI * 50;
  const int lags = 41;  // tau = offset + m dt, m = -20 .. 20
  for (const Vehicle& v : vehicles) {
    const identification::RigidVehicleCovariance cov(v.car, v.pitch_ratio, v.delays, v.shares, dt);
    ASSERT_TRUE(cov.valid());
    const int n = static_cast<int>(v.shares.size());
    const double offset = 0.013;  // off the grid
    const double top = 2 * M_PI * 800, step = 0.01;
    const int nw = static_cast<int>(top / step);
    auto kt = [&](int a) { return TyreStiffness(v, a); };
    auto tau = [&](int m) { return offset + (m - 20) * dt; };
    // ref[(i n + j) lags + m], the tail's transform first.
    std::vector<double> ref(n * n * lags);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int m = 0; m < lags; ++m)
          ref[(i * n + j) * lags + m] =
              kt(i) * kt(j) * std::exp(-a_tail * std::abs(tau(m) - v.delays[i] + v.delays[j])) / (2 * a_tail);
    for (int k = 1; k <= nw; ++k) {
      const double w = k * step, weight = k == nw ? 0.5 : 1.0;
      const Eigen::VectorXcd f = TyreForces(v, w);
      // e^{i w tau(m)} by rotation from m = 0 (41 steps: round-off 1e-14).
      std::vector<Complex> phase(lags);
      phase[0] = std::exp(Complex(0, w * tau(0)));
      const Complex rot = std::exp(Complex(0, w * dt));
      for (int m = 1; m < lags; ++m) phase[m] = phase[m - 1] * rot;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double shift = v.delays[i] - v.delays[j];
          const Complex s = f(i) * std::conj(f(j)) - kt(i) * kt(j) * std::exp(Complex(0, -w * shift)) / (w * w + a_tail * a_tail);
          for (int m = 0; m < lags; ++m)
            ref[(i * n + j) * lags + m] += weight * step * (s * phase[m]).real() / M_PI;
        }
    }
    double worst = 0, largest = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const std::vector<double> lib = cov.at(i, j, offset, -20, 20);
        ASSERT_EQ(static_cast<int>(lib.size()), lags);
        for (int m = 0; m < lags; ++m) {
          worst = std::max(worst, std::abs(lib[m] - ref[(i * n + j) * lags + m]));
          largest = std::max(largest, std::abs(ref[(i * n + j) * lags + m]));
        }
        if (i == 0 && j == n - 1)
          std::printf("%d axle(s): cov(F_0(t + tau), F_%d(t)) at tau = %.3f s: state space %.6g, spectrum %.6g\n", n,
                      j, offset, lib[20], ref[(i * n + j) * lags + 20]);
      }
    std::printf("%d axle(s): covariances within %.2e of the largest (%.4g)\n", n, worst / largest, largest);
    EXPECT_LT(worst, 1e-4 * largest);
  }
}

}  // namespace
}  // namespace brvean
