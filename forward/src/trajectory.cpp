// Axle layouts and trajectories. See trajectory.h.
#include "brvean/trajectory.h"

#include <algorithm>
#include <cmath>

#include "brvean/vehicle.h"

namespace brvean {

std::vector<WheelLoad> StaticWheelLoads(const VehicleConfig& v, const BridgeConfig& bridge) {
  std::vector<double> offsets, forces, track_widths;
  VehicleModelOf(v).static_axles(v, &offsets, &forces, &track_widths);
  const bool beam = bridge.type == BridgeType::kBeam;
  const double cy = v.centreline_y.value_or(beam ? 0.0 : bridge.width / 2);
  std::vector<WheelLoad> loads;
  for (size_t a = 0; a < offsets.size(); ++a) {
    const int axle = static_cast<int>(a) + 1;
    // Backward: the offsets point to +x and the driver's left is at +y.
    const double s = v.sign(), track_width = track_widths[a];
    if (beam || track_width == 0.0) {
      loads.push_back({axle, "centre", s * offsets[a], cy, forces[a]});
    } else {
      loads.push_back({axle, "left", s * offsets[a], cy - s * track_width / 2, forces[a] / 2});
      loads.push_back({axle, "right", s * offsets[a], cy + s * track_width / 2, forces[a] / 2});
    }
  }
  return loads;
}

AxleLayout AxleLayoutOf(const VehicleConfig& vehicle, const BridgeConfig& bridge) {
  AxleLayout layout;
  std::vector<AxleLine>& axles = layout.axles;
  for (const auto& w : StaticWheelLoads(vehicle, bridge)) {
    if (axles.empty() || axles.back().number != w.axle) axles.push_back({w.axle, w.offset, 0.0, {}, {}});
    axles.back().y.push_back(w.y);
    axles.back().share.push_back(w.force);
    axles.back().load += w.force;
  }
  for (auto& a : axles)
    for (double& s : a.share) s /= a.load;
  return layout;
}

Trajectory::Trajectory(const VehicleConfig& vehicle, double approach, double far_end, double near_end)
    : start_(vehicle.direction == Direction::kBackward ? far_end + approach : near_end - approach),
      sign_(vehicle.sign()),
      speed_(vehicle.speed),
      entry_time_(vehicle.entry_time),
      accel_(vehicle.acceleration) {
  if (!vehicle.has_speed_profile()) return;
  accel_ = 0.0;
  const std::vector<double>& x = vehicle.speed_profile_x;
  const std::vector<double>& v = vehicle.speed_profile_v;
  const size_t n = std::min(x.size(), v.size());
  // The knots as distances from the start; a stretch behind the start is
  // cut off at d = 0 with the speed there (v, or on a stopping segment v^2,
  // linear in d).
  std::vector<double> dd = {0.0}, vv = {n ? v[0] : 0.0};
  for (size_t k = 0; k < n; ++k) {
    const double d = sign_ * (x[k] - start_);
    if (d <= 0) {
      vv[0] = v[k];
      continue;
    }
    if (dd.size() == 1 && k > 0 && sign_ * (x[k - 1] - start_) < 0) {
      const double d0 = sign_ * (x[k - 1] - start_), s = -d0 / (d - d0);
      vv[0] = v[k] == 0.0 ? std::sqrt((1 - s) * v[k - 1] * v[k - 1]) : v[k - 1] + s * (v[k] - v[k - 1]);
    }
    dd.push_back(d);
    vv.push_back(v[k]);
  }
  speed_ = vv[0];
  double tau = 0;
  for (size_t i = 0; i + 1 < dd.size(); ++i) {
    Piece p;
    p.d = dd[i], p.tau = tau, p.v = vv[i];
    const double length = dd[i + 1] - dd[i], v1 = vv[i + 1];
    if (p.v <= 0.0) {  // stopped here (the library allows a zero speed only at the last knot)
      pieces_.push_back(p);
      break;
    }
    if (v1 == 0.0) {
      p.constant_accel = true;
      p.a = -p.v * p.v / (2 * length);
      tau += 2 * length / p.v;
    } else if (v1 == p.v) {
      tau += length / p.v;
    } else {
      p.g = (v1 - p.v) / length;
      tau += std::log(v1 / p.v) / p.g;
    }
    pieces_.push_back(p);
    if (i + 2 == dd.size()) {
      Piece last;
      last.d = dd[i + 1], last.tau = tau, last.v = v1;
      pieces_.push_back(last);
    }
  }
  if (pieces_.empty()) {  // one knot, or a start at or past the stop: runs on at that speed
    Piece only;
    only.v = vv[0];
    pieces_.push_back(only);
  }
}

int Trajectory::piece_at_time(double tau) const {
  int k = 0;
  while (k + 1 < static_cast<int>(pieces_.size()) && pieces_[k + 1].tau <= tau) ++k;
  return k;
}

int Trajectory::piece_at_distance(double d) const {
  int k = 0;
  while (k + 1 < static_cast<int>(pieces_.size()) && pieces_[k + 1].d <= d) ++k;
  return k;
}

double Trajectory::piece_distance(const Piece& p, double dtau) const {
  if (p.constant_accel) {
    dtau = std::min(dtau, -p.v / p.a);
    return p.d + p.v * dtau + 0.5 * p.a * dtau * dtau;
  }
  if (p.g != 0.0) return p.d + p.v * std::expm1(p.g * dtau) / p.g;
  return p.d + p.v * dtau;
}

double Trajectory::piece_speed(const Piece& p, double dtau) const {
  if (p.constant_accel) return std::max(0.0, p.v + p.a * dtau);
  if (p.g != 0.0) return p.v * std::exp(p.g * dtau);
  return p.v;
}

double Trajectory::speed_at(double tau) const {
  if (pieces_.empty()) return accel_ == 0.0 ? speed_ : std::max(0.0, speed_ + accel_ * tau);
  const Piece& p = pieces_[piece_at_time(tau)];
  return piece_speed(p, tau - p.tau);
}

double Trajectory::distance(double tau) const {
  if (pieces_.empty()) {
    if (accel_ == 0.0) return speed_ * tau;
    tau = std::min(tau, stop_after());
    return speed_ * tau + 0.5 * accel_ * tau * tau;
  }
  const Piece& p = pieces_[piece_at_time(tau)];
  return piece_distance(p, tau - p.tau);
}

double Trajectory::acceleration(double t) const {
  if (!(t > entry_time_)) return 0.0;
  const double tau = t - entry_time_;
  if (pieces_.empty()) return speed_at(tau) > 0 ? accel_ : 0.0;
  const Piece& p = pieces_[piece_at_time(tau)];
  const double v = piece_speed(p, tau - p.tau);
  if (p.constant_accel) return v > 0 ? p.a : 0.0;
  return p.g * v;
}

double Trajectory::time_at(double x) const {
  const double d = sign_ * (x - start_);
  if (pieces_.empty()) {
    if (accel_ == 0.0) return entry_time_ + d / speed_;
    if (d <= 0) return entry_time_;
    const double disc = speed_ * speed_ + 2 * accel_ * d;
    if (disc < 0) return INFINITY;
    return entry_time_ + 2 * d / (speed_ + std::sqrt(disc));
  }
  if (d <= 0) return entry_time_;
  const int k = piece_at_distance(d);
  const Piece& p = pieces_[k];
  const double s = d - p.d;
  if (p.v <= 0.0) return INFINITY;  // stopped before x
  if (p.constant_accel) return entry_time_ + p.tau + 2 * s / (p.v + std::sqrt(std::max(0.0, p.v * p.v + 2 * p.a * s)));
  if (p.g != 0.0) return entry_time_ + p.tau + std::log1p(p.g * s / p.v) / p.g;
  return entry_time_ + p.tau + s / p.v;
}

double Trajectory::stop_after() const {
  if (pieces_.empty()) return accel_ < 0 ? -speed_ / accel_ : INFINITY;
  return pieces_.back().v <= 0.0 ? pieces_.back().tau : INFINITY;
}

double SimulationEndTime(const Config& c) {
  double end = 0;
  const BridgeExtent extent = c.bridge.extent();
  // The last axle leaves the deck: forward past far_end, backward past -overhang.
  // From the start to where the last axle has left: forward from
  // start() - approach past far_end, backward from far_end + approach past near_end.
  const double run = c.road.approach + extent.far_end() - extent.near_end();
  for (const auto& v : c.vehicles) {
    const double length = v.direction == Direction::kBackward ? run : c.road.approach + extent.far_end() - extent.start();
    const double vehicle = AxleLayoutOf(v, c.bridge).length();
    if (v.acceleration == 0.0 && !v.has_speed_profile()) {
      end = std::max(end, v.entry_time + (length + vehicle) / v.speed);
      continue;
    }
    // Where the front is when the last axle has left, reached at time_at
    // (infinity if the vehicle stops first: then when it stops).
    const Trajectory t(v, c.road.approach, extent.far_end(), extent.start());
    const double exit = v.direction == Direction::kBackward ? extent.near_end() - vehicle : extent.far_end() + vehicle;
    const double leave = t.time_at(exit);
    end = std::max(end, std::isfinite(leave) ? leave : v.entry_time + t.stop_after());
  }
  return end + c.analysis.free_vibration;
}

}  // namespace brvean
