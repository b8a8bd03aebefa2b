// Free-of-axle-detector B-WIM: axle boxes on the near-support channels and
// their pairing into vehicles (see wim.h).
#include <algorithm>
#include <functional>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/wim.h"

namespace brvean {

void ValidateWimSettings(const WimSettings& s) {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0; };
  const int n = static_cast<int>(s.channels.size());
  if (n == 0) throw InputError("wim: no channels");
  if (s.entry_channel < 0 || s.entry_channel >= n || s.exit_channel < 0 || s.exit_channel >= n)
    throw InputError("wim: entry/exit channel out of range");
  if (s.entry_channel == s.exit_channel) throw InputError("wim.detectors: entry and exit must be two channels");
  if (!finite_positive(s.span)) throw InputError("wim: span must be positive");
  if (!(s.entry_x >= 0 && s.entry_x < 0.25 * s.span))
    throw InputError("wim.detectors.entry: its event must lie near the first support (0 <= x < span/4), got x = " +
                     std::to_string(s.entry_x));
  if (!(s.exit_x > 0.75 * s.span && s.exit_x <= s.span))
    throw InputError("wim.detectors.exit: its event must lie near the far support (3 span/4 < x <= span), got x = " +
                     std::to_string(s.exit_x));
  if (!(s.entry_gain > 0) || !(s.exit_gain > 0) || !std::isfinite(s.entry_gain) || !std::isfinite(s.exit_gain))
    throw InputError("wim.detectors: the detectors' influence lines must rise at entry and fall at exit");
  if (!finite_positive(s.smoothing) || s.smoothing > 0.1) throw InputError("wim.smoothing: in (0, 0.1] s");
  if (!finite_positive(s.threshold) || s.threshold > 1000) throw InputError("wim.threshold: in (0, 1000]");
  if (!finite_positive(s.min_speed) || !finite_positive(s.max_speed) || s.min_speed >= s.max_speed ||
      s.max_speed > 150)
    throw InputError("wim.speed_range: 0 < min < max <= 150 m/s");
  if (!finite_positive(s.max_axle_spacing) || s.max_axle_spacing > 50)
    throw InputError("wim.max_axle_spacing: in (0, 50] m");
  if (!finite_positive(s.block) || s.block < 1 || s.block > 3600) throw InputError("wim.block: in [1, 3600] s");
  for (double f : s.notch_hz)
    if (!finite_positive(f) || f > 1e5) throw InputError("wim.detector_notch: frequencies must be positive (Hz)");
  if (!finite_positive(s.notch_q) || s.notch_q < 0.5 || s.notch_q > 100)
    throw InputError("wim.detector_notch_q: in [0.5, 100]");
}

WimSettings MirroredSettings(const WimSettings& s) {
  WimSettings m = s;
  auto or_lane = [](double opposite, double lane) { return std::isnan(opposite) ? lane : opposite; };
  std::swap(m.entry_channel, m.exit_channel);
  m.entry_x = s.span - or_lane(s.opposite_exit_x, s.exit_x);
  m.exit_x = s.span - or_lane(s.opposite_entry_x, s.entry_x);
  m.entry_gain = or_lane(s.opposite_exit_gain, s.exit_gain);
  m.exit_gain = or_lane(s.opposite_entry_gain, s.entry_gain);
  return m;
}

void DetectorGeometry(const InfluenceLineTable& t, double reach, WimSettings* s) {
  // Walking from a support inwards (the line 0 beyond it), the detector's
  // line moves to its near-support extreme: the event is the centroid of
  // that movement, its gain the movement's size. The sign of the net change
  // within `reach` tells which way is "towards the extreme".
  const size_t n = t.x.size();
  auto one = [&](int c, bool entry, double* x_event, double* gain) {
    const double support = entry ? t.x.front() : t.x.back();
    auto walk = [&](double sign, double* up, double* at) {
      double prev = 0.0, prev_x = support;
      *up = *at = 0.0;
      for (size_t k = 0; k < n; ++k) {
        const size_t i = entry ? k : n - 1 - k;
        const double x = t.x[i], v = t.values(static_cast<Eigen::Index>(i), c);
        if (std::abs(x - support) > reach) break;
        const double rise = sign * (v - prev);
        if (rise > 0) *up += rise, *at += rise * 0.5 * (x + prev_x);
        prev = v;
        prev_x = x;
      }
    };
    double up_pos, at_pos, up_neg, at_neg;
    walk(1.0, &up_pos, &at_pos);
    walk(-1.0, &up_neg, &at_neg);
    const bool positive = up_pos >= up_neg;
    *gain = positive ? up_pos : up_neg;
    *x_event = *gain > 0 ? (positive ? at_pos : at_neg) / *gain : NAN;
  };
  one(s->entry_channel, true, &s->entry_x, &s->entry_gain);
  one(s->exit_channel, false, &s->exit_x, &s->exit_gain);
}

void CheckNotchesBelowNyquist(const std::vector<double>& hz, double dt) {
  for (double f : hz)
    if (!(f * dt < 0.5))
      throw InputError("wim.detector_notch: " + std::to_string(f) + " Hz is above the record's Nyquist frequency (" +
                       std::to_string(0.5 / dt) + " Hz)");
}

Vector NotchFiltered(const Vector& y, double dt, const std::vector<double>& hz, double q) {
  const Eigen::Index n = y.size();
  if (hz.empty() || n < 3) return y;
  // Padding: six decay times of the lowest notch's ringing (Q / (pi f)).
  const double lowest = *std::min_element(hz.begin(), hz.end());
  const Eigen::Index pad =
      std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(std::ceil(6.0 * q / (M_PI * lowest) / dt)));
  std::vector<double> x(static_cast<size_t>(n + 2 * pad));
  for (Eigen::Index i = 0; i < pad; ++i) {
    x[static_cast<size_t>(i)] = 2 * y(0) - y(pad - i);
    x[static_cast<size_t>(n + pad + i)] = 2 * y(n - 1) - y(n - 2 - i);
  }
  for (Eigen::Index i = 0; i < n; ++i) x[static_cast<size_t>(pad + i)] = y(i);
  CheckNotchesBelowNyquist(hz, dt);
  for (double f : hz) {
    // RBJ audio-EQ-cookbook notch: H(z) = (1 - 2c z^-1 + z^-2) / ((1 + a) - 2c z^-1 + (1 - a) z^-2).
    const double w0 = 2 * M_PI * f * dt, c = std::cos(w0), alpha = std::sin(w0) / (2 * q);
    const double a0 = 1 + alpha, b0 = 1 / a0, b1 = -2 * c / a0, b2 = 1 / a0, a1 = -2 * c / a0, a2 = (1 - alpha) / a0;
    auto pass = [&](auto begin, auto end) {
      // Direct form II transposed, started at the first sample's steady state
      // (a constant passes a notch unchanged).
      const double x0 = *begin;
      double z1 = x0 * (1 - b0), z2 = x0 * (b2 - a2);
      for (auto it = begin; it != end; ++it) {
        const double in = *it, out = b0 * in + z1;
        z1 = b1 * in - a1 * out + z2;
        z2 = b2 * in - a2 * out;
        *it = out;
      }
    };
    pass(x.begin(), x.end());
    pass(x.rbegin(), x.rend());
  }
  Vector out(n);
  for (Eigen::Index i = 0; i < n; ++i) out(i) = x[static_cast<size_t>(pad + i)];
  return out;
}

Vector SmoothedDerivative(const Vector& y, double dt, double sigma) {
  // Convolution with the derivative of a unit Gaussian (truncated at 4
  // sigma, normalised so that a unit ramp gives exactly 1).
  const int half = std::max(1, static_cast<int>(std::ceil(4.0 * sigma / dt)));
  std::vector<double> k(2 * half + 1);
  double norm = 0.0;
  for (int j = -half; j <= half; ++j) {
    const double t = j * dt;
    k[j + half] = -t * std::exp(-0.5 * t * t / (sigma * sigma));
    norm += k[j + half] * (-t);  // response to y = t
  }
  for (double& v : k) v /= norm;
  const Eigen::Index n = y.size();
  Vector d = Vector::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double acc = 0.0;
    for (int j = -half; j <= half; ++j) {
      const Eigen::Index m = std::clamp<Eigen::Index>(i - j, 0, n - 1);  // ends held
      acc += k[j + half] * y(m);
    }
    d(i) = acc;
  }
  return d;
}

std::vector<DetectedAxle> DetectAxleBoxes(const Vector& detector, double t0, double dt, double threshold,
                                          double* noise) {
  std::vector<DetectedAxle> axles;
  const Eigen::Index n = detector.size();
  if (n < 3) return axles;
  // Robust scale: MAD about the median (axles occupy a small share of time).
  std::vector<double> v(detector.data(), detector.data() + n);
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  const double median = v[n / 2];
  for (double& x : v) x = std::abs(x - median);
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  const double sigma = std::max(1.4826 * v[n / 2], 1e-300);
  if (noise) *noise = sigma;
  const double hi = median + threshold * sigma, lo = median + 0.5 * threshold * sigma;
  for (Eigen::Index i = 0; i < n;) {
    if (detector(i) <= hi) {
      ++i;
      continue;
    }
    // Extend both ways down to the lower threshold (hysteresis).
    Eigen::Index a = i, b = i;
    while (a > 0 && detector(a - 1) > lo) --a;
    while (b + 1 < n && detector(b + 1) > lo) ++b;
    // Axles close together (a tandem, 1.3 m: 50 ms at 26 m/s) may share one
    // interval above the lower threshold: it is split at every valley that
    // falls below half of the smaller of the peaks beside it (both above
    // the upper threshold).
    std::vector<Eigen::Index> cuts = {a};
    Eigen::Index peak = -1;  // the last peak above `hi` since the last cut
    Eigen::Index valley = -1;
    for (Eigen::Index k = a; k <= b; ++k) {
      const bool local_max = (k == a || detector(k) >= detector(k - 1)) && (k == b || detector(k) > detector(k + 1));
      if (peak >= 0 && (valley < 0 || detector(k) < detector(valley)) && k > peak) valley = k;
      if (!local_max || detector(k) <= hi) continue;
      if (peak >= 0 && valley > peak &&
          detector(valley) - median < 0.5 * (std::min(detector(peak), detector(k)) - median)) {
        cuts.push_back(valley);
        peak = k;
      } else if (peak < 0 || detector(k) > detector(peak)) {
        peak = k;
      }
      valley = -1;
    }
    cuts.push_back(b + 1);
    // Each part's area is the integral over it; its time the centroid of
    // its core, the samples around its peak above half the peak (a ringing
    // lobe merged at the lower threshold would pull the whole part's
    // centroid by up to a period: 40 ms measured beside a meeting tandem).
    for (size_t c = 0; c + 1 < cuts.size(); ++c) {
      double area = 0.0;
      Eigen::Index top = cuts[c];
      for (Eigen::Index k = cuts[c]; k < cuts[c + 1]; ++k) {
        area += (detector(k) - median) * dt;
        if (detector(k) > detector(top)) top = k;
      }
      if (!(area > 0)) continue;
      const double half = 0.5 * (detector(top) - median);
      Eigen::Index p = top, q = top;
      while (p > cuts[c] && detector(p - 1) - median >= half) --p;
      while (q + 1 < cuts[c + 1] && detector(q + 1) - median >= half) ++q;
      double core = 0.0, moment = 0.0;
      for (Eigen::Index k = p; k <= q; ++k) {
        core += detector(k) - median;
        moment += (detector(k) - median) * (t0 + k * dt);
      }
      axles.push_back({moment / core, area});
    }
    i = b + 1;
  }
  return axles;
}

void MarkOverlaps(std::vector<DetectedAxle>* a, std::vector<DetectedAxle>* b, double window) {
  // Both lists are in time order: one merge-like sweep each way.
  auto mark = [window](std::vector<DetectedAxle>* p, const std::vector<DetectedAxle>& q) {
    size_t j = 0;
    for (DetectedAxle& x : *p) {
      while (j < q.size() && q[j].time < x.time - window) ++j;
      if (j < q.size() && q[j].time <= x.time + window) x.overlapped = true;
    }
  };
  const std::vector<DetectedAxle> a0 = *a;
  mark(a, *b);
  mark(b, a0);
}

namespace {

// The run of vehicle axles starting at entry[i] paired with exit[j]: the
// following entries and exits taken while their spacing and lag agree with
// the run's (a spurious box on either side may be skipped). An axle whose
// event on one side was cancelled by the other lane's event of the other
// sign over the same support may take that event (a stand-in) instead.
struct Run {
  std::vector<size_t> entry, exit;  // indices; kNone for a stand-in
  std::vector<double> in_time, out_time, load;  // per axle: its events' times, the load they show (N)
  std::vector<bool> tentative;                  // per axle: one side a stand-in
  size_t both_sides = 0;                        // axles seen on both sides
  double lag = 0.0, mismatch = 0.0;  // mean |log(area ratio)|
};
constexpr size_t kNone = static_cast<size_t>(-1);

// The same axle seen by both detectors: boxes of about equal area (the
// detectors' a (L - a) / L are equal for symmetric placement; the axle force
// varies by its dynamic part between entry and exit).
bool SameLoad(const DetectedAxle& a, const DetectedAxle& b, const WimSettings& s) {
  if (a.overlapped || b.overlapped) return true;
  const double r = (a.area / s.entry_gain) / (b.area / s.exit_gain);
  return r > 1.0 / 3.0 && r < 3.0;  // empty trucks: the steer axle's force may halve or double (measured 2.1)
}

// The event of `list` nearest to `time` within `tol`, or nullptr.
const DetectedAxle* Near(const std::vector<DetectedAxle>* list, double time, double tol) {
  if (!list) return nullptr;  // no stand-ins
  const auto it = std::lower_bound(list->begin(), list->end(), time - tol,
                                   [](const DetectedAxle& e, double t) { return e.time < t; });
  const DetectedAxle* best = nullptr;
  for (auto k = it; k != list->end() && k->time <= time + tol; ++k)
    if (!best || std::abs(k->time - time) < std::abs(best->time - time)) best = &*k;
  return best;
}

Run Extend(const std::vector<DetectedAxle>& entry, const std::vector<DetectedAxle>& exit, size_t i, size_t j,
           double distance, const WimSettings& s, const StandIns* stand_ins) {
  Run run;
  double lag_sum = 0.0, lo = 1e300, hi = -1e300;  // of the axles' entry-to-exit lags
  auto add = [&](size_t e, size_t x, double t_in, double t_out, double load) {
    const double lag_k = t_out - t_in;
    lag_sum += lag_k;
    lo = std::min(lo, lag_k);
    hi = std::max(hi, lag_k);
    run.entry.push_back(e);
    run.exit.push_back(x);
    run.in_time.push_back(t_in);
    run.out_time.push_back(t_out);
    run.load.push_back(load);
    run.tentative.push_back(e == kNone || x == kNone);
    run.both_sides += e != kNone && x != kNone;
  };
  const std::vector<DetectedAxle>* stand_in_entry = stand_ins ? stand_ins->entry : nullptr;
  const std::vector<DetectedAxle>* stand_in_exit = stand_ins ? stand_ins->exit : nullptr;
  add(i, j, entry[i].time, exit[j].time, 0.5 * (entry[i].area / s.entry_gain + exit[j].area / s.exit_gain));
  size_t a = i, b = j;  // the last entry and exit boxes taken
  for (;;) {
    const double lag = lag_sum / run.entry.size();
    const double v = distance / lag;
    // Every axle of a vehicle has the same lag (constant speed over the
    // span): within two smoothing scales and 0.5% of the lag.
    const double tol = 2.0 * s.smoothing + 0.005 * lag;
    const double last_in = run.in_time.back(), last_out = run.out_time.back();
    auto spacing_ok = [&](double gap) {
      const double spacing = gap * v;
      return spacing <= s.max_axle_spacing && spacing >= s.min_axle_spacing;
    };
    bool found = false;
    // The next boxes on both sides, else with up to three boxes skipped
    // (another vehicle's, or fragments of a box broken up by the bridge's
    // ringing), fewest skipped first; at each count, an axle seen on one
    // side with its other event a stand-in after the pairs (its load from
    // the side that saw it).
    for (size_t skipped = 0; skipped <= 6 && !found; ++skipped) {
      for (size_t da = 1; da <= 4 && !found; ++da) {
        const size_t db = skipped + 2 - da;
        if (db < 1 || db > 4) continue;
        const size_t na = a + da, nb = b + db;
        if (na >= entry.size() || nb >= exit.size()) continue;
        if (!spacing_ok(entry[na].time - last_in)) continue;
        if (std::abs(exit[nb].time - entry[na].time - lag) > tol || !SameLoad(entry[na], exit[nb], s)) continue;
        add(na, nb, entry[na].time, exit[nb].time, 0.5 * (entry[na].area / s.entry_gain + exit[nb].area / s.exit_gain));
        a = na;
        b = nb;
        found = true;
      }
      const size_t na = a + skipped + 1, nb = b + skipped + 1;
      if (!found && skipped <= 3 && na < entry.size() && spacing_ok(entry[na].time - last_in))
        if (const DetectedAxle* x = Near(stand_in_exit, entry[na].time + lag, tol)) {
          add(na, kNone, entry[na].time, x->time, entry[na].area / s.entry_gain);
          a = na;
          found = true;
        }
      if (!found && skipped <= 3 && nb < exit.size() && spacing_ok(exit[nb].time - last_out))
        if (const DetectedAxle* e = Near(stand_in_entry, exit[nb].time - lag, tol)) {
          add(kNone, nb, e->time, exit[nb].time, exit[nb].area / s.exit_gain);
          b = nb;
          found = true;
        }
    }
    if (!found) break;
  }
  run.lag = lag_sum / run.entry.size();
  for (size_t k = 0; k < run.entry.size(); ++k)
    if (run.entry[k] != kNone && run.exit[k] != kNone)
      run.mismatch += std::abs(std::log(entry[run.entry[k]].area / exit[run.exit[k]].area)) / run.entry.size();
  // Ties between runs of equal length: the more consistent lags, then the
  // better matched loads.
  run.mismatch += (hi - lo) / (2.0 * s.smoothing + 0.005 * run.lag);
  return run;
}

}  // namespace

void RecoverLeadingAxles(const std::vector<DetectedAxle>& entry, const std::vector<DetectedAxle>& exit,
                         const WimSettings& s, std::vector<WimVehicle>* vehicles) {
  const double distance = s.exit_x - s.entry_x;
  for (WimVehicle& v : *vehicles) {
    const double lag = distance / v.speed, tol = 2.0 * s.smoothing + 0.005 * lag;
    const double front_in = v.time + s.entry_x / v.speed, front_out = v.time + s.exit_x / v.speed;
    // The nearest pair of weak boxes ahead of the front axle, at the
    // vehicle's lag and at least min_axle_spacing ahead.
    double best = 1e300;
    const DetectedAxle* found = nullptr;
    const DetectedAxle* found_out = nullptr;
    for (const DetectedAxle& a : entry) {
      const double ahead = (front_in - a.time) * v.speed;
      if (ahead < s.min_axle_spacing || ahead > s.max_axle_spacing) continue;
      for (const DetectedAxle& b : exit) {
        if (std::abs((b.time - a.time) - lag) > tol || b.time >= front_out) continue;
        if (!SameLoad(a, b, s)) continue;
        if (ahead < best) best = ahead, found = &a, found_out = &b;
      }
    }
    // (Taking the largest weak box ahead on one side only, when no pair is
    // found, was tried: it found more light steer axles, and on the second
    // synthetic hour made 3 vehicles of wrong speed out of singles paired
    // across their two axles; not kept.)
    if (!found) continue;
    const double spacing = 0.5 * ((front_in - found->time) + (front_out - found_out->time)) * v.speed;
    const double load = 0.5 * (found->area / s.entry_gain + found_out->area / s.exit_gain);
    v.spacing.insert(v.spacing.begin(), spacing);
    v.event_loads.insert(v.event_loads.begin(), load);
    v.tentative.insert(v.tentative.begin(), true);
    v.time -= spacing / v.speed;
  }
}

namespace {

WimVehicle VehicleOf(const Run& run, const WimSettings& s) {
  const double distance = s.exit_x - s.entry_x;
  WimVehicle v;
  v.speed = distance / run.lag;
  double lo = 1e300, hi = -1e300;
  for (size_t k = 0; k < run.entry.size(); ++k) {
    const double lag = run.out_time[k] - run.in_time[k];
    v.event_loads.push_back(run.load[k]);
    lo = std::min(lo, lag);
    hi = std::max(hi, lag);
    if (k > 0) {
      const double gap = 0.5 * ((run.in_time[k] - run.in_time[k - 1]) + (run.out_time[k] - run.out_time[k - 1]));
      v.spacing.push_back(v.speed * gap);
    }
  }
  v.lag_spread = hi - lo;
  v.tentative = run.tentative;
  v.time = 0.5 * (run.in_time[0] - s.entry_x / v.speed) + 0.5 * (run.out_time[0] - s.exit_x / v.speed);
  return v;
}

}  // namespace

std::vector<WimVehicle> PairAxles(const std::vector<DetectedAxle>& entry, const std::vector<DetectedAxle>& exit,
                                  const WimSettings& s, const std::function<double(const WimVehicle&)>& misfit,
                                  const StandIns* stand_ins) {
  // The events' positions (box middles, or the supports for reactions).
  const double distance = s.exit_x - s.entry_x;
  const double lag_min = distance / s.max_speed, lag_max = distance / s.min_speed;
  // Every candidate run (from every entry box and every exit box within the
  // speed range, the same load), longest first; among equally long ones the
  // one whose vehicle explains the record best (`misfit`: a road feature
  // seen by every axle at one place aliases a vehicle at another speed), or
  // the most consistent; taken when none of its boxes is taken and it keeps
  // the lane's order (one lane: vehicles leave in the order they entered).
  std::vector<Run> runs;
  size_t first_exit = 0;
  for (size_t i = 0; i < entry.size(); ++i) {
    while (first_exit < exit.size() && exit[first_exit].time < entry[i].time + lag_min) ++first_exit;
    for (size_t j = first_exit; j < exit.size() && exit[j].time <= entry[i].time + lag_max; ++j)
      if (SameLoad(entry[i], exit[j], s)) runs.push_back(Extend(entry, exit, i, j, distance, s, stand_ins));
  }
  if (misfit)
    for (Run& run : runs)
      if (run.entry.size() >= 2) run.mismatch = misfit(VehicleOf(run, s));
  std::stable_sort(runs.begin(), runs.end(), [](const Run& p, const Run& q) {
    if (p.both_sides != q.both_sides) return p.both_sides > q.both_sides;
    if (p.mismatch != q.mismatch) return p.mismatch < q.mismatch;
    return p.entry.size() > q.entry.size();
  });
  std::vector<bool> used_entry(entry.size(), false), used_exit(exit.size(), false);
  std::vector<std::pair<size_t, size_t>> taken;  // (first entry, first exit) of the runs taken
  std::vector<WimVehicle> vehicles;
  for (const Run& run : runs) {
    // (A single box pair is kept: a two-axle truck whose light front axle
    // the threshold missed; WimStream drops it unless an axle is recovered.)
    bool free = true;
    for (size_t k = 0; k < run.entry.size(); ++k)
      free = free && (run.entry[k] == kNone || !used_entry[run.entry[k]]) && (run.exit[k] == kNone || !used_exit[run.exit[k]]);
    for (const auto& [e, x] : taken) free = free && ((run.entry[0] < e) == (run.exit[0] < x));
    if (!free) continue;
    taken.push_back({run.entry[0], run.exit[0]});
    for (size_t k = 0; k < run.entry.size(); ++k) {
      if (run.entry[k] != kNone) used_entry[run.entry[k]] = true;
      if (run.exit[k] != kNone) used_exit[run.exit[k]] = true;
    }
    vehicles.push_back(VehicleOf(run, s));
  }
  std::sort(vehicles.begin(), vehicles.end(), [](const WimVehicle& a, const WimVehicle& b) { return a.time < b.time; });
  return vehicles;
}

}  // namespace brvean
