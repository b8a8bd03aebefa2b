// The residual against the record's own noise. See model_adequacy.h.
#include "brvean/model_adequacy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"

namespace brvean {
namespace {

double Median(std::vector<double> v) {
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  return v[h];
}

// 1.4826 MAD / sqrt(6) of the second differences: the white noise's std dev.
double SecondDifferenceNoise(const Vector& e) {
  std::vector<double> d2;
  d2.reserve(e.size());
  for (Eigen::Index k = 1; k + 1 < e.size(); ++k) d2.push_back(e(k + 1) - 2 * e(k) + e(k - 1));
  const double m = Median(d2);
  for (double& v : d2) v = std::abs(v - m);
  return 1.4826 * Median(d2) / std::sqrt(6.0);
}

}  // namespace

ModelAdequacy AssessAdequacy(const std::vector<std::string>& channels, const Matrix& measured, const Matrix& fitted,
                             const std::vector<double>& stated_noise, const std::string& what) {
  const Eigen::Index n = measured.rows(), nc = measured.cols();
  if (fitted.rows() != n || fitted.cols() != nc || static_cast<Eigen::Index>(channels.size()) != nc ||
      (!stated_noise.empty() && static_cast<Eigen::Index>(stated_noise.size()) != nc))
    throw InputError("model adequacy: the record, the fit and the channel names must have one column per channel");
  if (n < 8) throw InputError("model adequacy: needs at least 8 samples (got " + std::to_string(n) + ")");
  ModelAdequacy a;
  a.threshold = kAdequacyThreshold;
  std::string worst;
  for (Eigen::Index c = 0; c < nc; ++c) {
    ChannelAdequacy ch;
    ch.name = channels[c];
    const Vector e = measured.col(c) - fitted.col(c);
    ch.noise_estimate = SecondDifferenceNoise(e);
    ch.noise_stated = stated_noise.empty() ? 0.0 : stated_noise[c];
    ch.residual_rms = std::sqrt(e.squaredNorm() / static_cast<double>(n));
    // A residual of exact zeros (a noise-free record of the model itself)
    // is adequate by definition; a floor of the signal's round-off keeps the
    // ratio finite on one that is smooth and tiny.
    const double floor = 1e-12 * std::sqrt(measured.col(c).squaredNorm() / static_cast<double>(n));
    ch.ratio = ch.residual_rms <= floor ? 1.0 : ch.residual_rms / std::max(ch.noise_estimate, floor);
    const double e2 = e.squaredNorm();
    ch.lag1_autocorrelation = e2 > 0 ? e.head(n - 1).dot(e.tail(n - 1)) / e2 : 0.0;
    if (ch.ratio > a.ratio) {
      a.ratio = ch.ratio;
      worst = ch.name;
    }
    a.channels.push_back(ch);
  }
  a.adequate = !(a.ratio > a.threshold);
  if (!a.adequate) {
    const ChannelAdequacy* w = nullptr;
    for (const auto& ch : a.channels)
      if (ch.name == worst) w = &ch;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "the model does not explain the record: the %s's residual on %s is %.3g times the record's noise "
                  "(%.3g, from its second differences; threshold %.3g) and correlated from sample to sample "
                  "(lag-1 autocorrelation %.2f): model error, not noise, so the results carry a bias their "
                  "uncertainties do not show; calibrate the bridge (supports, stiffness, gauge gains) until this "
                  "passes",
                  what.c_str(), worst.c_str(), a.ratio, w->noise_estimate, a.threshold, w->lag1_autocorrelation);
    a.warning = buf;
  }
  return a;
}

}  // namespace brvean
