// Benchmark (prints numbers; not a pass/fail test): wall time of a coupled
// crossing, full FE and modal, at the default mesh. Usage:
// bench_simulate [CONFIG] (default configs/ma_tau_wai.yaml). Then the road
// sensitivities of the modal run (RoadSensitivity, tangent-linear) for 60 to
// 480 knots along the wheel path, against the finite-difference cost of the
// same columns (one run per knot). Then the steps of bridge values that a
// calibration's finite differences take (relative 1e-3): a fresh preparation
// against PerturbPreparation, their times and how far the perturbed column
// d outputs / d value is from the fresh one.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "brvean/interaction_solver.h"
#include "brvean/road_profile.h"
#include "brvean/trajectory.h"
#include "config/config_loader.h"

using namespace brvean;

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The bridge values a calibration varies, as edits of a config.
struct BridgeValue {
  const char* name;
  void (*scale)(Config*, double);
};

void BridgeSteps(const std::string& file) {
  std::printf("\nbridge-value steps (modal, 30 modes, step 1e-3 relative): fresh preparation s, perturbed "
              "preparation s, run s, |column perturbed - fresh| / |column fresh| over all outputs\n");
  const Config c = LoadConfig(file, {"analysis.method=modal", "analysis.modes=30"});
  std::vector<BridgeValue> values;
  if (c.bridge.type == BridgeType::kBeam) {
    values.push_back({"flexural_rigidity", [](Config* x, double f) { x->bridge.flexural_rigidity *= f; }});
    values.push_back({"mass_per_length", [](Config* x, double f) { x->bridge.mass_per_length *= f; }});
  } else {
    values.push_back({"girders.youngs_modulus", [](Config* x, double f) {
                        for (double& e : x->bridge.girders.youngs_modulus) e *= f;
                      }});
    values.push_back({"girders.torsion_ratio", [](Config* x, double f) {
                        for (double& r : x->bridge.girders.torsion_ratio) r *= f;
                      }});
    values.push_back({"deck.youngs_modulus", [](Config* x, double f) { x->bridge.deck.youngs_modulus *= f; }});
    values.push_back({"deck.density", [](Config* x, double f) { x->bridge.deck.density *= f; }});
  }
  auto t0 = std::chrono::steady_clock::now();
  const auto base = PrepareBridge(c);
  const double t_base = Seconds(t0);
  const SimulationResult run0 = Simulate(c, base.get());
  for (const auto& v : values) {
    Config cp = c;
    v.scale(&cp, 1 + 1e-3);
    t0 = std::chrono::steady_clock::now();
    const auto fresh = PrepareBridge(cp);
    const double t_fresh = Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const auto perturbed = PerturbPreparation(base, cp);
    const double t_perturbed = Seconds(t0);
    if (!perturbed) {
      std::printf("  %-24s %8.4f  (no perturbed preparation: close modes)\n", v.name, t_fresh);
      continue;
    }
    t0 = std::chrono::steady_clock::now();
    const SimulationResult run_p = Simulate(cp, perturbed.get());
    const double t_run = Seconds(t0);
    const SimulationResult run_f = Simulate(cp, fresh.get());
    const Matrix d_fresh = run_f.outputs - run0.outputs, d_pert = run_p.outputs - run0.outputs;
    std::printf("  %-24s %8.4f %8.4f %8.4f %12.3e   (base preparation %.4f s)\n", v.name, t_fresh, t_perturbed,
                t_run, (d_pert - d_fresh).norm() / d_fresh.norm(), t_base);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml";
  std::printf("bench_simulate: %s\n", file.c_str());
  std::printf("%-8s %6s %8s %10s %10s %10s %14s %12s\n", "method", "modes", "steps", "setup_s",
              "loop_s", "total_s", "us_per_step", "s_per_sim_s");
  for (const char* method : {"full", "modal"}) {
    for (const int modes : {30, 60}) {
      if (std::string(method) == "full" && modes != 30) continue;
      Config c = LoadConfig(file, {std::string("analysis.method=") + method,
                                   "analysis.modes=" + std::to_string(modes)});
      double best_loop = 1e30, best_setup = 0;
      int steps = 0;
      for (int r = 0; r < 3; ++r) {
        const SimulationResult res = Simulate(c);
        if (res.loop_seconds < best_loop) {
          best_loop = res.loop_seconds;
          best_setup = res.setup_seconds;
        }
        steps = static_cast<int>(res.time.size()) - 1;
      }
      const double simulated = steps * c.analysis.time_step;
      std::printf("%-8s %6s %8d %10.4f %10.4f %10.4f %14.2f %12.4f\n", method,
                  std::string(method) == "full" ? "-" : std::to_string(modes).c_str(), steps,
                  best_setup, best_loop, best_setup + best_loop, 1e6 * best_loop / steps,
                  best_loop / simulated);
    }
  }
  // Road knots through the config's road (its PSD sample), as a profile fit uses them.
  std::printf("\nroad sensitivities (modal, 30 modes): knots, plain run s, run with all knot sensitivities s, "
              "finite differences (knots x plain) s\n");
  for (const int knots : {60, 120, 240, 480}) {
    Config c = LoadConfig(file, {"analysis.method=modal", "analysis.modes=30"});
    double max_offset = 0;
    for (const auto& v : c.vehicles) max_offset = std::max(max_offset, AxleLayoutOf(v, c.bridge).length());
    const double x0 = -c.road.approach, x1 = c.bridge.extent().length() + max_offset + 1.0;
    const RoadProfile road(c.road.roughness, x0, x1 + 10, std::min(5.0, c.road.approach / 2));
    RoughnessConfig& r = c.road.roughness;
    r.model = RoughnessModel::kKnots;
    r.tyre_patch = 0.0;  // knots are the profile the tyres feel
    RoadSensitivity sens;
    for (int k = 0; k < knots; ++k) {
      r.profile_x.push_back(x0 + k * (x1 - x0) / (knots - 1));
      r.profile_elevation.push_back(road.elevation(r.profile_x.back()));
      sens.knots.push_back(k);
    }
    if (!RoadSensitivitySupported(c)) {
      std::printf("  skipped: a vehicle without a tangent-linear model (dampers, sprung_mass)\n");
      break;
    }
    const auto prepared = PrepareBridge(c);
    double plain = 1e30, tangent = 1e30;
    for (int rep = 0; rep < 2; ++rep) {
      auto t0 = std::chrono::steady_clock::now();
      Simulate(c, prepared.get());
      auto t1 = std::chrono::steady_clock::now();
      Simulate(c, prepared.get(), &sens);
      auto t2 = std::chrono::steady_clock::now();
      plain = std::min(plain, std::chrono::duration<double>(t1 - t0).count());
      tangent = std::min(tangent, std::chrono::duration<double>(t2 - t1).count());
    }
    std::printf("  %4d %10.4f %10.4f %10.2f\n", knots, plain, tangent, knots * plain);
  }
  BridgeSteps(file);
  return 0;
}
