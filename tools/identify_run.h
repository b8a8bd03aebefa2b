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
};

// Updates setup->config with the estimated kinematics, if estimated.
IdentifyRun RunIdentification(IdentificationSetup* setup);

}  // namespace brvean
