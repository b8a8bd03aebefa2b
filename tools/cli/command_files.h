// The files of `identify` and `calibrate` written into an OutputSet (not
// committed): the commands and `batch` (one folder per record) share them.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "brvean/calibration.h"
#include "config/calibration_config.h"
#include "cli/identify_run.h"
#include "io/output_set.h"

namespace brvean {

// forces.csv, fit.csv, identification.yaml (and influence_lines.csv when
// Moses' lines were calibrated from the record).
void WriteIdentifyFiles(const IdentificationSetup& setup, const IdentifyRun& run, OutputSet* files);

// model_adequacy: {ratio, threshold, adequate, channels: {name: {...}}}
// into an open map of identification.yaml or calibration.yaml.
void WriteAdequacy(const ModelAdequacy& a, YAML::Emitter* y);

// calibrated.yaml (file paths relative to output_dir), calibration.yaml,
// fit.csv, wheel_forces.csv.
void WriteCalibrateFiles(const CalibrationSetup& setup, const CalibrationResult& r, const std::string& output_dir,
                         OutputSet* files);

}  // namespace brvean
