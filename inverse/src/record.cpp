// Records against runs. See record.h.
#include "brvean/record.h"

#include <algorithm>
#include <cmath>

#include "brvean/errors.h"

namespace brvean {

std::vector<double> ChannelNoise(const MeasuredRecord& record, int block) {
  const int nc = static_cast<int>(record.channels.size()), nr = static_cast<int>(record.values.rows());
  std::vector<double> sigma(nc);
  for (int c = 0; c < nc; ++c) {
    sigma[c] = record.noise.empty() ? 0.01 * std::sqrt(record.values.col(c).squaredNorm() / nr)
                                    : record.noise[c] / std::sqrt(static_cast<double>(block));
    if (!(sigma[c] > 0)) throw InputError(record.file + ": channel '" + record.channels[c] + "' is all zeros");
  }
  return sigma;
}

RecordSampling SamplingOf(const SimulationResult& run, const MeasuredRecord& record, double shift) {
  RecordSampling r;
  for (const auto& ch : record.channels) {
    int column = -1;
    for (size_t c = 0; c < run.output_columns.size() && column < 0; ++c)
      if (OutputColumnMatches(run.output_columns[c], ch)) column = static_cast<int>(c);
    if (column < 0) throw InputError(record.file + ": channel '" + ch + "' is not an output of the config");
    r.columns.push_back(column);
  }
  const int n = static_cast<int>(run.time.size());
  const double t0 = run.time.front(), dt = n > 1 ? run.time[1] - run.time[0] : 1.0;
  for (Eigen::Index k = 0; k < record.values.rows(); ++k) {
    const double u = std::clamp((record.time[k] + shift - t0) / dt, 0.0, n - 1.0);
    r.step.push_back(std::min(static_cast<int>(u), n - 2));
    r.frac.push_back(u - r.step.back());
  }
  return r;
}

Matrix SampleChannels(const SimulationResult& run, const MeasuredRecord& record, double shift) {
  const RecordSampling at = SamplingOf(run, record, shift);
  Matrix out(record.values.rows(), static_cast<int>(at.columns.size()));
  for (Eigen::Index k = 0; k < record.values.rows(); ++k) {
    const int i = at.step[k];
    const double s = at.frac[k];
    for (size_t c = 0; c < at.columns.size(); ++c)
      out(k, c) = (1 - s) * run.outputs(i, at.columns[c]) + s * run.outputs(i + 1, at.columns[c]);
  }
  return out;
}

}  // namespace brvean
