// The rigid-body vehicle's tyre-force covariances (rigid_vehicle.h).
//
// States, n axles, b = 2 body freedoms (bounce z, pitch theta; b = 1 and no
// pitch for one axle): x = (z, theta, z_u,a; v_z / wh, v_theta / wh, v_u,a /
// wh; z_r,a), the velocities over wh so that F's entries are of the order of
// the frequencies (its exponentials then need few squarings).
//   suspension force S_a = k_a (z + theta x_a - z_u,a) + c_a (v_z + v_theta x_a - v_u,a)
//   M v_z' = -sum S_a, I v_theta' = -sum x_a S_a,
//   mu s_a v_u,a' = S_a - kt_a (z_u,a - z_r,a), z_r,a' = -a_r z_r,a + w_a,
//   the output F_a = kt_a (z_u,a - z_r,a).
#include "rigid_vehicle.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace brvean {
namespace identification {
namespace {

using Dense = Eigen::MatrixXd;

// Solves F X + X F^T + B = 0 for each B in `rhs` (F stable), by one complex
// Schur decomposition F = U T U^* (Bartels-Stewart): with Y = U^* X conj(U),
// T Y + Y T^T = -U^* B conj(U), T upper triangular, solved from the last
// row and column back; X = U Y U^T (real: its imaginary part is round-off).
std::vector<Dense> Sylvester(const Dense& f, const std::vector<Dense>& rhs) {
  using Complex = Eigen::MatrixXcd;
  const Eigen::ComplexSchur<Dense> schur(f);
  const Complex& t = schur.matrixT();
  const Complex& u = schur.matrixU();
  const int d = static_cast<int>(f.rows());
  std::vector<Dense> out;
  for (const Dense& b : rhs) {
    Complex y = -(u.adjoint() * b.cast<std::complex<double>>() * u.conjugate());
    for (int p = d - 1; p >= 0; --p)
      for (int q = d - 1; q >= 0; --q) {
        std::complex<double> s = y(p, q);
        for (int r = p + 1; r < d; ++r) s -= t(p, r) * y(r, q);
        for (int r = q + 1; r < d; ++r) s -= y(p, r) * t(q, r);
        y(p, q) = s / (t(p, p) + t(q, q));
      }
    out.push_back((u * y * u.transpose()).real());
  }
  return out;
}

}  // namespace

RigidVehicleCovariance::RigidVehicleCovariance(const QuarterCarSpectrum& car, double pitch_ratio,
                                               const std::vector<double>& delays, const std::vector<double>& shares,
                                               double dt)
    : n_(static_cast<int>(delays.size())), delays_(delays), dt_(dt) {
  const int n = n_;
  if (n < 1 || shares.size() != delays.size() || !(dt > 0)) return;
  const double wb = 2 * M_PI * car.body_hz, wh = 2 * M_PI * car.hop_hz, mu = car.mass_ratio, zeta = car.damping;
  if (!(wb > 0) || !(mu * wh * wh > wb * wb) || !(zeta > 0) || !(mu > 0) || !std::isfinite(wh)) return;
  double mass = 0, moment = 0;
  for (int a = 0; a < n; ++a) {
    if (!(shares[a] > 0) || !std::isfinite(delays[a])) return;
    mass += shares[a];
    moment += shares[a] * delays[a];
  }
  // Positions along the body in time units (delay behind the centre of
  // gravity): the pitch inertia is set relative to their spread, so their
  // unit cancels.
  std::vector<double> x(n);
  double spread = 0;
  for (int a = 0; a < n; ++a) x[a] = delays[a] - moment / mass, spread += shares[a] * x[a] * x[a];
  const int b = n >= 2 && spread > 0 ? 2 : 1;
  if (b == 2 && !(pitch_ratio > 0)) return;
  const double inertia = b == 2 ? spread / (pitch_ratio * pitch_ratio) : 1.0;
  // States: the mechanical freedoms' positions [0, mech), their velocities
  // over wh [mech, 2 mech), the road under each axle [2 mech, 2 mech + n).
  const int mech = b + n, d = 2 * mech + n;
  auto zu = [&](int a) { return b + a; };
  auto zr = [&](int a) { return 2 * mech + a; };
  // Deflection of suspension a = g_a . q, q the mechanical positions.
  Dense g = Dense::Zero(n, mech);
  for (int a = 0; a < n; ++a) {
    g(a, 0) = 1;
    if (b == 2) g(a, 1) = x[a];
    g(a, zu(a)) = -1;
  }
  Eigen::VectorXd ks(n), cs(n), kt(n), minv(mech);
  minv(0) = 1 / mass;
  if (b == 2) minv(1) = 1 / inertia;
  for (int a = 0; a < n; ++a) {
    ks(a) = shares[a] * wb * wb;
    cs(a) = 2 * zeta * wb * shares[a];
    kt(a) = mu * shares[a] * wh * wh - ks(a);
    minv(zu(a)) = 1 / (mu * shares[a]);
  }
  // Forces on the freedoms: -g^T (ks g q + cs g v), and on axle a its tyre's
  // -kt_a (z_u,a - z_r,a).
  Dense stiff = -g.transpose() * ks.asDiagonal() * g;
  const Dense damp = -g.transpose() * cs.asDiagonal() * g;
  for (int a = 0; a < n; ++a) stiff(zu(a), zu(a)) -= kt(a);
  f_ = Dense::Zero(d, d);
  f_.block(0, mech, mech, mech) = wh * Dense::Identity(mech, mech);  // position' = (v / wh) wh
  f_.block(mech, 0, mech, mech) = minv.asDiagonal() * stiff / wh;
  f_.block(mech, mech, mech, mech) = minv.asDiagonal() * damp;
  const double corner = 2 * M_PI * kRoadCornerHz;
  for (int a = 0; a < n; ++a) {
    f_(mech + zu(a), zr(a)) = minv(zu(a)) * kt(a) / wh;
    f_(zr(a), zr(a)) = -corner;
  }
  c_ = Dense::Zero(d, n);
  for (int a = 0; a < n; ++a) c_(zu(a), a) = kt(a), c_(zr(a), a) = -kt(a);
  std::vector<Dense> rhs;
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l) {
      Dense bb = Dense::Zero(d, d);
      bb(zr(k), zr(l)) = 1.0;
      rhs.push_back(bb);
    }
  const std::vector<Dense> xs = Sylvester(f_, rhs);
  for (const Dense& xkl : xs) {
    if (!xkl.allFinite()) return;
    xc_.push_back(xkl * c_);
  }
  for (int a = 0; a < n; ++a)
    if (!(xc_[a * n + a].col(a).dot(c_.col(a)) > 0)) return;
  step_ = (f_ * dt).exp();
  if (!step_.allFinite()) return;
  valid_ = true;
}

constexpr long long kFractions = 1LL << 30;

const Eigen::MatrixXd& RigidVehicleCovariance::table(int kl, long long frac, int count) const {
  Table* t = nullptr;
  for (Table& e : tables_)
    if (e.kl == kl && e.frac == frac) t = &e;
  if (!t) {
    tables_.push_back({kl, frac, Eigen::MatrixXd(n_ * n_, 0), xc_[kl]});
    t = &tables_.back();
    const double r = dt_ * static_cast<double>(frac) / static_cast<double>(kFractions);
    if (frac > 0) t->next = (f_ * r).exp() * t->next;
  }
  const int have = static_cast<int>(t->values.cols());
  if (have < count) {
    t->values.conservativeResize(Eigen::NoChange, count);
    for (int q = have; q < count; ++q) {
      const Eigen::MatrixXd h = c_.transpose() * t->next;  // H(i, j)
      for (int i = 0; i < n_; ++i)
        for (int j = 0; j < n_; ++j) t->values(i * n_ + j, q) = h(i, j);
      t->next = step_ * t->next;
    }
  }
  return t->values;
}

// For each k, l: u = offset + tau_l - tau_k + m dt = (q0 + m) dt + r0, 0 <=
// r0 < dt (r0 on the grid of dt / 2^30). For m >= -q0, H_kl(u)_ij = c_i^T
// exp(F u) X_kl c_j; below, H_lk(-u)_ji with -u = (-m - q0 - 1) dt + (dt -
// r0) (or (-m - q0) dt when r0 = 0), its lags increasing as m decreases.
std::vector<double> RigidVehicleCovariance::at(int i, int j, double offset, int m_lo, int m_hi) const {
  const int count = m_hi - m_lo + 1;
  std::vector<double> out(std::max(count, 0), 0.0);
  if (count <= 0) return out;
  for (int k = 0; k < n_; ++k)
    for (int l = 0; l < n_; ++l) {
      const double u0 = (offset + delays_[l] - delays_[k]) / dt_;
      long long q0 = static_cast<long long>(std::floor(u0));
      long long frac = std::llround((u0 - static_cast<double>(q0)) * static_cast<double>(kFractions));
      if (frac >= kFractions) frac -= kFractions, ++q0;
      const int m_pos = static_cast<int>(std::max<long long>(m_lo, -q0));
      if (m_pos <= m_hi) {
        const int first = static_cast<int>(q0 + m_pos);
        const Eigen::MatrixXd& t = table(k * n_ + l, frac, first + m_hi - m_pos + 1);
        for (int m = m_pos; m <= m_hi; ++m) out[m - m_lo] += t(i * n_ + j, first + m - m_pos);
      }
      const int m_neg = static_cast<int>(std::min<long long>(m_hi, -q0 - 1));
      if (m_neg < m_lo) continue;
      // q' = -m - q0 - 1 with the fraction 2^30 - frac, or -m - q0 with 0.
      const long long back = frac > 0 ? kFractions - frac : 0;
      auto q_of = [&](int m) { return static_cast<int>(frac > 0 ? -m - q0 - 1 : -m - q0); };
      const Eigen::MatrixXd& t = table(l * n_ + k, back, q_of(m_lo) + 1);
      for (int m = m_lo; m <= m_neg; ++m) out[m - m_lo] += t(j * n_ + i, q_of(m));
    }
  return out;
}

}  // namespace identification
}  // namespace brvean

namespace brvean {

// The rigid-body vehicle with one axle (share 1) is the quarter car.
std::vector<double> QuarterCarForceAutocorrelation(const QuarterCarSpectrum& car, double dt, int lags) {
  const identification::RigidVehicleCovariance g(car, 1.0, {0.0}, {1.0}, dt);
  if (!g.valid() || lags < 1) return {};
  std::vector<double> r = g.at(0, 0, 0.0, 0, lags - 1);
  const double r0 = r[0];
  for (double& v : r) v /= r0;
  return r;
}

}  // namespace brvean
