// vehicles[].speed_profile: the trajectory along a piecewise-linear speed
// v(x), against the test's own integration and against the constant
// acceleration the library already has:
// - position, speed, acceleration and time agree with each other (x(t(x)) = x,
//   dx/dt = v(x), dv/dt = v dv/dx by central differences) and the time
//   between knots is the test's Simpson quadrature of dt = dx / v(x);
// - a last segment to speed 0 is driven at the constant deceleration that
//   stops at its end: the same trajectory, to round-off, as `acceleration`
//   with that deceleration, and a run braking to a stop on a beam gives the
//   same responses as that run;
// - both directions, and bad profiles refused by the library.
#include <gtest/gtest.h>

#include <cmath>

#include "brvean/interaction_solver.h"
#include "brvean/trajectory.h"
#include "brvean/validation.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

VehicleConfig Profiled(std::vector<double> x, std::vector<double> v, Direction direction = Direction::kForward) {
  VehicleConfig c;
  c.model = "moving_force";
  c.direction = direction;
  c.speed_profile_x = std::move(x);
  c.speed_profile_v = std::move(v);
  c.speed = c.speed_profile_v.front();
  c.entry_time = 0.4;
  return c;
}

// v(x) of the profile as the test reads it: linear between knots, flat
// outside (the last segment to 0 aside, which these cases avoid).
double SpeedAt(const VehicleConfig& c, double x) {
  const auto& xs = c.speed_profile_x;
  const auto& vs = c.speed_profile_v;
  const double s = c.sign();
  if (s * (x - xs.front()) <= 0) return vs.front();
  for (size_t k = 1; k < xs.size(); ++k)
    if (s * (x - xs[k]) <= 0) return vs[k - 1] + (x - xs[k - 1]) / (xs[k] - xs[k - 1]) * (vs[k] - vs[k - 1]);
  return vs.back();
}

// Time from x0 to x1 along v(x): Simpson's rule on dt/dx = 1 / v over each
// knot interval (the integrand is smooth there), 2000 panels each.
double QuadratureTime(const VehicleConfig& c, double x0, double x1) {
  std::vector<double> cuts = {x0};
  for (double k : c.speed_profile_x)
    if (c.sign() * (k - x0) > 0 && c.sign() * (x1 - k) > 0) cuts.push_back(k);
  cuts.push_back(x1);
  double t = 0;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const int n = 2000;
    const double h = (cuts[i + 1] - cuts[i]) / n;
    double sum = 0;
    for (int j = 0; j <= n; ++j) {
      const double w = j == 0 || j == n ? 1 : (j % 2 ? 4 : 2);
      sum += w / SpeedAt(c, cuts[i] + j * h);
    }
    t += std::abs(sum * h / 3);
  }
  return t;
}

TEST(SpeedProfile, PositionSpeedAndTimeAreConsistent) {
  for (const Direction dir : {Direction::kForward, Direction::kBackward}) {
    const bool fwd = dir == Direction::kForward;
    // Approach 20 m, bridge to 30 m: accelerate, hold, slow down.
    const VehicleConfig c = fwd ? Profiled({-5.0, 8.0, 14.0, 26.0}, {12.0, 20.0, 20.0, 9.0}, dir)
                                : Profiled({46.0, 30.0, 15.0, 2.0}, {25.0, 14.0, 18.0, 18.0}, dir);
    const Trajectory t(c, 20.0, 30.0);
    const double start = fwd ? -20.0 : 50.0;
    EXPECT_DOUBLE_EQ(t.front(0.0), start);
    EXPECT_DOUBLE_EQ(t.front(0.4), start);
    // x(t(x)) = x, and t(x) against the quadrature from the start.
    for (double x = fwd ? -19.0 : 49.0; fwd ? x < 40 : x > -10; x += fwd ? 1.7 : -1.7) {
      const double tx = t.time_at(x);
      EXPECT_NEAR(t.front(tx), x, 1e-9) << x;
      EXPECT_NEAR(tx - 0.4, QuadratureTime(c, start, x), 1e-9) << x;
      // dx/dt = v(x) and the acceleration v dv/dx, by central differences.
      const double h = 1e-5;
      EXPECT_NEAR(t.rate(tx), c.sign() * SpeedAt(c, x), 1e-9 * 25) << x;
      bool at_knot = false;  // where v(x) has a kink the differences straddle it
      for (double k : c.speed_profile_x) at_knot = at_knot || std::abs(k - x) < 0.05;
      if (at_knot) continue;
      EXPECT_NEAR((t.front(tx + h) - t.front(tx - h)) / (2 * h), t.rate(tx), 1e-6) << x;
      EXPECT_NEAR(c.sign() * (t.rate(tx + h) - t.rate(tx - h)) / (2 * h), t.acceleration(tx), 1e-4) << x;
    }
    // Speeds at the knots are the knots' own.
    for (size_t k = 0; k < c.speed_profile_x.size(); ++k)
      EXPECT_NEAR(std::abs(t.rate(t.time_at(c.speed_profile_x[k]))), c.speed_profile_v[k], 1e-9);
  }
}

// A last segment from 15 m/s at x = 5 to 0 at x = 17: the constant
// deceleration 15^2 / (2 * 12) = 9.375 m/s^2 from x = 5. The same as the
// library's `acceleration` for a vehicle that runs at 15 m/s to x = 5 and
// brakes there: compared after that vehicle's braking starts, by time shift.
TEST(SpeedProfile, StoppingSegmentIsConstantDeceleration) {
  const VehicleConfig c = Profiled({-30.0, 5.0, 17.0}, {15.0, 15.0, 0.0});
  const Trajectory t(c, 20.0, 30.0);
  VehicleConfig braking;
  braking.model = "moving_force";
  braking.speed = 15.0;
  braking.acceleration = -9.375;
  const Trajectory b(braking, -5.0, 30.0);  // starts at x = 5 at t = 0
  const double t5 = t.time_at(5.0);
  EXPECT_NEAR(t5, 0.4 + 25.0 / 15.0, 1e-12);
  for (double s = 0.05; s < 3.0; s += 0.05) {
    EXPECT_NEAR(t.front(t5 + s), b.front(s), 1e-9) << s;
    EXPECT_NEAR(t.rate(t5 + s), b.rate(s), 1e-9) << s;
    EXPECT_NEAR(t.acceleration(t5 + s), b.acceleration(s), 1e-9) << s;
  }
  EXPECT_NEAR(t.stop_after(), 25.0 / 15.0 + 2 * 12.0 / 15.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.front(100.0), 17.0);
  EXPECT_TRUE(std::isinf(t.time_at(17.5)));
}

std::string BrakingConfig(const std::string& vehicle, double approach = 0.0) {
  return "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.0e10, mass_per_length: 8000, mesh: {longitudinal: 20}}\n"
         "vehicles: [{model: sprung_mass, mass: 20000, stiffness: 2.0e6, " + vehicle + "}]\n"
         "road: {approach: " + std::to_string(approach) + "}\n"
         "analysis: {time_step: 0.002, free_vibration: 0.5}\n"
         "outputs: {sections: [{name: m, x: 10.0}]}\n";
}

SimulationResult RunText(const std::string& text) {
  return Simulate(ParseConfig(ConfigDocumentFromString(text, "braking_test.yaml")));
}

// Braking to a stop on the bridge: from x = 0 (no approach) at 12 m/s to 0
// at x = 12, i.e. 6 m/s^2, against the library's own constant acceleration
// (`speed: 12, acceleration: -6`, another code path): the same run length
// (the stop after 2 s, then the free vibration), positions, wheel forces and
// moments to round-off, and the vehicle standing at x = 12 at the end. Its
// sprung mass pitches nothing (one axle) but its tyre force feels the
// deceleration through the bridge's motion only: the check is of the
// kinematics through the whole coupled run.
TEST(SpeedProfile, BrakingToAStopOnTheBridge) {
  const SimulationResult profile = RunText(BrakingConfig("speed_profile: [[0.0, 12.0], [12.0, 0.0]]"));
  const SimulationResult accel = RunText(BrakingConfig("speed: 12.0, acceleration: -6.0"));
  ASSERT_EQ(profile.time.size(), accel.time.size());
  const int last = static_cast<int>(profile.time.size()) - 1;
  EXPECT_NEAR(profile.time[last], 2.0 + 0.5, 0.002);
  EXPECT_NEAR(profile.front_x(last, 0), 12.0, 1e-9);
  EXPECT_LE((profile.front_x - accel.front_x).cwiseAbs().maxCoeff(), 1e-9);
  const double m = accel.outputs.cwiseAbs().maxCoeff();
  EXPECT_GT(m, 0.0);
  EXPECT_LE((profile.outputs - accel.outputs).cwiseAbs().maxCoeff(), 1e-7 * m);
  EXPECT_LE((profile.wheel_forces - accel.wheel_forces).cwiseAbs().maxCoeff(), 1e-7 * 20000 * 9.81);
  // With an approach the profile holds 12 m/s before its first knot: it
  // reaches x = 0 after 10 / 12 s and stops at x = 12 2 s later.
  const SimulationResult approach = RunText(BrakingConfig("speed_profile: [[0.0, 12.0], [12.0, 0.0]]", 10.0));
  const int end = static_cast<int>(approach.time.size()) - 1;
  EXPECT_NEAR(approach.time[end], 10.0 / 12.0 + 2.0 + 0.5, 0.002);
  EXPECT_NEAR(approach.front_x(end, 0), 12.0, 1e-9);
}

TEST(SpeedProfile, BadProfilesAreRefused) {
  Config config = ParseConfig(ConfigDocumentFromString(BrakingConfig("speed: 10.0", 10.0), "bad.yaml"));
  auto refused = [&](VehicleConfig v, const std::string& what) {
    config.vehicles[0] = v;
    bool named = false;
    for (const auto& p : ConfigProblems(config)) named = named || p.path.find(what) != std::string::npos;
    EXPECT_TRUE(named) << what;
  };
  VehicleConfig v = config.vehicles[0];
  v.speed_profile_x = {0.0, 5.0, 4.0};
  v.speed_profile_v = {10.0, 10.0, 10.0};
  refused(v, "speed_profile[2]");  // not ascending
  v.speed_profile_x = {0.0, 5.0, 8.0};
  v.speed_profile_v = {10.0, 0.0, 10.0};
  refused(v, "speed_profile[1]");  // a zero inside
  v.speed_profile_v = {10.0, NAN, 10.0};
  refused(v, "speed_profile[1]");
  v.speed_profile_x = {0.0};
  v.speed_profile_v = {10.0};
  refused(v, "speed_profile");
  v.speed_profile_x = {0.0, 5.0};
  v.speed_profile_v = {10.0, 8.0};
  v.acceleration = -1.0;
  refused(v, "acceleration");
}

}  // namespace
}  // namespace brvean
