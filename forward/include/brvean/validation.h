// Validation of the plain config structs, in the library: every public entry
// point (Simulate, PrepareBridge, identification, calibration, influence
// lines) checks the structs it is given, so a C++ or Python caller gets the
// project's InputError with a clear message instead of an abort or a
// meaningless result. Messages name the struct field as a path
// ("vehicles[0].speed: must be positive (got 0)"); the config loader maps
// those paths to YAML keys and lines (tools/config). The loader's own checks
// come first and add units hints; these are the physical ones the numerics
// rely on (positive, finite, consistent sizes, on the bridge, a run and a
// mesh that fit in memory).
#pragma once

#include <string>
#include <vector>

#include "brvean/config.h"
#include "brvean/errors.h"

namespace brvean {

struct ConfigProblem {
  std::string path;     // struct path, e.g. "vehicles[0].axle_mass[1]", "bridge.mesh_longitudinal"
  std::string message;  // what is wrong
};

// Every problem with the bridge, its outputs and the analysis settings.
std::vector<ConfigProblem> BridgeConfigProblems(const Config& config);
// Every problem with the whole config (bridge, outputs, analysis, vehicles, road).
std::vector<ConfigProblem> ConfigProblems(const Config& config);

// Throw InputError "<source>: <path>: <message>" for the first problem.
void ValidateBridgeConfig(const Config& config);
void ValidateConfig(const Config& config);

// Limits of a run (refused as bad input above them, with the estimate).
constexpr double kMaxSteps = 2e7;            // time steps of one crossing
constexpr double kMaxFactorBytes = 8e9;      // estimated assembly and factorization of the deck mesh
constexpr double kMaxRunBytes = 8e9;         // estimated time histories of a crossing

// The run's step count, ceil(end time / time step) (as a double: no overflow).
double RunSteps(const Config& config);

}  // namespace brvean
