// Static influence lines: the response of every output as a set of wheel
// loads moves across the span (one factorization of K, many right-hand sides).
#pragma once

#include <string>
#include <vector>

#include "brvean/bridge_model.h"
#include "brvean/outputs.h"
#include "brvean/trajectory.h"

namespace brvean {

struct InfluenceTable {
  std::vector<double> position;  // front-axle (or unit-load) x
  Matrix values;                 // positions x outputs
};

// Response of each output with the loads' front axle at each position. Loads
// off the span contribute nothing.
InfluenceTable StaticInfluence(const BridgeModel& model, const std::vector<CompiledOutput>& outputs,
                               const std::vector<WheelLoad>& loads,
                               const std::vector<double>& positions);

}  // namespace brvean
