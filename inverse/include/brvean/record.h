// A measured record and how the model is compared with it: the channels'
// noise (the one weighting rule of calibration, identification and Moses'
// weighing) and the model's response at the record's times.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/linear_algebra.h"

namespace brvean {

// A measured record in SI units, on its own time base.
struct MeasuredRecord {
  std::string file;
  std::vector<double> time;
  std::vector<std::string> channels;  // output names, or output columns (moment:<name>, ...)
  Matrix values;                      // samples x channels, SI
  std::vector<double> noise;          // per channel std dev (SI); empty: 1% of channel RMS
  std::vector<int> lines;             // file line of each sample, for messages (may be empty)
};

// Whether the output column `column` (kind:name, as in response.csv) is the
// record channel `channel` (the name, or the whole column).
inline bool OutputColumnMatches(const std::string& column, const std::string& channel) {
  return column == channel || column.compare(column.find(':') + 1, std::string::npos, channel) == 0;
}

// Each channel's noise std dev per sample (SI): the stated one
// (measured.noise), or, where none is stated, 1% of the channel's RMS (a
// scale, not an estimate of the noise: the evidence-based identification
// estimates the noise itself, as a multiple of this). For means of `block`
// samples (identification's resampling) a stated noise is divided by
// sqrt(block). InputError for a channel of zeros.
std::vector<double> ChannelNoise(const MeasuredRecord& record, int block = 1);

// How a record's samples are read off a run (model time = record time +
// shift, linear interpolation between steps step[k] and step[k] + 1 with
// weight frac[k] on the second), and the run's output column of each channel.
// InputError for a channel that is not an output of the run.
struct RecordSampling {
  std::vector<int> columns, step;
  std::vector<double> frac;
};
RecordSampling SamplingOf(const SimulationResult& run, const MeasuredRecord& record, double shift);

// The step of a uniformly sampled time column: the median step, and
// InputError naming the file and line of the first sample whose step differs
// from it by more than 0.1% (a gap, a repeated or missing sample). `lines`:
// file line of each sample (may be empty: then sample k is line k + 2).
double UniformTimeStep(const std::vector<double>& time, const std::vector<int>& lines,
                       const std::string& file,
                       const std::string& why = "time step is not uniform");

// Leaves out the channels a field record cannot use, each with a warning
// naming it and why: dead (every sample the same value) or clipped (a flat
// top or bottom: at least max(5, 0.5% of the samples) at the channel's
// extreme, at least 3 of them in a row: a recorder's or amplifier's limit;
// not an extreme that equals the first or last sample, where a noise-free
// record rests).
// The stated noise follows its channel. InputError when no channel is left.
std::vector<std::string> ScreenChannels(MeasuredRecord* record);
// Whether ScreenChannels would leave any channel out (the record unchanged).
bool HasUnusableChannels(const MeasuredRecord& record);

// Undoes per-channel gains and offsets known from a calibration (calibrate's
// channel_gains / channel_offsets: the model's channel = gain x response +
// offset): channel c becomes (value - offset_c) / gain_c, and a stated noise
// noise_c / gain_c. Either list may be empty (none); otherwise one value per
// channel, SI. InputError for a count that is not the channel count, a gain
// that is not positive and finite, or an offset that is not finite.
// Inline: the config layer applies it as it reads a record, without
// linking the inverse library.
inline void CorrectChannels(MeasuredRecord* record, const std::vector<double>& gains,
                            const std::vector<double>& offsets) {
  const size_t n = record->channels.size();
  for (const auto& [v, what] : {std::pair{&gains, "gains"}, std::pair{&offsets, "offsets"}})
    if (!v->empty() && v->size() != n)
      throw InputError(std::string("channel ") + what + ": expected " + std::to_string(n) +
                       " values (one per channel), got " + std::to_string(v->size()));
  for (size_t c = 0; c < gains.size(); ++c)
    if (!(std::isfinite(gains[c]) && gains[c] > 0))
      throw InputError("channel gains: " + record->channels[c] +
                       "'s gain must be positive and finite");
  for (size_t c = 0; c < offsets.size(); ++c)
    if (!std::isfinite(offsets[c]))
      throw InputError("channel offsets: " + record->channels[c] + "'s offset must be finite");
  for (size_t c = 0; c < n; ++c) {
    const double offset = offsets.empty() ? 0.0 : offsets[c], gain = gains.empty() ? 1.0 : gains[c];
    const Eigen::Index col = static_cast<Eigen::Index>(c);
    record->values.col(col) = (record->values.col(col).array() - offset) / gain;
    if (c < record->noise.size()) record->noise[c] /= gain;
  }
}

// The model's response for the record's channels at the record's times.
Matrix SampleChannels(const SimulationResult& run, const MeasuredRecord& record, double shift);

}  // namespace brvean
