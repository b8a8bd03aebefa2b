// Axle kinematics from the record (identification.estimate): speed, axle
// spacings and arrival time by influence-line least squares with the axle
// weights projected out (variable projection), a coarse grid then
// Nelder-Mead. See force_identification.h.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/validation.h"
#include "identification.h"
#include "nelder_mead.h"

namespace brvean {
namespace {

using identification::NelderMead;
using identification::StaticAxleResponse;

// The fit's objective: the weighted residual norm of the record against the
// static influence-line model of the vehicle's axles at a trial speed v,
// arrival time t_front (front axle at x = 0) and axle offsets, the weights
// solved for (least squares) at every trial.
class KinematicsObjective {
 public:
  KinematicsObjective(const Config& config, const MeasuredRecord& record, const std::vector<AxleLine>& axles)
      : extent_(config.bridge.extent()), prepared_(PrepareBridge(config)), lines_(*prepared_, record) {
    nc_ = lines_.channels();
    set_axles(axles);
    // The record, weighted by channel, thinned to at most ~4000 samples (the
    // static response is smooth; the fit needs its shape, not every sample).
    const int nr = static_cast<int>(record.time.size());
    const int stride = std::max(1, nr / 4000);
    weight_ = identification::ChannelWeights(record);
    for (int k = 0; k < nr; k += stride) {
      t_.push_back(record.time[k]);
      yk_.push_back(record.values.row(k).transpose().cwiseProduct(weight_));
      yy_ += yk_.back().squaredNorm();
    }
  }

  // The axles (their wheel lines: a trial lateral position) whose lines the
  // objective uses: tabulated on a fine grid (exact at the grid points,
  // linear in between), IL[a](j, c) for a unit axle load at x_j.
  void set_axles(const std::vector<AxleLine>& axles) {
    na_ = static_cast<int>(axles.size());
    const double span = extent_.length();
    dx_ = span / kGrid;
    il_.assign(na_, Matrix::Zero(kGrid + 1, nc_));
    Vector line(nc_);
    for (int a = 0; a < na_; ++a)
      for (int j = 0; j <= kGrid; ++j) {
        line.setZero();
        lines_.add(axles[a], std::min(j * dx_, span), line);
        il_[a].row(j) = line.transpose();
      }
    ata_.resize(na_, na_);
    atb_.resize(na_);
    row_.resize(nc_, na_);
  }
  // Weighted samples in the fit (thinned record x channels).
  int equations() const { return static_cast<int>(t_.size()) * nc_; }

  double operator()(double v, double t_front, const std::vector<double>& offsets) {
    return fit(v, t_front, offsets, nullptr);
  }

  // The weighted residual at the best weights, samples x channels (the
  // thinned record's samples), and the samples' times.
  Matrix residual_series(double v, double t_front, const std::vector<double>& offsets) {
    Vector w;
    fit(v, t_front, offsets, &w);
    const Trajectory trajectory(v, t_front, 0.0);
    Matrix r(static_cast<int>(t_.size()), nc_);
    for (size_t k = 0; k < t_.size(); ++k) {
      const bool on = fill_row(trajectory, t_[k], offsets);
      r.row(static_cast<int>(k)) = (on ? Vector(yk_[k] - row_ * w) : yk_[k]).transpose();
    }
    return r;
  }
  const std::vector<double>& times() const { return t_; }

 private:
  // row_ <- the weighted axle lines at time t (columns of axles off the deck 0);
  // false when no axle is on it.
  bool fill_row(const Trajectory& trajectory, double t, const std::vector<double>& offsets) {
    bool any = false;
    for (int a = 0; a < na_; ++a) {
      const double x = trajectory.axle(t, offsets[a]);
      if (!extent_.on_deck(x)) {
        row_.col(a).setZero();
        continue;
      }
      const double u = x / dx_;
      const int j = std::min(kGrid - 1, static_cast<int>(u));
      const double f = u - j;
      row_.col(a) = ((1 - f) * il_[a].row(j) + f * il_[a].row(j + 1)).transpose().cwiseProduct(weight_);
      any = true;
    }
    return any;
  }

  double fit(double v, double t_front, const std::vector<double>& offsets, Vector* weights) {
    if (!(v > 0)) return std::sqrt(yy_);
    const Trajectory trajectory(v, t_front, 0.0);
    ata_.setZero();
    atb_.setZero();
    for (size_t k = 0; k < t_.size(); ++k) {
      if (!fill_row(trajectory, t_[k], offsets)) continue;
      ata_.noalias() += row_.transpose() * row_;
      atb_.noalias() += row_.transpose() * yk_[k];
    }
    // Axles never on the bridge during the record contribute nothing.
    for (int a = 0; a < na_; ++a)
      if (ata_(a, a) <= 0) ata_(a, a) = 1;
    const Vector w = ata_.ldlt().solve(atb_);
    if (weights) *weights = w;
    return std::sqrt(std::max(0.0, yy_ - atb_.dot(w)));
  }

  static constexpr int kGrid = 2000;
  BridgeExtent extent_;
  std::shared_ptr<const PreparedBridge> prepared_;
  StaticAxleResponse lines_;
  int nc_ = 0, na_ = 0;
  double dx_ = 0.0, yy_ = 0.0;
  std::vector<Matrix> il_;
  Vector weight_;
  std::vector<double> t_;
  std::vector<Vector> yk_;
  Matrix ata_, row_;
  Vector atb_;
};

// The trial point: speed, arrival time and axle offsets.
struct Kinematics {
  double v = 0.0, t_front = 0.0;
  std::vector<double> offsets;
};

// Coarse grid over speed (+-40%), arrival time (+-half a crossing) and a
// common scale of the spacings (+-30%), each only when it is free.
Kinematics GridSearch(KinematicsObjective& residual, const Kinematics& start, double crossing,
                      const KinematicsEstimate& what, double best, int* evaluations) {
  Kinematics found = start;
  double spacing_scale = 1.0;
  const int na = static_cast<int>(start.offsets.size());
  const int nv = what.speed ? 41 : 1, nt = what.entry_time ? 41 : 1, ns = what.spacing && na > 1 ? 13 : 1;
  if (nv * nt * ns > 1) {
    const int cv = nv > 1 && nt > 1 && ns > 1 ? 21 : nv, ct = nv > 1 && nt > 1 && ns > 1 ? 21 : nt;
    std::vector<double> off(start.offsets.size());
    for (int i = 0; i < cv; ++i)
      for (int j = 0; j < ct; ++j)
        for (int m = 0; m < ns; ++m) {
          const double vi = cv > 1 ? start.v * (0.6 + 0.8 * i / (cv - 1)) : start.v;
          const double tj = ct > 1 ? start.t_front + crossing * (-0.5 + 1.0 * j / (ct - 1)) : start.t_front;
          const double sm = ns > 1 ? 0.7 + 0.6 * m / (ns - 1) : 1.0;
          for (size_t a = 0; a < off.size(); ++a) off[a] = start.offsets[a] * sm;
          const double r = residual(vi, tj, off);
          ++*evaluations;
          if (r < best) best = r, found.v = vi, found.t_front = tj, spacing_scale = sm;
        }
  }
  for (size_t a = 0; a < found.offsets.size(); ++a) found.offsets[a] = start.offsets[a] * spacing_scale;
  return found;
}

// Nelder-Mead over everything asked for, scaled to O(1), restarted from its
// own result until it stops improving (a collapsed simplex in a curved
// valley is the usual failure).
Kinematics Refine(KinematicsObjective& residual, Kinematics k, const Kinematics& initial, double crossing,
                  const KinematicsEstimate& what, int* evaluations) {
  std::vector<int> free_offsets;
  const int na = static_cast<int>(k.offsets.size());
  if (what.spacing)
    for (int a = 1; a < na; ++a) free_offsets.push_back(a);
  const int dim = (what.speed ? 1 : 0) + (what.entry_time ? 1 : 0) + static_cast<int>(free_offsets.size());
  for (int restart = 0; dim > 0 && restart < 4; ++restart) {
    const Kinematics from = k;
    const double before = residual(k.v, k.t_front, k.offsets);
    auto unpack = [&](const Vector& p, Kinematics* out) {
      int i = 0;
      out->v = what.speed ? from.v * (1 + 0.1 * p(i++)) : initial.v;
      out->t_front = what.entry_time ? from.t_front + 0.05 * crossing * p(i++) : initial.t_front;
      out->offsets = from.offsets;
      for (int a : free_offsets) out->offsets[a] = from.offsets[a] * (1 + 0.1 * p(i++));
    };
    auto objective = [&](const Vector& p) {
      Kinematics trial;
      unpack(p, &trial);
      return residual(trial.v, trial.t_front, trial.offsets);
    };
    const Vector p = NelderMead(objective, Vector::Zero(dim), Vector::Constant(dim, restart == 0 ? 0.2 : 0.05), 1e-12,
                                400 * dim, evaluations);
    unpack(p, &k);
    if (residual(k.v, k.t_front, k.offsets) > before * (1 - 1e-9)) break;
  }
  return k;
}

// The vehicle's axles with its centre line at y.
std::vector<AxleLine> AxlesAt(const Config& config, double y) {
  VehicleConfig v = config.vehicles[0];
  v.centreline_y = y;
  return AxleLayoutOf(v, config.bridge).axles;
}

// The centre line y that fits best at the kinematics k: 25 positions over
// those that keep every wheel line on the deck, then golden sections in the
// best one's neighbourhood to 1 mm. Leaves `residual` on the best y's axles.
//
// Its std dev by the sandwich (Gauss-Newton) formula with the error's
// correlation in time taken from the residual itself: with r(y) the
// weighted residual vector (the weights projected out) and J = dr/dy,
//   y - y_true ~ -(J'J)^-1 J'e,   var = Var(J'e) / (J'J)^2,
// and Var(J'e) = Var(sum_k u_k), u_k = sum_c J_kc r_kc over the channels at
// sample k, by the Newey-West estimator (Bartlett weights over lags up to
// 1 s: the residual of a field record is mostly the bridge's and the
// vehicle's dynamics and the model's error, smooth in time and common to
// the girders, not white noise; what of it moves the girders' shares is
// what J picks out). J by central differences over 5 cm. `warning` when the
// position is not determined: sigma over a quarter of the positions on the
// deck, or another stretch of positions fitting within 3 sigma's rise.
void LateralSearch(KinematicsObjective& residual, const Config& config, const Kinematics& k, KinematicsResult* res) {
  const double y0 = config.vehicles[0].centreline_y ? *config.vehicles[0].centreline_y : config.bridge.width / 2;
  double lo_off = 0.0, hi_off = 0.0;  // the wheel lines' extent about the centre line
  for (const AxleLine& a : AxlesAt(config, y0))
    for (double w : a.y) lo_off = std::min(lo_off, w - y0), hi_off = std::max(hi_off, w - y0);
  const double edge = 1e-6 * config.bridge.width;
  const double lo = -lo_off + edge, hi = config.bridge.width - hi_off - edge;
  if (!(hi > lo)) throw InputError(config.source_file + ": identification.estimate: lateral: the vehicle's wheels "
                                   "span the whole deck (no lateral position to estimate)");
  auto s_of = [&](double y) {
    residual.set_axles(AxlesAt(config, y));
    const double r = residual(k.v, k.t_front, k.offsets);
    ++res->evaluations;
    return r * r;
  };
  constexpr int kGridPoints = 25;
  std::vector<double> grid_y(kGridPoints), grid_s(kGridPoints);
  int best_i = 0;
  for (int i = 0; i < kGridPoints; ++i) {
    grid_y[i] = lo + (hi - lo) * i / (kGridPoints - 1);
    grid_s[i] = s_of(grid_y[i]);
    if (grid_s[i] < grid_s[best_i]) best_i = i;
  }
  const double step = (hi - lo) / (kGridPoints - 1);
  double a = std::max(lo, grid_y[best_i] - step), b = std::min(hi, grid_y[best_i] + step);
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a), sc = s_of(c), sd = s_of(d);
  while (b - a > 1e-3) {
    if (sc < sd) b = d, d = c, sd = sc, c = b - g * (b - a), sc = s_of(c);
    else a = c, c = d, sc = sd, d = a + g * (b - a), sd = s_of(d);
  }
  double y = 0.5 * (a + b), s_min = s_of(y);
  if (grid_s[best_i] < s_min) y = grid_y[best_i], s_min = s_of(y);  // a bound's point beat the sections
  const double h = std::min(0.05, 0.25 * (hi - lo));
  const double y_minus = std::max(lo, y - h), y_plus = std::min(hi, y + h);
  auto series_at = [&](double at) {
    residual.set_axles(AxlesAt(config, at));
    ++res->evaluations;
    return residual.residual_series(k.v, k.t_front, k.offsets);
  };
  const Matrix r_minus = series_at(y_minus), r_plus = series_at(y_plus), r0 = series_at(y);
  const Matrix jac = (r_plus - r_minus) / (y_plus - y_minus);
  const Vector u = jac.cwiseProduct(r0).rowwise().sum();
  const std::vector<double>& t = residual.times();
  const double dt = t.size() > 1 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 1.0;
  const int lags = std::min(static_cast<int>(u.size()) - 1, static_cast<int>(std::ceil(1.0 / dt)));
  double var_score = u.squaredNorm();
  for (int l = 1; l <= lags; ++l)
    var_score += 2.0 * (1.0 - l / (lags + 1.0)) * u.head(u.size() - l).dot(u.tail(u.size() - l));
  const double jtj = jac.squaredNorm();
  const double sigma = jtj > 0 ? std::sqrt(std::max(0.0, var_score)) / jtj : INFINITY;
  res->centreline_y = y;
  // Not more than a position anywhere on the deck has (uniform: range / sqrt 12).
  res->centreline_y_std = std::min(sigma, (hi - lo) / std::sqrt(12.0));
  bool elsewhere = false;  // another stretch fits within 3 sigma's rise of S
  const double rise = std::isfinite(sigma) ? jtj * 9 * sigma * sigma : INFINITY;
  for (int i = 0; i < kGridPoints; ++i)
    if (std::abs(grid_y[i] - y) > 3 * sigma + step && grid_s[i] <= s_min + rise) elsewhere = true;
  if (sigma > 0.25 * (hi - lo) || elsewhere) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "the record's channels do not determine the lateral position: %s (best %.3f m, std dev %.3g m); "
                  "gauges on separate girders would",
                  elsewhere ? "positions elsewhere on the deck fit as well" : "its std dev spans the deck", y,
                  res->centreline_y_std);
    res->warning = buf;
  }
}

}  // namespace

KinematicsResult EstimateAxleKinematics(const Config& config, const MeasuredRecord& record,
                                        const KinematicsEstimate& what, Config* updated) {
  const auto start = std::chrono::steady_clock::now();
  if (config.vehicles.size() != 1)
    throw InputError(config.source_file + ": vehicles: estimating the axle kinematics needs exactly one vehicle (got " +
                     std::to_string(config.vehicles.size()) + ")");
  ValidateConfig(config);
  const VehicleConfig& vehicle = config.vehicles[0];
  if (vehicle.acceleration != 0.0)
    throw InputError(config.source_file + ": vehicles[0]: estimating the axle kinematics assumes a constant speed "
                     "(acceleration is " + std::to_string(vehicle.acceleration) + ")");
  if (vehicle.direction == Direction::kBackward)
    throw InputError(config.source_file + ": vehicles[0]: estimating the axle kinematics supports forward vehicles only "
                     "(direction: backward is not fitted yet)");
  if (what.lateral && config.bridge.type != BridgeType::kSlabOnGirder)
    throw InputError(config.source_file + ": identification.estimate: lateral needs a slab_on_girder deck (a beam "
                     "has no transverse position)");
  if (config.bridge.extent().has_overhangs())
    throw InputError(config.source_file + ": identification.estimate: not available yet on a bridge with overhangs "
                     "(give the vehicle's speed, entry time and axle spacing)");
  const std::vector<AxleLine> axles = AxleLayoutOf(vehicle, config.bridge).axles;
  if (axles.size() < 2 && what.spacing)
    throw InputError(config.source_file + ": vehicles[0]: estimating the axle spacing needs two or more axles");
  KinematicsObjective residual(config, record, axles);
  // Parameters: speed v, the time t_front the front axle reaches x = 0, and
  // the offsets of axles 2..na.
  const double approach = config.road.approach;
  Kinematics initial;
  initial.v = vehicle.speed;
  initial.t_front = Trajectory(vehicle, approach, config.bridge.extent().far_end(), config.bridge.extent().start()).time_at(0.0);
  for (const auto& a : axles) initial.offsets.push_back(a.offset);
  KinematicsResult res;
  res.residual_initial = residual(initial.v, initial.t_front, initial.offsets);
  const double crossing = config.bridge.extent().length() / initial.v;  // s
  Kinematics k = GridSearch(residual, initial, crossing, what, res.residual_initial, &res.evaluations);
  k = Refine(residual, k, initial, crossing, what, &res.evaluations);
  if (what.lateral) {
    // The position at these kinematics, then the kinematics again on its
    // lines (a wrong y biases the weights' split, less so the timing), and
    // the position once more where they moved.
    LateralSearch(residual, config, k, &res);
    if (what.speed || what.spacing || what.entry_time) {
      k = Refine(residual, k, initial, crossing, what, &res.evaluations);
      LateralSearch(residual, config, k, &res);
    }
  }
  res.residual_final = residual(k.v, k.t_front, k.offsets);
  res.speed = k.v;
  res.entry_time = k.t_front - approach / k.v;
  res.axle_offsets = k.offsets;
  if (updated) {
    *updated = config;
    VehicleConfig& u = updated->vehicles[0];
    u.speed = k.v;
    u.entry_time = res.entry_time;
    if (what.lateral) u.centreline_y = res.centreline_y;
    if (auto* t = u.get<RigidTruckParameters>()) t->axle_offsets = k.offsets;
    if (auto* m = u.get<MovingForceParameters>()) m->axle_offsets = k.offsets;
    if (auto* ts = u.get<TractorSemitrailerParameters>()) {  // the kingpin stays where it was
      const auto nt = static_cast<std::ptrdiff_t>(ts->tractor.axle_offsets.size());
      ts->tractor.axle_offsets.assign(k.offsets.begin(), k.offsets.begin() + nt);
      ts->trailer.axle_offsets.assign(k.offsets.begin() + nt, k.offsets.end());
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace brvean
