// Identify the axle loads of a truck from the bridge's record
// (brvean::inverse). The record comes from a richer model than the one
// identified: the truck with its suspension on a rough road (dynamic axle
// loads), the beam meshed twice as finely and solved by full FE at half the
// time step, three gauges at 200 Hz with 2% noise. The program identifies
// the static axle weights by Moses' method and the time histories of the
// axle forces with the default prior (the evidence picks it), prints both
// against the truth (the weighbridge values, the simulated axle forces),
// and checks the static weights to 3% per axle and the gross to 1%.
// Exit status 0 when it holds.
#include <brvean/inverse.h>

#include <cmath>
#include <cstdio>

#include "example_bridge.h"

int main() {
  return example::Run([] {
    const double g = brvean::kGravity, weighbridge[2] = {6520 * g, 8860 * g};
    brvean::Config structure = example::Crossing(15.0);
    structure.bridge.mesh_longitudinal = 80;
    structure.analysis.method = brvean::SolverMethod::kFull;
    structure.analysis.time_step = 0.001;
    const brvean::SimulationResult truth = brvean::Simulate(structure);
    const brvean::MeasuredRecord record =
        brvean::MakeSyntheticRecord(truth, {"g1", "g2", "g3"}, 200, 0.02, 2);

    const brvean::Config model =
        example::Crossing(15.0);  // where the axles are; masses and springs unused
    const brvean::IdentificationResult moses = brvean::IdentifyStaticWeights(model, record);
    const brvean::IdentificationResult dynamic =
        brvean::IdentifyForces(model, record, brvean::IdentificationSpec{});
    const std::vector<brvean::AxleScore> scores =
        brvean::ScoreIdentification(truth, dynamic, {weighbridge[0], weighbridge[1]});
    bool ok = true;
    for (int a = 0; a < 2; ++a) {
      const double e = moses.static_weights[a] / weighbridge[a] - 1;
      std::printf(
          "%s: Moses %.1f kg (%+.2f%%), dynamic identification's mean %.1f kg, its dynamic part's "
          "error %.2f of the true dynamic RMS %.2f kN\n",
          moses.axle_columns[a].c_str(), moses.static_weights[a] / g, 100 * e,
          dynamic.static_weights[a] / g, scores[a].dynamic_error, scores[a].dynamic_rms / 1e3);
      ok = ok && std::abs(e) < 0.03;
    }
    const double gross = moses.gross_weight / (weighbridge[0] + weighbridge[1]) - 1;
    std::printf("gross %+.2f%%; %s prior; adequacy ratio %.2f\n", 100 * gross,
                dynamic.prior == brvean::ForcePrior::kVehicle    ? "vehicle"
                : dynamic.prior == brvean::ForcePrior::kSpectral ? "spectral"
                                                                 : "smooth",
                dynamic.adequacy.ratio);
    if (!dynamic.warning.empty()) std::printf("warning: %s\n", dynamic.warning.c_str());
    return ok && std::abs(gross) < 0.01 ? 0 : 1;
  });
}
