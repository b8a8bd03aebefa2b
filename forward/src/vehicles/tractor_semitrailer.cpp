// The tractor-semitrailer: two rigid bodies joined at the kingpin, in
// reduced coordinates q = (Z_t, theta_t, phi, theta_s): the tractor's
// bounce and pitch at its centre of gravity, the common roll, the trailer's
// pitch. See rigid_truck.h and docs/vehicle.md.
#include <cmath>

#include "brvean/errors.h"
#include "brvean/rigid_truck.h"

namespace brvean {

TractorSemitrailerVehicle::TractorSemitrailerVehicle(const VehicleConfig& config, const BridgeConfig& bridge,
                                                     const NewmarkParameters& nm) {
  const TractorSemitrailerParameters* ts = config.get<TractorSemitrailerParameters>();
  BRVEAN_CHECK(ts != nullptr, "a tractor-semitrailer needs TractorSemitrailerParameters");
  const RigidTruckParameters &tr = ts->tractor, &sm = ts->trailer;
  const size_t nt = tr.axle_mass.size(), ns = sm.axle_mass.size();
  BRVEAN_CHECK(nt >= 2 && ns >= 1 && nt + ns <= static_cast<size_t>(kMaxAxles), "tractor-semitrailer axle count");
  const double xk = ts->kingpin;
  // Statics (the stated axle loads are the weighbridge's). The
  // tractor's axles carry its body (m_t) and the kingpin load K; the
  // trailer's carry the rest of the trailer body (m_s - K):
  //   K = sum_tractor (axle - unsprung) - m_t,  m_s = sum_trailer (axle - unsprung) + K,
  //   x_t = (sum_tractor share x - K x_k) / m_t,  x_s = (sum_trailer share x + K x_k) / m_s.
  double share_t = 0, moment_t = 0, share_s = 0, moment_s = 0, axles_t = 0, axles_s = 0;
  for (size_t k = 0; k < nt; ++k) {
    share_t += tr.axle_mass[k] - tr.unsprung_mass[k];
    moment_t += (tr.axle_mass[k] - tr.unsprung_mass[k]) * tr.axle_offsets[k];
    axles_t += tr.axle_mass[k];
  }
  for (size_t k = 0; k < ns; ++k) {
    share_s += sm.axle_mass[k] - sm.unsprung_mass[k];
    moment_s += (sm.axle_mass[k] - sm.unsprung_mass[k]) * sm.axle_offsets[k];
    axles_s += sm.axle_mass[k];
  }
  m_tractor_ = tr.body_mass.value_or(kDefaultTractorShare * share_t);
  const double k_mass = share_t - m_tractor_;
  BRVEAN_CHECK(m_tractor_ > 0 && k_mass > 0, "tractor body mass must leave a positive kingpin load");
  kingpin_load_ = k_mass * kGravity;
  m_trailer_ = share_s + k_mass;
  x_tractor_ = (moment_t - k_mass * xk) / m_tractor_;
  x_trailer_ = (moment_s + k_mass * xk) / m_trailer_;
  // Radii of gyration about each body's CG; defaults as for the rigid truck
  // (rigid_truck.cpp), the trailer's "wheelbase" from the kingpin to its
  // last axle.
  const double sqrt12 = std::sqrt(12.0);
  const double rp_t = tr.radius_of_gyration_pitch.value_or(1.2 * tr.axle_offsets.back() / sqrt12);
  const double rr_t = tr.radius_of_gyration_roll.value_or(std::sqrt(2.0) * 1.1 * tr.track_width / sqrt12);
  const double rp_s = sm.radius_of_gyration_pitch.value_or(1.2 * (sm.axle_offsets.back() - xk) / sqrt12);
  const double rr_s = sm.radius_of_gyration_roll.value_or(std::sqrt(2.0) * 1.1 * sm.track_width / sqrt12);
  // Kinematics: a tractor point x behind the front axle, s right of the
  // centreline: z = Z_t + (x_t - x) theta_t + s phi; the kingpin
  // z_k = Z_t + (x_t - x_k) theta_t; a trailer point z = z_k + (x_k - x) theta_s + s phi.
  const double dk = x_tractor_ - xk;
  n_ = static_cast<int>(2 * (nt + ns));
  a_.resize(n_, 4);
  p_static_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const bool tractor = static_cast<size_t>(i / 2) < nt;
    const size_t axle = tractor ? i / 2 : i / 2 - nt;
    const RigidTruckParameters& body = tractor ? tr : sm;
    const double x = body.axle_offsets[axle], s = (i % 2 == 0 ? -0.5 : 0.5) * body.track_width;
    if (tractor)
      a_.row(i) << 1.0, x_tractor_ - x, s, 0.0;
    else
      a_.row(i) << 1.0, dk, s, xk - x;
    p_static_(i) = body.axle_mass[axle] * kGravity / 2;
    add_wheel(config, bridge, i / 2 + 1, x, s, p_static_(i));
    add_unit(body, axle, p_static_(i), nm.dt);
  }
  // Mass matrix: M_q = sum_bodies T_b' diag(m, m r_p^2, m r_r^2) T_b + the
  // axle masses at the nodes, with T_b the body's (bounce, pitch, roll) at
  // its CG as a function of q.
  Eigen::Matrix<double, 3, 4> t_t, t_s;
  t_t << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0;
  t_s << 1, dk, 0, xk - x_trailer_, 0, 0, 0, 1, 0, 0, 1, 0;
  const Eigen::Vector3d d_t(m_tractor_, m_tractor_ * rp_t * rp_t, m_tractor_ * rr_t * rr_t);
  const Eigen::Vector3d d_s(m_trailer_, m_trailer_ * rp_s * rp_s, m_trailer_ * rr_s * rr_s);
  mass_ = t_t.transpose() * d_t.asDiagonal() * t_t + t_s.transpose() * d_s.asDiagonal() * t_s;
  for (int i = 0; i < n_; ++i) {
    const bool tractor = static_cast<size_t>(i / 2) < nt;
    const double mu = (tractor ? tr.unsprung_mass[i / 2] : sm.unsprung_mass[i / 2 - nt]) / 2;
    mass_ += mu * a_.row(i).transpose() * a_.row(i);
  }
  // Braking or accelerating with every axle braking in proportion to its
  // static load (an assumption: an ideal brake distribution): the traction
  // m_axle a at the road, the trailer's push K a / g at the kingpin
  // (kingpin_height), each body's inertia at its CG (cg_height). Moments
  // about each body's CG (a forward force F at height h: F (h - h_cg)):
  //   tractor  -a h_t sum_tractor m_axle - K a (h_k - h_t)
  //   trailer  -a h_s sum_trailer m_axle + K a (h_k - h_s)
  // (with one body: -M a h, the rigid truck's).
  const double hk = ts->kingpin_height, ht = tr.cg_height, hs = sm.cg_height;
  accel_force_ << 0.0, -ht * axles_t - k_mass * (hk - ht), 0.0, -hs * axles_s + k_mass * (hk - hs);
  axle_hop_ = config.axle_hop;
  finish(nm);
}

}  // namespace brvean
