// The road's roughness profile as calibration unknowns (calibration
// `fit: profile`): cubic knots along the wheel paths from the start of the
// approach to 1 m past where the last axle leaves the bridge, starting flat,
// with the roughness PSD as prior. For S = A_r Omega^-2 (one-sided) the
// increment over a spacing d has variance 2 pi^2 A_r d, so each difference of
// neighbouring knots (and the first knot itself) is a prior residual
// (z_k+1 - z_k) / sigma, sigma = sqrt(2 pi^2 A_r d).
#pragma once

#include <vector>

#include "brvean/calibration.h"
#include "brvean/config.h"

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
ProfileFit MakeProfileFit(const Config& base, int knots, int first);

}  // namespace brvean
