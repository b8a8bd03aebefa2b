// Synthetic measured records from a forward run: the channels sampled at a
// given rate, with Gaussian noise of size E_p * mean(|response|) per channel
// (the convention of the moving-force identification literature, Law, Chan &
// Zeng 1997), from a seeded mt19937_64 with a platform-exact
// Box-Muller transform, so the same seed gives the same record everywhere.
#pragma once

#include <string>
#include <vector>

#include "brvean/calibration.h"

namespace brvean {

MeasuredRecord MakeSyntheticRecord(const SimulationResult& run, const std::vector<std::string>& channels,
                                   double rate_hz, double noise_fraction, unsigned long long seed);

// Adds noise to a record in place (same convention).
void AddRecordNoise(MeasuredRecord* record, double noise_fraction, unsigned long long seed);

// Adds white Gaussian noise of the given std dev per channel (SI), the same
// generator and draw order: AddRecordNoise is this with RecordNoiseLevels.
void AddNoiseLevels(MeasuredRecord* record, const std::vector<double>& levels, unsigned long long seed);

// The noise std dev per channel that AddRecordNoise gives a record whose
// values are `clean`: noise_fraction x the channel's mean |value| (what a
// caller states as MeasuredRecord::noise).
std::vector<double> RecordNoiseLevels(const MeasuredRecord& clean, double noise_fraction);

}  // namespace brvean
