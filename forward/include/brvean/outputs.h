// The configured outputs (sections, deflections, gauges) compiled into linear
// functionals of one bridge model, with their SPEC.md column names.
#pragma once

#include <string>
#include <vector>

#include "brvean/bridge_model.h"

namespace brvean {

struct CompiledOutput {
  std::string column;  // moment:<name> | deflection:<name> | strain:<name> | acceleration:<name> | reaction:<name>
  ResponseFunctional functional;
};

// alpha, beta: the run's Rayleigh damping (C = alpha M + beta K), which the
// dynamic support reactions include; static uses may leave them 0.
std::vector<CompiledOutput> CompileOutputs(const BridgeModel& model, const OutputsConfig& outputs, double alpha = 0.0,
                                           double beta = 0.0);

}  // namespace brvean
