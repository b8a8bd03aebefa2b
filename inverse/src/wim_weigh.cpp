// B-WIM weighing (Moses with drift terms, multiple presence weighed
// together) and the block-wise stream (see wim.h).
#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "brvean/errors.h"
#include "brvean/wim.h"

namespace brvean {
namespace {

// The influence line of channel c at x (linear between the table's points,
// 0 off the span).
double LineAt(const InfluenceLineTable& t, int c, double x) {
  if (x <= t.x.front() || x >= t.x.back()) return 0.0;
  const auto it = std::upper_bound(t.x.begin(), t.x.end(), x);
  const size_t j = static_cast<size_t>(it - t.x.begin());
  const double x0 = t.x[j - 1], x1 = t.x[j], w = (x - x0) / (x1 - x0);
  return (1 - w) * t.values(static_cast<Eigen::Index>(j - 1), c) + w * t.values(static_cast<Eigen::Index>(j), c);
}

// White-noise level of a channel: robust std of its second difference / sqrt(6).
double NoiseLevel(const Matrix& y, int c) {
  const Eigen::Index n = y.rows();
  if (n < 5) return 1.0;
  std::vector<double> d;
  d.reserve(n - 2);
  for (Eigen::Index k = 1; k + 1 < n; ++k) d.push_back(std::abs(y(k + 1, c) - 2 * y(k, c) + y(k - 1, c)));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  const double s = 1.4826 * d[d.size() / 2] / std::sqrt(6.0);
  return s > 0 ? s : 1e-300;
}

double Length(const WimVehicle& v) {
  double length = 0.0;
  for (double s : v.spacing) length += s;
  return length;
}

// Where the axle `offset` behind the front of `v` is at time t.
double AxleX(const WimVehicle& v, double offset, double t) {
  return v.direction < 0 ? v.speed * (v.time - t) + offset : v.speed * (t - v.time) - offset;
}

// Weighs the vehicles of `cluster` together on the rows [k0, k1) (each on its
// direction's influence lines).
void WeighCluster(const Matrix& y, double t0, double dt, const InfluenceLineTable& lines,
                  const InfluenceLineTable& opposite, const std::vector<double>& noise, Eigen::Index k0,
                  Eigen::Index k1, const std::vector<WimVehicle*>& cluster) {
  const int channels = static_cast<int>(y.cols());
  std::vector<std::pair<WimVehicle*, double>> axles;  // vehicle, offset behind its front axle
  for (WimVehicle* v : cluster) {
    double offset = 0.0;
    axles.push_back({v, 0.0});
    for (double sp : v->spacing) axles.push_back({v, offset += sp});
  }
  const int na = static_cast<int>(axles.size()), unknowns = na + 2 * channels;
  const Eigen::Index rows = k1 - k0;
  const double mid = t0 + dt * 0.5 * (k0 + k1);
  Matrix ata = Matrix::Zero(unknowns, unknowns);
  Vector atb = Vector::Zero(unknowns);
  Vector row(unknowns);
  double signal2 = 0.0;
  for (int c = 0; c < channels; ++c) {
    const double w = 1.0 / noise[c];
    for (Eigen::Index k = k0; k < k1; ++k) {
      const double t = t0 + k * dt;
      row.setZero();
      for (int i = 0; i < na; ++i) {
        const WimVehicle& v = *axles[i].first;
        row(i) = w * LineAt(v.direction < 0 ? opposite : lines, c, AxleX(v, axles[i].second, t));
      }
      row(na + 2 * c) = w;
      row(na + 2 * c + 1) = w * (t - mid);
      ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
      atb += row * (w * y(k, c));
    }
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Matrix> ldlt(ata);
  const Vector x = ldlt.solve(atb);
  // Residual and signal (drift removed), noise-weighted, over the window.
  double resid2 = 0.0;
  for (int c = 0; c < channels; ++c) {
    const double w = 1.0 / noise[c];
    for (Eigen::Index k = k0; k < k1; ++k) {
      const double t = t0 + k * dt;
      double model = 0.0;
      for (int i = 0; i < na; ++i) {
        const WimVehicle& v = *axles[i].first;
        model += x(i) * LineAt(v.direction < 0 ? opposite : lines, c, AxleX(v, axles[i].second, t));
      }
      const double drift = x(na + 2 * c) + x(na + 2 * c + 1) * (t - mid);
      resid2 += w * w * std::pow(y(k, c) - model - drift, 2);
      signal2 += w * w * std::pow(y(k, c) - drift, 2);
    }
  }
  (void)rows;
  const int presence = static_cast<int>(cluster.size());
  int i = 0;
  for (WimVehicle* v : cluster) {
    v->weights.clear();
    v->gross = 0.0;
    for (size_t a = 0; a <= v->spacing.size(); ++a, ++i) {
      v->weights.push_back(x(i));
      v->gross += x(i);
    }
    v->presence = presence;
    v->fit_rms_percent = signal2 > 0 ? 100.0 * std::sqrt(resid2 / signal2) : 0.0;
  }
}

std::vector<double> NoiseLevels(const Matrix& y) {
  std::vector<double> noise(static_cast<size_t>(y.cols()));
  for (int c = 0; c < static_cast<int>(y.cols()); ++c) noise[c] = NoiseLevel(y, c);
  return noise;
}

// WeighVehicles with the channels' noise levels of y given.
void WeighVehiclesWithNoise(const Matrix& y, double t0, double dt, const InfluenceLineTable& lines,
                            const InfluenceLineTable& opposite, const WimSettings& s, const std::vector<double>& noise,
                            std::vector<WimVehicle>* vehicles) {
  std::vector<WimVehicle>& vs = *vehicles;
  if (vs.empty()) return;
  const Eigen::Index n = y.rows();
  // Clusters: vehicles whose times on the span overlap (in order of entry;
  // a backward vehicle's time is its exit, so `vehicles`' order is not it).
  std::vector<WimVehicle*> order;
  for (WimVehicle& v : vs) order.push_back(&v);
  std::stable_sort(order.begin(), order.end(), [&](const WimVehicle* p, const WimVehicle* q) {
    return EntryTime(*p, s.span) < EntryTime(*q, s.span);
  });
  double before = -1e300;  // the previous cluster's last leave
  for (size_t a = 0; a < order.size();) {
    size_t b = a + 1;
    double leave = LeaveTime(*order[a], s.span);
    while (b < order.size() && EntryTime(*order[b], s.span) < leave) leave = std::max(leave, LeaveTime(*order[b++], s.span));
    // The window: the cluster's crossing, padded by up to 0.5 s but not into
    // the neighbours' crossings.
    const double enter = EntryTime(*order[a], s.span);
    const double after = b < order.size() ? EntryTime(*order[b], s.span) : 1e300;
    const double w0 = std::max(enter - 0.5, 0.5 * (before + enter));
    const double w1 = std::min(leave + 0.5, 0.5 * (leave + after));
    const Eigen::Index k0 = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::ceil((w0 - t0) / dt)), 0, n);
    const Eigen::Index k1 = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor((w1 - t0) / dt)) + 1, 0, n);
    const std::vector<WimVehicle*> cluster(order.begin() + a, order.begin() + b);
    if (k1 - k0 > 4) WeighCluster(y, t0, dt, lines, opposite, noise, k0, k1, cluster);
    before = leave;
    a = b;
  }
}

}  // namespace

double EntryTime(const WimVehicle& v, double span) { return v.direction < 0 ? v.time - span / v.speed : v.time; }

double LeaveTime(const WimVehicle& v, double span) {
  return v.direction < 0 ? v.time + Length(v) / v.speed : v.time + (Length(v) + span) / v.speed;
}

void WeighVehicles(const Matrix& y, double t0, double dt, const InfluenceLineTable& lines, const WimSettings& s,
                   std::vector<WimVehicle>* vehicles, const InfluenceLineTable* opposite) {
  WeighVehiclesWithNoise(y, t0, dt, lines, opposite ? *opposite : lines, s, NoiseLevels(y), vehicles);
}

WimStream::WimStream(WimSettings settings, InfluenceLineTable lines, double dt, InfluenceLineTable opposite)
    : s_(std::move(settings)), lines_(std::move(lines)), opposite_(std::move(opposite)), dt_(dt) {
  ValidateWimSettings(s_);
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("wim: the record's time step must be positive");
  if (s_.notch_from_model)
    s_.notch_hz.erase(std::remove_if(s_.notch_hz.begin(), s_.notch_hz.end(), [dt](double f) { return f * dt > 0.4; }),
                      s_.notch_hz.end());
  CheckNotchesBelowNyquist(s_.notch_hz, dt);
  if (static_cast<int>(lines_.channels.size()) != static_cast<int>(s_.channels.size()))
    throw InputError("wim: one influence line per channel");
  if (opposite_.x.empty()) {
    opposite_ = lines_;
  } else if (opposite_.channels != lines_.channels || opposite_.values.rows() != static_cast<Eigen::Index>(opposite_.x.size()) ||
             opposite_.x.size() < 2 || std::abs(opposite_.x.front() - lines_.x.front()) > 1e-9 * s_.span ||
             std::abs(opposite_.x.back() - lines_.x.back()) > 1e-9 * s_.span) {
    throw InputError("wim: the opposite lane's influence lines must have the lane's channels and span");
  }
  // A vehicle matters from its front axle's entry until its last axle has
  // left (vehicle lengths up to 30 m assumed), at the lowest speed.
  const double margin = (s_.span + 30.0) / s_.min_speed + 10.0 * s_.smoothing + 1.0;
  block_rows_ = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::llround(s_.block / dt)));
  margin_rows_ = static_cast<Eigen::Index>(std::ceil(margin / dt));
}

void WimStream::feed(double t0, const Matrix& y) {
  if (y.rows() == 0) return;
  if (y.cols() != static_cast<Eigen::Index>(s_.channels.size()))
    throw InputError("wim: samples with the wrong number of channels");
  if (!started_) {
    time0_ = t0;
    started_ = true;
    buffer_.resize(std::max<Eigen::Index>(1024, y.rows()), y.cols());
  }
  if (rows_ + y.rows() > buffer_.rows())
    buffer_.conservativeResize(std::max(2 * buffer_.rows(), rows_ + y.rows()), Eigen::NoChange);
  buffer_.middleRows(rows_, y.rows()) = y;
  rows_ += y.rows();
  process(false);
}

void WimStream::finish() {
  if (started_) process(true);
}

std::vector<WimVehicle> WimStream::take() {
  std::vector<WimVehicle> v;
  v.swap(out_);
  return v;
}

namespace {

// A tentative axle (see WimVehicle) that carries less than 10 kN or 5% of
// the vehicle was a coincidence of the bridge's vibration: dropped (its
// vehicle then may have one axle left). (Either direction: the second axle
// reaches x = 0 spacing / speed after the first.) True if any was dropped.
bool DropUnloadedTentativeAxles(std::vector<WimVehicle>* vehicles) {
  bool dropped = false;
  for (WimVehicle& v : *vehicles) {
    for (size_t k = v.weights.size(); k-- > 0;) {
      if (k >= v.tentative.size() || !v.tentative[k] || v.weights[k] >= std::max(10e3, 0.05 * v.gross)) continue;
      if (k == 0) {
        if (v.spacing.empty()) continue;
        v.time += v.spacing.front() / v.speed;
        v.spacing.erase(v.spacing.begin());
      } else if (k + 1 < v.weights.size()) {
        v.spacing[k - 1] += v.spacing[k];
        v.spacing.erase(v.spacing.begin() + static_cast<std::ptrdiff_t>(k));
      } else {
        v.spacing.pop_back();
      }
      v.weights.erase(v.weights.begin() + static_cast<std::ptrdiff_t>(k));
      v.event_loads.erase(v.event_loads.begin() + static_cast<std::ptrdiff_t>(k));
      v.tentative.erase(v.tentative.begin() + static_cast<std::ptrdiff_t>(k));
      dropped = true;
    }
    v.tentative.assign(v.tentative.size(), false);  // the rest carry loads: axles
  }
  return dropped;
}

// A vehicle the weighing gives less than half the load its detector events
// show is the bridge's ringing aliased into a train of events (found in the
// opposite lane's detectors after a heavy crossing: events of 64 kN,
// weighed 13 kN); real vehicles weigh 0.85-1.3 times their events on the
// synthetic records (the events include the dynamic part and lose their
// tails below the hysteresis threshold). ASSUMPTION: the factor 0.5 between
// the two.
bool Ghost(const WimVehicle& v) {
  double events = 0.0;
  for (double e : v.event_loads) events += e;
  return !v.weights.empty() && v.gross < 0.5 * events;
}

}  // namespace

// Block b owns the vehicles whose front axle reaches x = 0 in its rows
// [b N, (b + 1) N) and is analysed on the rows [b N - M, (b + 1) N + M) (the
// margin M covers a slow vehicle's whole crossing): its result depends on
// those samples only, however the stream was fed or split (MPI blocks).
std::vector<WimVehicle> WimStream::analyse(Eigen::Index w0, Eigen::Index w1, double* entry_noise,
                                           double* exit_noise) const {
  const Eigen::Index r0 = w0 - buffer_index_, n = w1 - w0;
  const Matrix y = buffer_.middleRows(r0, n);
  const double t0 = time0_ + w0 * dt_;
  const Vector entry =
      SmoothedDerivative(NotchFiltered(y.col(s_.entry_channel), dt_, s_.notch_hz, s_.notch_q), dt_, s_.smoothing);
  const Vector exit =
      -SmoothedDerivative(NotchFiltered(y.col(s_.exit_channel), dt_, s_.notch_hz, s_.notch_q), dt_, s_.smoothing);
  // A candidate vehicle's misfit: weighed alone on the window of its crossing.
  const std::vector<double> noise = NoiseLevels(y);
  auto misfit = [&](WimVehicle v) {
    const double from = EntryTime(v, s_.span) - 0.2, to = LeaveTime(v, s_.span) + 0.2;
    const Eigen::Index k0 = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::ceil((from - t0) / dt_)), 0, n);
    const Eigen::Index k1 = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor((to - t0) / dt_)) + 1, 0, n);
    if (k1 - k0 < 5) return 1e300;
    WeighCluster(y, t0, dt_, lines_, opposite_, noise, k0, k1, {&v});
    return v.fit_rms_percent;
  };
  // The axle events: at the threshold and at half of it (weak: light steer
  // axles the pairing missed), of each sign of each detector. Forward: a
  // rise of the entry channel, a fall of the exit channel; the opposite
  // lane (both_directions): a rise of the exit channel, a fall of the entry
  // channel. Where events of both signs meet on one channel (two lanes' axles
  // over one support), each is marked overlapped.
  struct Events {
    std::vector<DetectedAxle> in, out, weak_in, weak_out;
  };
  auto events = [&](const Vector& in_signal, const Vector& out_signal) {
    return Events{DetectAxleBoxes(in_signal, t0, dt_, s_.threshold), DetectAxleBoxes(out_signal, t0, dt_, s_.threshold),
                  DetectAxleBoxes(in_signal, t0, dt_, 0.5 * s_.threshold),
                  DetectAxleBoxes(out_signal, t0, dt_, 0.5 * s_.threshold)};
  };
  Events forward = events(entry, exit), backward;
  DetectAxleBoxes(entry, t0, dt_, s_.threshold, entry_noise);  // the scales alone, for the limit of detection
  DetectAxleBoxes(exit, t0, dt_, s_.threshold, exit_noise);

  if (s_.both_directions) {
    backward = events(-exit, -entry);
    const double window = 4.0 * s_.smoothing;
    MarkOverlaps(&forward.in, &backward.out, window);
    MarkOverlaps(&forward.out, &backward.in, window);
    MarkOverlaps(&forward.weak_in, &backward.weak_out, window);
    MarkOverlaps(&forward.weak_out, &backward.weak_in, window);
  }
  // One direction's vehicles from its events, in the frame of settings `s`
  // (mirrored: times of the front at x' = 0, i.e. at the far support),
  // turned into times at x = 0 by `to_record`.
  // With two directions, the other lane's events of the other sign stand in
  // for events this lane's axles lost to them (see PairAxles). (The lane's
  // own weak events as fallbacks too were tried: on the synthetic hours they
  // found more light axles on one record and lost vehicles on the other,
  // the ringing's trains aliasing them; not kept.)
  auto find = [&](const Events& e, const Events* other, const WimSettings& s,
                  const std::function<void(WimVehicle*)>& to_record) {
    StandIns stand_ins;
    if (other) stand_ins = {&other->out, &other->in};
    std::vector<WimVehicle> found = PairAxles(
        e.in, e.out, s,
        [&](const WimVehicle& candidate) {
          WimVehicle v = candidate;
          to_record(&v);
          return misfit(v);
        },
        other ? &stand_ins : nullptr);
    RecoverLeadingAxles(e.weak_in, e.weak_out, s, &found);
    for (WimVehicle& v : found) to_record(&v);
    return found;
  };
  std::vector<WimVehicle> vehicles = find(forward, s_.both_directions ? &backward : nullptr, s_, [](WimVehicle*) {});
  if (s_.both_directions) {
    const double span = s_.span;
    for (WimVehicle& v : find(backward, &forward, MirroredSettings(s_), [span](WimVehicle* v) {
           v->direction = -1;
           v->time += span / v->speed;
         }))
      vehicles.push_back(v);
  }
  auto single = [](const WimVehicle& v) { return v.spacing.empty(); };
  vehicles.erase(std::remove_if(vehicles.begin(), vehicles.end(), single), vehicles.end());
  WeighVehiclesWithNoise(y, t0, dt_, lines_, opposite_, s_, noise, &vehicles);
  const bool dropped = DropUnloadedTentativeAxles(&vehicles);
  const size_t before = vehicles.size();
  vehicles.erase(std::remove_if(vehicles.begin(), vehicles.end(), Ghost), vehicles.end());
  if (dropped || vehicles.size() != before) {
    vehicles.erase(std::remove_if(vehicles.begin(), vehicles.end(), single), vehicles.end());
    WeighVehiclesWithNoise(y, t0, dt_, lines_, opposite_, s_, noise, &vehicles);
  }
  // In time order (the directions were found apart, and a dropped leading
  // axle moves its vehicle's time later; the weighing orders by entry itself).
  std::stable_sort(vehicles.begin(), vehicles.end(),
                   [](const WimVehicle& a, const WimVehicle& b) { return a.time < b.time; });
  return vehicles;
}

void WimStream::process(bool final) {
  for (;;) {
    const Eigen::Index owned0 = block_ * block_rows_, owned1 = owned0 + block_rows_;
    const Eigen::Index end = buffer_index_ + rows_;  // one past the last row held
    if (!final && end < owned1 + margin_rows_) return;
    if (final && owned0 >= end) {
      rows_ = 0;
      return;
    }
    const long id = block_base_ + static_cast<long>(block_);
    if (!keep_ || keep_(id)) {
      const Eigen::Index w0 = std::max<Eigen::Index>(0, owned0 - margin_rows_);
      const Eigen::Index w1 = std::min(end, owned1 + margin_rows_);
      const double from = time0_ + (owned0 - 0.5) * dt_, to = time0_ + (owned1 - 0.5) * dt_;
      double entry_noise = NAN, exit_noise = NAN;
      for (WimVehicle& v : analyse(w0, w1, &entry_noise, &exit_noise))
        if (v.time >= from && v.time < to && !v.weights.empty()) {
          v.block = id;
          out_.push_back(v);
        }
      noise_.push_back({id, entry_noise, exit_noise});
    }
    processed_ += static_cast<double>(std::min(owned1, end) - owned0) * dt_;
    ++block_;
    // Keep what the next block's window needs.
    const Eigen::Index keep = std::max<Eigen::Index>(0, owned1 - margin_rows_);
    const Eigen::Index drop = std::clamp<Eigen::Index>(keep - buffer_index_, 0, rows_);
    if (drop > 0) {
      buffer_.topRows(rows_ - drop) = buffer_.middleRows(drop, rows_ - drop).eval();
      rows_ -= drop;
      buffer_index_ += drop;
    }
  }
}

namespace {
double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

double WimStream::entry_detector_noise() const {
  std::vector<double> v;
  for (const BlockNoise& b : noise_) v.push_back(b.entry);
  return Median(v);
}
double WimStream::exit_detector_noise() const {
  std::vector<double> v;
  for (const BlockNoise& b : noise_) v.push_back(b.exit);
  return Median(v);
}

double WimSmallestAxle(const WimSettings& s, const InfluenceLineTable& lines, double dt, bool entry,
                       double detector_noise, double speed) {
  if (!(speed > 0) || !(dt > 0) || lines.x.size() < 2)
    throw InputError("WimSmallestAxle: a positive speed and step and an influence line");
  const int c = entry ? s.entry_channel : s.exit_channel;
  // The unit axle's signal: the line along x = v t, zero off the span, with
  // half a second of zeros either side (the filters' ends).
  const double span = lines.x.back() - lines.x.front();
  const int pad = static_cast<int>(std::ceil(0.5 / dt));
  const int n = static_cast<int>(std::ceil(span / speed / dt)) + 2 * pad;
  Vector y = Vector::Zero(n);
  for (int k = 0; k < n; ++k) {
    const double x = lines.x.front() + (k - pad) * dt * speed;
    if (x < lines.x.front() || x > lines.x.back()) continue;
    const auto it = std::upper_bound(lines.x.begin(), lines.x.end(), x);
    const size_t j = std::min<size_t>(std::max<size_t>(it - lines.x.begin(), 1), lines.x.size() - 1) - 1;
    const double f = (x - lines.x[j]) / (lines.x[j + 1] - lines.x[j]);
    y(k) = (1 - f) * lines.values(static_cast<Eigen::Index>(j), c) + f * lines.values(static_cast<Eigen::Index>(j + 1), c);
  }
  const Vector d = SmoothedDerivative(NotchFiltered(y, dt, s.notch_hz, s.notch_q), dt, s.smoothing);
  const double peak = entry ? d.maxCoeff() : -d.minCoeff();
  return peak > 0 ? s.threshold * detector_noise / peak : INFINITY;
}

void WimStream::set_blocks(long base, std::function<bool(long)> keep) {
  block_base_ = base;
  keep_ = std::move(keep);
}

}  // namespace brvean
