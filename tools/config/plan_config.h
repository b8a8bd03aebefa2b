// The `plan` section (brvean plan): the proposed layout, its noise, the
// rates, the simulated roads and the search. See docs/plan.md.
#pragma once

#include <optional>

#include "brvean/config.h"
#include "brvean/instrumentation_plan.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"

namespace brvean {

struct PlanSetup {
  Config config;
  PlanSpec spec;
  // plan.calibration: true: the config's calibration section (parameters,
  // no record needed) for the simulated calibration crossing.
  std::optional<CalibrationSetup> calibration;
};

// Throws InputError naming the file, line and key.
PlanSetup LoadPlan(const ConfigDocument& doc);

}  // namespace brvean
