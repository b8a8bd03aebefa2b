// Benchmark (prints numbers; not a pass/fail test): identification time for
// (1) a 2-axle, 3-channel, 2 s record at 200 Hz on the 40 m benchmark beam
// (Pan et al. 2018) and (2) the 7-channel Ma Tau Wai Test 3 record at 1 kHz.
// With the command line's allocator settings (KeepFreedMemory), unless
// --system-allocator: what `brvean identify` spends.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "config/calibration_config.h"
#include "cli/process_memory.h"

using namespace brvean;

int main(int argc, char** argv) {
  if (argc > 2 || (argc == 2 && std::strcmp(argv[1], "--system-allocator") != 0)) {
    std::fprintf(stderr, "usage: bench_identify [--system-allocator]\n");
    return 2;
  }
  if (argc == 1) KeepFreedMemory();
  // (1) Benchmark beam: a 2 s record of two constant forces, 3 moments.
  Config c;
  c.bridge.type = BridgeType::kBeam;
  c.bridge.span = 40;
  c.bridge.flexural_rigidity = 1.274916e11;
  c.bridge.mass_per_length = 12000;
  c.bridge.mesh_longitudinal = 40;
  VehicleConfig v;
  v.model = "moving_force";
  v.speed = 40;
  v.parameters = MovingForceParameters{{0, 4}, {5e3, 20e3}};
  c.vehicles = {v};
  c.road.approach = 0;
  c.analysis.method = SolverMethod::kModal;
  c.analysis.modes = 20;
  c.analysis.free_vibration = 2.0 - 44.0 / 40;
  c.outputs.sections = {{"q1", 10}, {"mid", 20}, {"q3", 30}};
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(c), {"q1", "mid", "q3"}, 200, 0.01, 1);
  // Each prior alone and the default (auto: smooth, spectral and vehicle on
  // the hardware threads, the largest evidence kept).
  auto timed = [](const Config& config, const MeasuredRecord& record, IdentificationSpec spec, ForcePrior prior,
                  IdentificationResult* out) {
    spec.prior = prior;
    const auto t0 = std::chrono::steady_clock::now();
    *out = IdentifyForces(config, record, spec);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto report = [&](const char* what, const Config& config, const MeasuredRecord& record,
                    const IdentificationSpec& spec) {
    IdentificationResult r;
    const double t_smooth = timed(config, record, spec, ForcePrior::kSmooth, &r);
    const double t_spectral = timed(config, record, spec, ForcePrior::kSpectral, &r);
    const double t_vehicle = timed(config, record, spec, ForcePrior::kVehicle, &r);
    const int evaluations = r.evidence_evaluations;
    const double t_auto = timed(config, record, spec, ForcePrior::kAuto, &r);
    std::printf("bench_identify: %s: %d unknowns, %d equations; smooth (GCV) %.3f s, spectral %.3f s, vehicle %.3f s "
                "(%d evidence evaluations), auto %.3f s (chose %s)\n", what, r.unknowns, r.equations, t_smooth,
                t_spectral, t_vehicle, evaluations, t_auto, ForcePriorName(r.prior));
  };
  char what[160];
  std::snprintf(what, sizeof what, "beam 40 m, 2 axles, 3 channels, %zu samples (%.1f s at 200 Hz)", rec.time.size(),
                rec.time.back());
  report(what, c, rec, IdentificationSpec{});
  // (2) Ma Tau Wai Test 3, 7 channels at 1 kHz.
  const ConfigDocument doc = LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_identify.yaml");
  const IdentificationSetup s = LoadIdentification(doc);
  std::snprintf(what, sizeof what, "Ma Tau Wai, 2 axles, 7 channels, %zu samples at 1 kHz -> %g Hz",
                s.record.time.size(), s.spec.rate_hz);
  report(what, s.config, s.record, s.spec);
  const auto t0 = std::chrono::steady_clock::now();
  const IdentificationResult w = IdentifyStaticWeights(s.config, s.record);
  const double t_moses = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("bench_identify: Ma Tau Wai moses: %d equations, %.2f s\n", w.equations, t_moses);
  return 0;
}
