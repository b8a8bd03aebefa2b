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

double SimulationEndTime(const Config& c) {
  double end = 0;
  const BridgeExtent extent = c.bridge.extent();
  // The last axle leaves the deck: forward past far_end, backward past -overhang.
  const double run = c.road.approach + extent.far_end() + extent.overhang();
  for (const auto& v : c.vehicles) {
    const double length = v.direction == Direction::kBackward ? run : c.road.approach + extent.far_end();
    const double vehicle = AxleLayoutOf(v, c.bridge).length();
    if (v.acceleration == 0.0) {
      end = std::max(end, v.entry_time + (length + vehicle) / v.speed);
      continue;
    }
    // Where the front is when the last axle has left, reached at time_at
    // (infinity if the vehicle stops first: then when it stops).
    const Trajectory t(v, c.road.approach, extent.far_end());
    const double exit = v.direction == Direction::kBackward ? -extent.overhang() - vehicle : extent.far_end() + vehicle;
    const double leave = t.time_at(exit);
    end = std::max(end, std::isfinite(leave) ? leave : v.entry_time + t.stop_after());
  }
  return end + c.analysis.free_vibration;
}

}  // namespace brvean
