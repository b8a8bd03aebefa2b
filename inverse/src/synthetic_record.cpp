// Synthetic records. See synthetic_record.h.
#include "brvean/synthetic_record.h"

#include <cmath>
#include <random>

#include "brvean/errors.h"

namespace brvean {

std::vector<double> RecordNoiseLevels(const MeasuredRecord& clean, double e_p) {
  std::vector<double> level;
  for (Eigen::Index c = 0; c < clean.values.cols(); ++c) level.push_back(e_p * clean.values.col(c).cwiseAbs().mean());
  return level;
}

void AddRecordNoise(MeasuredRecord* r, double e_p, unsigned long long seed) {
  if (e_p <= 0) return;
  AddNoiseLevels(r, RecordNoiseLevels(*r, e_p), seed);
}

void AddNoiseLevels(MeasuredRecord* r, const std::vector<double>& levels, unsigned long long seed) {
  if (levels.size() != static_cast<size_t>(r->values.cols()))
    throw InputError("AddNoiseLevels: one noise level per channel (" + std::to_string(r->values.cols()) + ")");
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };  // (0, 1)
  for (Eigen::Index c = 0; c < r->values.cols(); ++c) {
    const double level = levels[c];
    for (Eigen::Index k = 0; k < r->values.rows(); ++k) {
      const double g = std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform());
      r->values(k, c) += level * g;
    }
  }
}

MeasuredRecord MakeSyntheticRecord(const SimulationResult& run, const std::vector<std::string>& channels,
                                   double rate_hz, double e_p, unsigned long long seed) {
  MeasuredRecord r;
  r.file = "(synthetic)";
  r.channels = channels;
  const double dt = 1.0 / rate_hz;
  const int n = static_cast<int>(std::floor(run.time.back() / dt + 1e-9)) + 1;
  for (int k = 0; k < n; ++k) r.time.push_back(k * dt);
  r.values = Matrix::Zero(n, static_cast<int>(channels.size()));
  r.values = SampleChannels(run, r, 0.0);
  AddRecordNoise(&r, e_p, seed);
  return r;
}

}  // namespace brvean
