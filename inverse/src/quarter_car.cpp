// The quarter car of the vehicle prior: state x = (z_s - z_u, z_u - z_r,
// v_s, v_u) (body mass 1, axle mass mu), input the road's white vertical
// velocity w: dx/dt = F x + l w, l = (0, -1, 0, 0). The tyre force is
// k_t (z_u - z_r), so its autocovariance is k_t^2 [exp(F tau) P]_22, P the
// stationary covariance (F P + P F^T + l l^T = 0, solved as a 16 x 16
// linear system), propagated by the exact transition exp(F dt).
#include "quarter_car.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace brvean {
namespace identification {
namespace {

using Matrix4 = Eigen::Matrix4d;

// exp(a) by scaling and squaring of a 12-term Taylor series (|a| / 2^s <=
// 0.05: the truncation is below 1e-19 of 1).
Matrix4 Exponential(const Matrix4& a) {
  int s = 0;
  double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.05) norm /= 2, ++s;
  const Matrix4 b = a / std::ldexp(1.0, s);
  Matrix4 term = Matrix4::Identity(), sum = Matrix4::Identity();
  for (int k = 1; k <= 12; ++k) {
    term = term * b / k;
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

}  // namespace

QuarterCarCorrelation::QuarterCarCorrelation(const QuarterCarSpectrum& car, double dt) : dt_(dt) {
  const double mu = car.mass_ratio, ks = std::pow(2 * M_PI * car.body_hz, 2);
  const double kt = mu * std::pow(2 * M_PI * car.hop_hz, 2) - ks, cs = 2 * car.damping * std::sqrt(ks);
  if (!(mu > 0) || !(ks > 0) || !(kt > 0) || !(cs > 0) || !(dt > 0)) return;
  f_ << 0, 0, 1, -1,                     // d(z_s - z_u)/dt
      0, 0, 0, 1,                        // d(z_u - z_r)/dt (+ the road's -w)
      -ks, 0, -cs, cs,                   // body
      ks / mu, -kt / mu, cs / mu, -cs / mu;  // axle
  // vec(F P + P F^T) = (I kron F + F kron I) vec(P), column-major vec: the
  // block (i, j) is F(i, j) I + delta_ij F.
  Eigen::Matrix<double, 16, 16> lyap;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      lyap.block<4, 4>(4 * i, 4 * j) = f_(i, j) * Matrix4::Identity() + (i == j ? f_ : Matrix4::Zero().eval());
  Eigen::Matrix<double, 16, 1> rhs = Eigen::Matrix<double, 16, 1>::Zero();
  rhs(1 * 4 + 1) = -1.0;  // -vec(l l^T): only (2, 2)
  const Eigen::Matrix<double, 16, 1> p = lyap.fullPivLu().solve(rhs);
  cov_ = Eigen::Map<const Matrix4>(p.data());
  if (!(cov_(1, 1) > 0) || !cov_.allFinite()) return;
  cov_ /= cov_(1, 1);
  step_ = Exponential(f_ * dt);
  valid_ = true;
}

std::vector<double> QuarterCarCorrelation::sequence(double r, int count) const {
  std::vector<double> out(std::max(count, 0));
  Matrix4 c = r > 0 ? Matrix4(Exponential(f_ * r) * cov_) : cov_;
  for (int q = 0; q < count; ++q) {
    out[q] = c(1, 1);
    c = step_ * c;
  }
  return out;
}

// offset + m dt = (q0 + m) dt + r0 with q0 = floor(offset / dt), 0 <= r0 <
// dt: for m >= -q0 the lag is q0 + m steps and r0; below, its magnitude is
// (-m - q0 - 1) steps and dt - r0 (or -m - q0 steps when r0 = 0).
std::vector<double> QuarterCarCorrelation::at(double offset, int m_lo, int m_hi) const {
  const double q0d = std::floor(offset / dt_);
  const int q0 = static_cast<int>(q0d);
  const double r0 = std::max(0.0, offset - q0d * dt_);
  const int pos_count = std::max(m_hi + q0 + 1, r0 > 0 ? 0 : -m_lo - q0 + 1);
  const std::vector<double> pos = sequence(r0, pos_count);
  const std::vector<double> neg = r0 > 0 ? sequence(dt_ - r0, -m_lo - q0) : std::vector<double>();
  std::vector<double> out;
  out.reserve(m_hi - m_lo + 1);
  for (int m = m_lo; m <= m_hi; ++m)
    out.push_back(m >= -q0 ? pos[q0 + m] : r0 > 0 ? neg[-m - q0 - 1] : pos[-m - q0]);
  return out;
}

}  // namespace identification

std::vector<double> QuarterCarForceAutocorrelation(const QuarterCarSpectrum& car, double dt, int lags) {
  const identification::QuarterCarCorrelation c(car, dt);
  if (!c.valid() || lags < 1) return {};
  return c.at(0.0, 0, lags - 1);
}

}  // namespace brvean
