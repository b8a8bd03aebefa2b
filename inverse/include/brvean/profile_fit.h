// The road's roughness profile as calibration unknowns (calibration
// `fit: profile`): cubic knots along the wheel paths from the start of the
// approach to 1 m past where the last axle leaves the bridge, starting flat,
// with the roughness PSD as prior. For S = A_r Omega^-2 (one-sided) the
// increment over a spacing d has variance 2 pi^2 A_r d, so each difference of
// neighbouring knots (and the first knot itself) is a prior residual
// (z_k+1 - z_k) / sigma, sigma = sqrt(2 pi^2 A_r d).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "brvean/calibration.h"
#include "brvean/config.h"
#include "brvean/road_profile.h"
#include "brvean/trajectory.h"

namespace brvean {

struct ProfileFit {
  RoughnessConfig road;  // model knots: x, zero elevations, the prior's A_r as coefficient
  double spacing = 0.0;  // m between knots
  double sigma = 0.0;    // prior std dev of a knot increment, m
  // One parameter per knot (road_knot set, relative_check off, bounds
  // +-0.2 m), with the prior residuals; `first` is the index the knots will
  // have in the calibration's parameter list (the priors refer to it).
  std::vector<CalibrationParameter> parameters;
  std::vector<PriorResidual> priors;
  // With interleaf friction the record depends on wavelengths down to the
  // roughness band's shortest (they decide when the suspension slips): knots
  // through the TRUE road reproduce the Test 3 record to 9.2% RMS at 0.91 m
  // spacing, 1.39% at 0.11 m (true road 1.29%). Set when a friction vehicle
  // runs on knots coarser than 0.2 m, with the count that gives 0.1 m.
  bool coarse_for_friction = false;
  int knots_for_friction = 0;
};

// `base`: the config the calibration starts from (its roughness gives the
// prior: psd or knots coefficient, ISO 8608 G_d(n0) n0^2, else the seed's
// 0.64e-6); the knots' parameters are named road.roughness.elevation[i].
// (Inline: the config layer builds calibration specs from headers alone and
// does not link the Ceres-based library.)
inline ProfileFit MakeProfileFit(const Config& base, int knots, int first) {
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
  for (const auto& v : base.vehicles) {
    std::vector<const RigidTruckParameters*> bodies = {v.get<RigidTruckParameters>()};
    if (const auto* ts = v.get<TractorSemitrailerParameters>()) bodies = {&ts->tractor, &ts->trailer};
    for (const RigidTruckParameters* t : bodies)
      if (t)
        for (size_t k = 0; k < t->axle_mass.size(); ++k) friction = friction || t->friction(k) > 0;
  }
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
