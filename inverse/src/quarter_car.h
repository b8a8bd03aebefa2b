// The linear quarter car of the vehicle prior (vehicle_prior.cpp): its
// tyre-force autocorrelation at any lags. Internal to inverse/.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "brvean/force_identification.h"

namespace brvean::identification {

class QuarterCarCorrelation {
 public:
  // valid() is false for a car that is not a stable one with a positive
  // tyre stiffness (QuarterCarForceAutocorrelation's conditions).
  QuarterCarCorrelation(const QuarterCarSpectrum& car, double dt);
  bool valid() const { return valid_; }
  // R(|offset + m dt|) for m = m_lo .. m_hi (R(0) = 1; R is even).
  std::vector<double> at(double offset, int m_lo, int m_hi) const;

 private:
  // R(q dt + r) for q = 0 .. count - 1, 0 <= r < dt.
  std::vector<double> sequence(double r, int count) const;
  Eigen::Matrix4d f_, cov_, step_;
  double dt_ = 0.0;
  bool valid_ = false;
};

}  // namespace brvean::identification
