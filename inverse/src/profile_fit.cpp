// The roughness profile as calibration unknowns. See profile_fit.h.
#include "brvean/profile_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "brvean/road_profile.h"
#include "brvean/trajectory.h"

namespace brvean {

ProfileFit MakeProfileFit(const Config& base, int knots, int first) {
  ProfileFit fit;
  const RoughnessConfig& rc = base.road.roughness;
  double a_r = 0.64e-6;  // the seed's value (ISO class B) unless the config says otherwise
  if (rc.model == RoughnessModel::kPsd || rc.model == RoughnessModel::kKnots) a_r = rc.coefficient;
  if (rc.model == RoughnessModel::kIso8608) a_r = (rc.gd0 ? *rc.gd0 : RoadProfile::Iso8608Gd0(rc.iso_class)) * 0.01;
  double max_offset = 0;
  for (const auto& v : base.vehicles) max_offset = std::max(max_offset, AxleLayoutOf(v, base.bridge).length());
  const double x0 = -base.road.approach, x1 = base.bridge.extent().length() + max_offset + 1.0;
  fit.spacing = (x1 - x0) / (knots - 1);
  fit.road.model = RoughnessModel::kKnots;
  fit.road.coefficient = a_r;
  for (int i = 0; i < knots; ++i) {
    fit.road.profile_x.push_back(x0 + i * fit.spacing);
    fit.road.profile_elevation.push_back(0.0);
  }
  bool friction = false;
  for (const auto& v : base.vehicles)
    if (const auto* t = v.get<RigidTruckParameters>()) friction = friction || t->interleaf_friction > 0;
  if (friction && fit.spacing > 0.2) {
    fit.coarse_for_friction = true;
    fit.knots_for_friction = static_cast<int>(std::ceil((x1 - x0) / 0.1)) + 1;
  }
  fit.sigma = std::sqrt(2 * M_PI * M_PI * a_r * fit.spacing);
  for (int i = 0; i < knots; ++i) {
    CalibrationParameter cp;
    cp.path = "road.roughness.elevation[" + std::to_string(i) + "]";
    cp.road_knot = i;
    cp.initial = 0.0;
    cp.lower = -0.2;
    cp.upper = 0.2;
    cp.relative_check = false;
    cp.prior_sigma = fit.sigma;
    fit.parameters.push_back(cp);
    fit.priors.push_back({first + i, i == 0 ? -1 : first + i - 1, fit.sigma});
  }
  return fit;
}

}  // namespace brvean
