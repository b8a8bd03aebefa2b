// The work of `brvean identify` without its files: the kinematics estimate
// (identification.estimate), Moses' influence lines (the model's, calibrated
// from this record, or a file's) or the time-domain identification. The CLI
// and the Python module both call it.
#pragma once

#include "brvean/force_identification.h"
#include "config/calibration_config.h"

namespace brvean {

struct IdentifyRun {
  bool estimated = false;      // the kinematics were estimated (setup.config updated)
  KinematicsResult kinematics;
  bool calibrated_lines = false;  // Moses' lines calibrated from this record
  InfluenceLineTable lines;
  IdentificationResult result;
  bool checked = false;  // identification.discretization_check ran
  DiscretizationCheck discretization;
};

// Updates setup->config with the estimated kinematics, if estimated.
IdentifyRun RunIdentification(IdentificationSetup* setup);

// The calibration section as `calibrate` runs it (the CLI, batch, the Python
// module): LoadCalibration, then the record's dead and clipped channels left
// out with warnings (ScreenChannels; here, not in the config layer, which
// does not link the inverse layer).
CalibrationSetup LoadCalibrationForRun(const ConfigDocument& doc);

}  // namespace brvean
