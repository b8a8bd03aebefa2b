// Road surface roughness along the wheel paths (seed paper 3.1, Eqs. 17-18):
// one profile, fully correlated across the deck width, covering the approach,
// the span and the run-off.
//
// Synthesis (spectral representation, Shinozuka; the seed's Eq. 18 in space):
//   r(x) = sum_n a_n cos(2 pi Omega_n x - theta_n),  Omega_n = Omega_min + dOmega (n - 1/2)
//   (mid-points; the seed writes n - 1, see road_profile.cpp),
//   a_n = sqrt(2 S(Omega_n) dOmega) for a one-sided S (default), or
//   a_n = sqrt(4 S(Omega_n) dOmega) for a two-sided S (Eq. 18 as printed),
// with theta_n uniform on [0, 2 pi) from a seeded 64-bit Mersenne twister
// (bit-exact on every machine). S(Omega) = A_r Omega^-n (psd) or
// G_d(n0) (Omega/n0)^-2 with n0 = 0.1 cycles/m (ISO 8608).
// The profile is tabulated at a spacing of 1/(16 Omega_max) (at most 2 cm)
// and read by cubic Hermite interpolation. A half-cosine taper over the first
// `taper` metres after `start` brings vehicles that start at rest smoothly onto
// the rough road. With `tyre_patch` L the tabulated profile is replaced by its
// moving average over L (the tyre's contact length: a wavelength lambda is
// scaled by sinc(pi L / lambda)), TyrePatchAverage.
#pragma once

#include <vector>

#include "brvean/config.h"

namespace brvean {

// The moving average of a profile tabulated at spacing dx over a window of
// `length` (rounded to an even number of intervals, at least 2).
std::vector<double> TyrePatchAverage(const std::vector<double>& raw, double dx, double length);

// A feature's elevation at x (m, upward; config.h RoadFeature).
double FeatureElevation(const RoadFeature& f, double x);

class RoadProfile {
 public:
  RoadProfile() = default;  // flat road
  // Profile over [start, end] (m, x along the road, bridge from 0 to span),
  // rising from flat over `taper` m after start (and falling to flat over
  // `end_taper` m before end: where backward vehicles start).
  RoadProfile(const RoughnessConfig& config, double start, double end, double taper, double end_taper = 0.0);

  // Elevation (m, upward positive) and its slope d/dx at x. Flat outside range.
  double elevation(double x) const;
  double slope(double x) const;
  bool flat() const { return values_.empty(); }
  double spacing() const { return dx_; }

  // ISO 8608 geometric-mean G_d(n0) of a class, m^3 (A: 16e-6 ... H: 262144e-6).
  static double Iso8608Gd0(const std::string& iso_class);

 private:
  double start_ = 0.0, dx_ = 0.0;
  std::vector<double> values_, slopes_;
};

}  // namespace brvean
