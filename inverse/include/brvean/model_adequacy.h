// Whether a fitted model explains a record (docs/calibration.md, "Field
// records: model error"): the residual against the record's own noise.
//
// A fit that leaves white noise of the record's level is adequate; one whose
// residual is larger and smooth (correlated from sample to sample) is
// fitting model error: the structure is not the model (end fixity, kerbs,
// gauge factors, lateral position), and what the fit returns carries bias
// its noise-only uncertainties do not show.
//
// The noise is estimated from the residual itself, by its second
// differences: for white noise e, var(e[k+1] - 2 e[k] + e[k-1]) = 6 var(e),
// while a smooth misfit m (a quasi-static shape, a few Hz of dynamics at a
// rate of 100 Hz or more) is nearly removed by them: the gain of the second
// difference at frequency f is (2 sin(pi f / rate))^2, 0.035 at f = 6 Hz and
// 200 Hz. A robust scale (1.4826 x the median absolute deviation) keeps
// spikes and clipped samples from inflating it. ASSUMPTION: the noise is
// white at the record's rate (a noise with most of its power at low
// frequency is counted as model error).
#pragma once

#include <string>
#include <vector>

#include "brvean/errors.h"
#include "brvean/linear_algebra.h"

namespace brvean {

struct ChannelAdequacy {
  std::string name;
  double noise_estimate = 0.0;  // SI, from the residual's second differences
  double noise_stated = 0.0;    // SI, the record's stated noise (0: none)
  double residual_rms = 0.0;    // SI
  double ratio = 0.0;           // residual_rms / noise_estimate (about 1 when adequate)
  double lag1_autocorrelation = 0.0;  // of the residual (about 0 for white noise, near 1 for model error)
};

struct ModelAdequacy {
  std::vector<ChannelAdequacy> channels;
  // The largest channel's ratio; sqrt(1 + r^2) for a smooth misfit of r
  // times the noise's RMS.
  double ratio = 0.0;
  double threshold = 0.0;
  bool adequate = true;
  std::string warning;  // empty when adequate
};

// The misfit ratio above which the model is said not to explain the
// record: 1.5 flags a smooth misfit above 1.1 times the noise (sqrt(1 +
// 1.12^2) = 1.5) and leaves a white residual (whose ratio is 1 within a
// few percent over a few hundred samples) alone. ASSUMPTION: chosen between
// the two, not tuned on a benchmark.
constexpr double kAdequacyThreshold = 1.5;

// `measured` and `fitted`: samples x channels on one time base, SI.
// `stated_noise`: per channel std dev per sample (SI), or empty. `what`
// names the fit in the warning ("calibration", "identification").
// InputError when the shapes disagree or there are fewer than 8 samples.
ModelAdequacy AssessAdequacy(const std::vector<std::string>& channels, const Matrix& measured, const Matrix& fitted,
                             const std::vector<double>& stated_noise, const std::string& what);

}  // namespace brvean
