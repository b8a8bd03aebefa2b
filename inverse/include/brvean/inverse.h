// brvean's inverse library in one include (with the forward library's):
// records, calibration (Calibrate), axle-force identification
// (IdentifyForces, IdentifyStaticWeights, EstimateAxleKinematics), model
// adequacy, scores against a known truth, synthetic records,
// weigh-in-motion and instrumentation planning. Link brvean::inverse.
#pragma once

#include "brvean/forward.h"
#include "brvean/calibration.h"
#include "brvean/force_identification.h"
#include "brvean/identification_score.h"
#include "brvean/instrumentation_plan.h"
#include "brvean/model_adequacy.h"
#include "brvean/profile_fit.h"
#include "brvean/record.h"
#include "brvean/synthetic_record.h"
#include "brvean/wim.h"
