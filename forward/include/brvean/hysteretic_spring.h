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

// The unit with viscous dampers beside the tire spring (c_t) and beside the
// suspension (c_s; in parallel with the spring and its friction device):
//   tire        P = P_st + k_t d_t + c_t d_t'
//   suspension  P = P_st + k_s d_s + F + c_s d_s',  |F| <= mu P_st, d_s' = 0 while F holds
// with f = d_t + d_s the compression from static equilibrium: the junction
// between tire and suspension is massless, so the suspension deformation d_s
// is a state of its own (docs/vehicle.md). In a step the caller gives the
// unit's rate as an affine function of the trial node and contact
// displacements, f' = alpha + kappa_z z - kappa_u u (begin_step), from the
// vehicle's Newmark rates and the road's exact rate; d_s' follows the
// trapezoidal rule while the suspension slips and is 0 while it sticks (so a
// stick phase never rings). With c_t = c_s = 0 this is TireSuspensionUnit's
// law (apart from the lift-off rule; the vehicles use that unit then). Off the road (P would be < 0) the force is 0 and the
// suspension's state is held (d_s' = 0) until contact resumes.
class DampedTireSuspensionUnit {
 public:
  DampedTireSuspensionUnit() = default;
  DampedTireSuspensionUnit(double tire_stiffness, double suspension_stiffness, double friction, double static_force,
                           double tire_damping, double suspension_damping, double dt);
  // The compression rate's dependence on this step's trial values.
  void begin_step(double alpha, double kappa_z, double kappa_u) {
    alpha_ = alpha;
    kappa_z_ = kappa_z;
    kappa_u_ = kappa_u;
  }
  struct Trial {
    double force = 0.0;    // N, >= 0
    double d_node = 0.0;   // dP/dz
    double d_contact = 0.0;  // dP/du
    bool airborne = false;
  };
  Trial trial(double node, double contact) const;
  void commit(double node, double contact);
  double force() const { return p_; }
  double deformation() const { return f_; }
  double suspension_deformation() const { return ds_; }
  // Elastic energy of the two springs about static equilibrium.
  double energy() const { return 0.5 * k_t_ * (f_ - ds_) * (f_ - ds_) + 0.5 * k_s_ * ds_ * ds_; }

 private:
  struct State {
    double force, dp_dg, ds, ds_rate;
    bool airborne;
  };
  State evaluate(double f, double rate) const;
  double k_t_ = 0, k_s_ = 0, friction_ = 0, p_st_ = 0, c_t_ = 0, c_s_ = 0, lambda_ = 0;
  double alpha_ = 0, kappa_z_ = 0, kappa_u_ = 0;
  double f_ = 0, p_ = 0, ds_ = 0, ds_rate_ = 0;  // committed
};

}  // namespace brvean
