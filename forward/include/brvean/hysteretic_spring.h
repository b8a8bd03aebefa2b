// Tire-suspension unit of one wheel: the bilinear hysteretic model of
// Veletsos & Huang (1970) used by the seed paper (Eqs. 1-5, 25-30).
//
// The tire (k_t) is in series with the leaf suspension (k_s) and its
// interleaf friction device. While the friction holds, only the tire deforms
// (slope k_t); once it slips, both springs act in series,
// k_ts = k_t k_s / (k_t + k_s), along the skeleton lines
//   upper (Eq. 4): P = k_ts f + P_st (1 + mu (1 - k_ts/k_t)),
//   lower (Eq. 5): P = k_ts f + P_st (1 - mu (1 - k_ts/k_t)),
// with limiting friction F = mu P_st (Eq. 3). The step rule (Eqs. 26-30): from
// the committed point (f_t, P_t), a line of slope k_t meets the skeleton lines
// at f_u (Eq. 26) and f_l (Eq. 27); a trial deformation f inside [f_l, f_u]
// moves along k_t (Eq. 28), beyond them along k_ts (Eqs. 29, 30).
// f is the unit's compression from static equilibrium (Eq. 1: f = z - r - b,
// downward positive) and P the compressive contact force (P = P_st at f = 0).
//
// Lift-off: the contact force cannot become tensile. If a trial path would
// cross P = 0, the wheel leaves the road: the force is zero and the unit is
// committed at the point where its path reached P = 0, so contact resumes
// when the deformation returns there. With mu = 0 the unit is a linear
// series spring k_ts.
#pragma once

namespace brvean {

class TireSuspensionUnit {
 public:
  TireSuspensionUnit() = default;
  TireSuspensionUnit(double tire_stiffness, double suspension_stiffness, double friction,
                     double static_force);

  struct Trial {
    double force = 0.0;     // N, >= 0
    double slope = 0.0;     // dP/df at the trial point (0 when airborne)
    bool airborne = false;
  };
  // Force for a trial deformation from the committed state (does not commit).
  Trial trial(double deformation) const;
  void commit(double deformation);
  // Which part of the bilinear law a trial deformation lands on, from the
  // committed state (for the tangent-linear model of the coupled run):
  //   kStick     on the k_t line through the committed point: dP = dP_t + k_t (df - df_t)
  //   kSkeleton  on a skeleton line (or mu = 0): dP = k_ts df, no memory
  //   kAirborne  off the road and already was: P = 0, committed point kept
  //   kLiftOffStick / kLiftOffSkeleton  leaves the road in this step, the
  //     path reaching P = 0 on the k_t line (committed point moves by
  //     -dP_t / k_t) or on a skeleton line (fixed point).
  enum class Branch { kStick, kSkeleton, kAirborne, kLiftOffStick, kLiftOffSkeleton };
  Branch branch(double deformation) const;

  double deformation() const { return f_; }
  double force() const { return p_; }
  double series_stiffness() const { return k_ts_; }
  double tire_stiffness() const { return k_t_; }
  double static_force() const { return p_st_; }
  // Skeleton lines (Eqs. 4 and 5).
  double upper(double f) const { return k_ts_ * f + p_st_ * (1 + mu_ * (1 - k_ts_ / k_t_)); }
  double lower(double f) const { return k_ts_ * f + p_st_ * (1 - mu_ * (1 - k_ts_ / k_t_)); }

 private:
  // Unclamped force along the bilinear path from the committed state.
  double path_force(double f, double* slope) const;
  double k_t_ = 0.0, k_ts_ = 0.0, mu_ = 0.0, p_st_ = 0.0;
  double f_ = 0.0, p_ = 0.0;  // committed state
};

}  // namespace brvean
