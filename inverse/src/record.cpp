// Records against runs. See record.h.
#include "brvean/record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"

namespace brvean {

std::vector<double> ChannelNoise(const MeasuredRecord& record, int block) {
  const int nc = static_cast<int>(record.channels.size()),
            nr = static_cast<int>(record.values.rows());
  std::vector<double> sigma(nc);
  for (int c = 0; c < nc; ++c) {
    sigma[c] = record.noise.empty() ? 0.01 * std::sqrt(record.values.col(c).squaredNorm() / nr)
                                    : record.noise[c] / std::sqrt(static_cast<double>(block));
    if (!(sigma[c] > 0))
      throw InputError(record.file + ": channel '" + record.channels[c] + "' is all zeros");
  }
  return sigma;
}

double UniformTimeStep(const std::vector<double>& time, const std::vector<int>& lines,
                       const std::string& file, const std::string& why) {
  const size_t n = time.size();
  if (n < 2) throw InputError(file + ": needs at least two samples");
  std::vector<double> steps(n - 1);
  for (size_t k = 1; k < n; ++k) steps[k - 1] = time[k] - time[k - 1];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double dt = sorted[sorted.size() / 2];
  for (size_t k = 1; k < n; ++k)
    if (!(std::abs(steps[k - 1] - dt) <= 1e-3 * dt)) {
      char what[160];
      std::snprintf(what, sizeof what,
                    " (a step of %.6g s after %.6g s; the record's step is %.6g s)", steps[k - 1],
                    time[k - 1], dt);
      throw InputError(file + ":" +
                       std::to_string(k < lines.size() ? lines[k] : static_cast<int>(k) + 2) +
                       ": " + why + what);
    }
  return dt;
}

namespace {

// Why channel c cannot be used, or empty.
std::string ChannelDefect(const Vector& v) {
  const Eigen::Index n = v.size();
  if (n < 8) return "";  // too short to judge: the record's own checks speak
  const double hi = v.maxCoeff(), lo = v.minCoeff();
  if (!(hi > lo)) return "dead: every sample reads " + std::to_string(hi);
  const double tol = 1e-9 * (hi - lo);
  const Eigen::Index need = std::max<Eigen::Index>(5, n / 200);
  for (const double extreme : {hi, lo}) {
    // A noise-free record rests at exactly its first (or last) value before
    // the truck arrives: flat, at an extreme, and not a limit.
    if (std::abs(extreme - v(0)) <= tol || std::abs(extreme - v(n - 1)) <= tol) continue;
    Eigen::Index at = 0, run = 0, longest = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const bool flat = std::abs(v(k) - extreme) <= tol;
      at += flat;
      run = flat ? run + 1 : 0;
      longest = std::max(longest, run);
    }
    if (at >= need && longest >= 3) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "clipped: %ld samples at its %s value %.6g (%ld in a row), a recorder's limit",
                    static_cast<long>(at), extreme == hi ? "largest" : "smallest", extreme,
                    static_cast<long>(longest));
      return buf;
    }
  }
  return "";
}

}  // namespace

bool HasUnusableChannels(const MeasuredRecord& record) {
  for (Eigen::Index c = 0; c < record.values.cols(); ++c)
    if (!ChannelDefect(record.values.col(c)).empty()) return true;
  return false;
}

std::vector<std::string> ScreenChannels(MeasuredRecord* record) {
  std::vector<std::string> warnings;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index c = 0; c < record->values.cols(); ++c) {
    const std::string why = ChannelDefect(record->values.col(c));
    if (why.empty())
      keep.push_back(c);
    else
      warnings.push_back(record->file + ": channel '" + record->channels[c] + "' is " + why +
                         ": left out");
  }
  if (keep.empty())
    throw InputError(record->file + ": no usable channel (" + warnings.front() + ")");
  if (keep.size() == static_cast<size_t>(record->values.cols())) return warnings;
  Matrix values(record->values.rows(), static_cast<Eigen::Index>(keep.size()));
  std::vector<std::string> channels;
  std::vector<double> noise;
  for (size_t k = 0; k < keep.size(); ++k) {
    values.col(static_cast<Eigen::Index>(k)) = record->values.col(keep[k]);
    channels.push_back(record->channels[keep[k]]);
    if (!record->noise.empty()) noise.push_back(record->noise[keep[k]]);
  }
  record->values = std::move(values);
  record->channels = std::move(channels);
  record->noise = std::move(noise);
  return warnings;
}

RecordSampling SamplingOf(const SimulationResult& run, const MeasuredRecord& record, double shift) {
  RecordSampling r;
  for (const auto& ch : record.channels) {
    int column = -1;
    for (size_t c = 0; c < run.output_columns.size() && column < 0; ++c)
      if (OutputColumnMatches(run.output_columns[c], ch)) column = static_cast<int>(c);
    if (column < 0)
      throw InputError(record.file + ": channel '" + ch + "' is not an output of the config");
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
