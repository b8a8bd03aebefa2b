// Where the axles are: a vehicle's axle layout (its axles behind the front
// axle, their static loads and wheel lines) and its trajectory along the
// road. The one place that knows "front axle at x = -approach at the entry
// time, then at the vehicle's speed" (vehicles[].entry_time); the
// simulation, the static influence lines, identification, kinematics and the
// profile fit all ask here.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "brvean/config.h"

namespace brvean {

constexpr double kGravity = 9.81;  // m/s^2

// A static wheel (or axle) load of a vehicle, positioned relative to its front
// axle: x = front_x - offset, on the line y. The offset is signed along x: a
// forward vehicle's wheels are behind its front axle at positive offsets, a
// backward vehicle's at negative ones (its rear is at larger x).
struct WheelLoad {
  int axle = 0;          // 1-based from the front
  std::string side;      // left | right | centre (the driver's left)
  double offset = 0.0;   // x of the front axle minus x of this wheel
  double y = 0.0;
  double force = 0.0;    // N, downward
};

// Static wheel loads of a vehicle: each axle's static load (axle_mass g, or
// axle_load), split equally between the two wheels at centreline_y -/+
// track_width / 2 on a slab-on-girder deck; one load per axle on the axis of a
// beam, or where the model has no track (sprung_mass, moving_force without
// track_width).
std::vector<WheelLoad> StaticWheelLoads(const VehicleConfig& vehicle, const BridgeConfig& bridge);

// The axles of a vehicle, from its static wheel loads: number, offset behind
// the front axle, static load (N), wheel lines and each wheel's share.
struct AxleLine {
  int number = 0;
  double offset = 0.0, load = 0.0;
  std::vector<double> y;      // wheel lines
  std::vector<double> share;  // share of the axle force per wheel
};
struct AxleLayout {
  std::vector<AxleLine> axles;
  // Front to last axle (m): how far behind the front axle the vehicle still loads the road.
  double length() const { return axles.empty() ? 0.0 : std::abs(axles.back().offset); }
};
AxleLayout AxleLayoutOf(const VehicleConfig& vehicle, const BridgeConfig& bridge);

// The front axle's position x(t) along the road (x = 0 at the first support):
// at its start until the entry time, then moving at the vehicle's speed, with
// a constant acceleration along its direction if it has one (a braking
// vehicle stops where its speed reaches 0 and stays), or along its speed
// profile (VehicleConfig::speed_profile_x/v). Forward: from x = -approach
// towards +x; backward: from x = far_end + approach (far_end: where the deck
// ends, BridgeExtent::far_end) towards -x.
//
// A profile segment from distance d0 to d1 with speeds v0, v1 (distance d
// along the direction of travel from the start), v linear in d with slope
// g = (v1 - v0) / (d1 - d0): dt = dd / v gives tau(d) = ln(v(d) / v0) / g,
// and back d(tau) = d0 + v0 (e^(g tau) - 1) / g, v(tau) = v0 e^(g tau),
// acceleration dv/dt = g v. A segment ending at v1 = 0 would take forever
// (tau ~ -ln(v) / |g|): it is driven at the constant deceleration that stops
// at d1, a = -v0^2 / (2 (d1 - d0)) (v^2, not v, linear in d there).
class Trajectory {
 public:
  // `near_end`, `far_end`: the structure's ends along the centre line
  // (BridgeExtent::start() and far_end()): a forward vehicle starts
  // `approach` before the first, a backward one after the second.
  Trajectory(const VehicleConfig& vehicle, double approach, double far_end, double near_end = 0.0);
  // Forward at a constant speed from x = -approach.
  Trajectory(double speed, double entry_time, double approach)
      : start_(-approach), speed_(speed), entry_time_(entry_time) {}
  double front(double t) const { return start_ + sign_ * distance(t > entry_time_ ? t - entry_time_ : 0.0); }
  // dx/dt of the front (and of every axle) at t (negative when backward).
  double rate(double t) const { return t > entry_time_ ? sign_ * speed_at(t - entry_time_) : 0.0; }
  // d^2x/dt^2 along the direction of travel (the vehicle's own acceleration).
  double acceleration(double t) const;
  // A wheel at signed `offset` (WheelLoad::offset): x = front - offset.
  double axle(double t, double offset) const { return front(t) - offset; }
  // When the front axle reaches x (the entry time if it starts there or
  // beyond; infinity if it stops before).
  double time_at(double x) const;
  double speed() const { return speed_; }
  double entry_time() const { return entry_time_; }
  bool backward() const { return sign_ < 0; }
  // Time after entry at which a braking vehicle stops (infinity otherwise).
  double stop_after() const;

 private:
  // A profile's piece from distance d (from the start, along the direction of
  // travel) and time tau (after entry) on: speed v there, speed slope g in
  // d, or (constant_accel) acceleration a; the last piece runs on at v.
  struct Piece {
    double d = 0.0, tau = 0.0, v = 0.0, g = 0.0, a = 0.0;
    bool constant_accel = false;
  };
  int piece_at_time(double tau) const;
  int piece_at_distance(double d) const;
  double piece_distance(const Piece& p, double dtau) const;
  double piece_speed(const Piece& p, double dtau) const;
  double speed_at(double tau) const;
  double distance(double tau) const;
  double start_ = 0.0, sign_ = 1.0, speed_ = 0.0, entry_time_ = 0.0, accel_ = 0.0;
  std::vector<Piece> pieces_;  // a speed profile (empty: speed_ and accel_)
};

// End time of a run: the last axle of the last vehicle leaves the bridge (or
// a braking vehicle stops), then `analysis.free_vibration` seconds.
double SimulationEndTime(const Config& config);

}  // namespace brvean
