// Bilinear hysteretic tire-suspension unit. See hysteretic_spring.h.
#include "brvean/hysteretic_spring.h"

#include <cmath>

#include "brvean/errors.h"

namespace brvean {

TireSuspensionUnit::TireSuspensionUnit(double kt, double ks, double mu, double p_st)
    : k_t_(kt), k_ts_(kt * ks / (kt + ks)), mu_(mu), p_st_(p_st), f_(0.0), p_(p_st) {
  BRVEAN_CHECK(kt > 0 && ks > 0 && p_st >= 0 && mu >= 0, "bad tire-suspension parameters");
}

double TireSuspensionUnit::path_force(double f, double* slope) const {
  if (mu_ == 0.0) {  // linear series spring through (0, P_st)
    *slope = k_ts_;
    return p_st_ + k_ts_ * f;
  }
  // Eqs. (26)-(27): intersections of the k_t line through (f_t, P_t) with the
  // upper and lower skeleton lines.
  const double c = k_t_ * f_ - p_;
  const double f_u = (c + p_st_ * (1 + mu_ * (1 - k_ts_ / k_t_))) / (k_t_ - k_ts_);
  const double f_l = (c + p_st_ * (1 - mu_ * (1 - k_ts_ / k_t_))) / (k_t_ - k_ts_);
  if (f > f_u) {  // Eq. (29)
    *slope = k_ts_;
    return p_ + k_t_ * (f_u - f_) + k_ts_ * (f - f_u);
  }
  if (f < f_l) {  // Eq. (30)
    *slope = k_ts_;
    return p_ + k_t_ * (f_l - f_) + k_ts_ * (f - f_l);
  }
  *slope = k_t_;  // Eq. (28)
  return p_ + k_t_ * (f - f_);
}

TireSuspensionUnit::Branch TireSuspensionUnit::branch(double f) const {
  double slope = 0;
  const double p = path_force(f, &slope);
  if (p >= 0) return mu_ > 0 && slope == k_t_ ? Branch::kStick : Branch::kSkeleton;
  if (p_ <= 0) return Branch::kAirborne;
  if (mu_ == 0.0) return Branch::kLiftOffSkeleton;
  // Unloading from (f_, p_) follows k_t down to the lower skeleton line at
  // f_l (Eq. 27); the wheel lifts off on the k_t line if it reaches P = 0
  // before f_l.
  const double c = k_t_ * f_ - p_;
  const double f_l = (c + p_st_ * (1 - mu_ * (1 - k_ts_ / k_t_))) / (k_t_ - k_ts_);
  return p_ + k_t_ * (f_l - f_) < 0 ? Branch::kLiftOffStick : Branch::kLiftOffSkeleton;
}

TireSuspensionUnit::Trial TireSuspensionUnit::trial(double f) const {
  Trial t;
  t.force = path_force(f, &t.slope);
  if (t.force < 0) {
    t.force = 0;
    t.slope = 0;
    t.airborne = true;
  }
  return t;
}

void TireSuspensionUnit::commit(double f) {
  double slope = 0;
  const double p = path_force(f, &slope);
  if (p >= 0) {
    f_ = f;
    p_ = p;
    return;
  }
  // Airborne: commit the point where the path reached P = 0. The path is
  // monotone in f, so bisection on [f, f_] (or the committed f if already 0).
  double lo = f, hi = f_;
  if (p_ <= 0) return;  // already at the lift-off point
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (1 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (path_force(mid, &slope) < 0 ? lo : hi) = mid;
  }
  f_ = hi;
  p_ = 0.0;
}

DampedTireSuspensionUnit::DampedTireSuspensionUnit(double kt, double ks, double mu, double p_st, double ct,
                                                   double cs, double dt)
    : k_t_(kt), k_s_(ks), friction_(mu * p_st), p_st_(p_st), c_t_(ct), c_s_(cs), lambda_(2 / dt), p_(p_st) {
  BRVEAN_CHECK(kt > 0 && ks > 0 && p_st >= 0 && mu >= 0 && ct >= 0 && cs >= 0 && dt > 0,
               "bad damped tire-suspension parameters");
}

// g = k_t f + c_t f' drives the tire. Stick: d_s, d_s' = committed, 0, so
// P = P_st + g - k_t d_s0. Slip with the friction at s F: d_s' = lambda
// (d_s - d_s0) - d_s0' (trapezoidal) in the tire and suspension laws gives
// d_s = (g - (c_t + c_s) b - s F) / (k_t + k_s + (c_t + c_s) lambda),
// b = -lambda d_s0 - d_s0', and P from the suspension law.
DampedTireSuspensionUnit::State DampedTireSuspensionUnit::evaluate(double f, double rate) const {
  const double g = k_t_ * f + c_t_ * rate;
  State st{p_st_ + g - k_t_ * ds_, 1.0, ds_, 0.0, false};
  const double held = st.force - p_st_ - k_s_ * ds_;  // what the friction device must carry
  if (!(friction_ > 0 && std::abs(held) <= friction_)) {
    const double s = held >= 0 ? 1.0 : -1.0, b = -lambda_ * ds_ - ds_rate_;
    const double den = k_t_ + k_s_ + (c_t_ + c_s_) * lambda_;
    const double ds = (g - (c_t_ + c_s_) * b - s * friction_) / den;
    const double ds_rate = lambda_ * ds + b;
    // A slip against its friction force is no slip (the device holds).
    if (friction_ == 0 || s * ds_rate >= 0) {
      st = {p_st_ + k_s_ * ds + s * friction_ + c_s_ * ds_rate, (k_s_ + c_s_ * lambda_) / den, ds, ds_rate, false};
    }
  }
  if (st.force < 0) st = {0.0, 0.0, ds_, 0.0, true};
  return st;
}

DampedTireSuspensionUnit::Trial DampedTireSuspensionUnit::trial(double z, double u) const {
  const State st = evaluate(z - u, alpha_ + kappa_z_ * z - kappa_u_ * u);
  return {st.force, st.dp_dg * (k_t_ + c_t_ * kappa_z_), -st.dp_dg * (k_t_ + c_t_ * kappa_u_), st.airborne};
}

void DampedTireSuspensionUnit::commit(double z, double u) {
  const State st = evaluate(z - u, alpha_ + kappa_z_ * z - kappa_u_ * u);
  f_ = z - u;
  p_ = st.force;
  ds_ = st.ds;
  ds_rate_ = st.ds_rate;
}

}  // namespace brvean
