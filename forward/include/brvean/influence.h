// Static influence lines: the response of every output as a set of wheel
// loads moves across the span (one factorization of K, many right-hand sides).
#pragma once

#include <string>
#include <vector>

#include "brvean/bridge_model.h"
#include "brvean/errors.h"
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

// `brvean influence` of a config: vehicle 0's static wheel loads (or, with
// `unit`, one unit load on vehicle 0's centreline or the deck's) at front
// positions every `step` m until the last axle has left; `columns` the
// outputs' column names, `description` the mesh's. InputError for a step
// that is not positive or gives more than 1e7 positions, no outputs, no
// vehicle without `unit`.
InfluenceTable ConfigInfluence(const Config& config, bool unit, double step, std::vector<std::string>* columns,
                               std::string* description = nullptr);

}  // namespace brvean
