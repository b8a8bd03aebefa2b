// Calibrate the bridge on a known truck's crossing (brvean::inverse).
// The "measured" record comes from a structure that is not the model: its
// EI is 15% above the design value, its mesh twice as fine, solved by full
// FE at half the time step, sampled at 200 Hz with 2% noise. Starting from
// the design EI, Calibrate fits EI to the three gauges; the program prints
// the estimate with its std dev and the model-adequacy ratio, and checks
// that the estimate lies within 3 std devs and 2% of the structure's EI and
// that the check finds the model adequate. Exit status 0 when it holds.
#include <brvean/inverse.h>

#include <cmath>
#include <cstdio>

#include "example_bridge.h"

int main() {
  return example::Run([] {
    const double design = 14.45e9, built = 1.15 * design;
    brvean::Config structure = example::Crossing(15.0, built);
    structure.bridge.mesh_longitudinal = 80;
    structure.analysis.method = brvean::SolverMethod::kFull;
    structure.analysis.time_step = 0.001;
    const brvean::MeasuredRecord record =
        brvean::MakeSyntheticRecord(brvean::Simulate(structure), {"g1", "g2", "g3"}, 200, 0.02, 1);

    // The model: the design bridge, EI the one unknown (theta[0]).
    const brvean::ConfigFactory model = [](const std::vector<double>& theta) {
      return example::Crossing(15.0, theta[0]);
    };
    brvean::CalibrationSpec spec;
    spec.parameters = {{"bridge.flexural_rigidity", design, 0.5 * design, 2.0 * design}};
    const brvean::CalibrationResult r = brvean::Calibrate(model, record, spec);
    const double ei = r.estimate[0], sd = r.std_dev[0];
    std::printf(
        "EI %.4g +- %.2g N m^2 (structure %.4g, design %.4g): %+.2f%%, %.2f std devs; %d "
        "iterations, "
        "adequacy ratio %.2f%s\n",
        ei, sd, built, design, 100 * (ei / built - 1), (ei - built) / sd, r.iterations,
        r.adequacy.ratio, r.adequacy.adequate ? "" : " (the model does not explain the record)");
    for (const std::string& w : r.warnings) std::printf("warning: %s\n", w.c_str());
    const bool ok =
        std::abs(ei - built) < 3 * sd && std::abs(ei / built - 1) < 0.02 && r.adequacy.adequate;
    return ok ? 0 : 1;
  });
}
