// Benchmark (prints numbers; not a pass/fail test): assembly, CHOLMOD
// factorization and a 20-mode eigen solve of the Ma Tau Wai deck at three
// mesh densities. Usage: bench_bridge [CONFIG] (default configs/ma_tau_wai.yaml).
#include <chrono>
#include <cstdio>
#include <string>

#include "brvean/bridge_model.h"
#include "brvean/natural_modes.h"
#include "brvean/slab_girder_model.h"
#include "brvean/sparse_solver.h"
#include "config/config_loader.h"

using namespace brvean;

namespace {
template <typename F>
double Best(int repeats, F f) {  // best of `repeats` wall times, seconds
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml";
  Config config = LoadConfig(file, {});
  std::printf("bench_bridge: %s\n", file.c_str());
  std::printf("%-12s %8s %10s %12s %12s %14s %10s\n", "mesh", "dofs", "nnz(K)", "assembly_ms",
              "factor_ms", "eigen20_ms", "f1_Hz");
  for (const int scale : {1, 2, 4}) {
    BridgeConfig b = config.bridge;
    b.mesh_longitudinal *= scale;
    b.mesh_transverse *= scale;
    std::unique_ptr<BridgeModel> model;
    const int repeats = scale == 4 ? 2 : 5;
    const double t_asm = Best(repeats, [&] { model = BuildBridgeModel(b, RequiredMeshLinesX(config.outputs)); });
    const double t_fac = Best(repeats, [&] {
      SparseSpdSolver s;
      s.factor(model->stiffness());
    });
    NaturalModes modes;
    const double t_eig = Best(repeats, [&] { modes = SolveNaturalModes(*model, 20); });
    const auto* s = dynamic_cast<const SlabGirderModel*>(model.get());
    char mesh[32];
    std::snprintf(mesh, sizeof mesh, "%dx%d", s ? s->nx() : 0, s ? s->ny() : 0);
    std::printf("%-12s %8d %10ld %12.2f %12.2f %14.2f %10.4f\n", mesh, model->dof_count(),
                static_cast<long>(model->stiffness().nonZeros()), 1e3 * t_asm, 1e3 * t_fac,
                1e3 * t_eig, modes.frequencies_hz()(0));
  }
  return 0;
}
