// Thread safety of the forward layer: the sweep and the calibration run
// crossings in parallel threads, sharing one bridge preparation (model,
// modes, factorization). Two runs in parallel must give bit-identical results
// to the same runs in sequence. This executable is small on purpose: .ci/run
// also builds it with ThreadSanitizer (tools/tsan.sh), which reports any data
// race these runs contain even when the numbers happen to agree.
#include <gtest/gtest.h>

#include <thread>

#include "brvean/interaction_solver.h"
#include "brvean/natural_modes.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

Config Shipped(const std::string& name, const std::vector<std::string>& set) {
  return LoadConfig(std::string(BRVEAN_SOURCE_DIR) + "/configs/" + name, set);
}

void ExpectParallelEqualsSequential(const Config& a, const Config& b) {
  const SimulationResult sa = Simulate(a), sb = Simulate(b);
  const auto shared = PrepareBridge(a);
  SimulationResult pa, pb;
  std::thread ta([&] { pa = Simulate(a, shared.get()); });
  std::thread tb([&] { pb = Simulate(b, shared.get()); });
  ta.join();
  tb.join();
  EXPECT_TRUE(sa.outputs == pa.outputs);
  EXPECT_TRUE(sb.outputs == pb.outputs);
  EXPECT_TRUE(sa.wheel_forces == pa.wheel_forces);
  EXPECT_TRUE(sb.vehicle_response == pb.vehicle_response);
  EXPECT_FALSE(sa.outputs == sb.outputs);  // the two runs differ, so the check can fail
}

// Modal method on the Ma Tau Wai deck: shared modes, two roads / speeds.
TEST(ThreadSafety, ModalRunsSharingOnePreparation) {
  ExpectParallelEqualsSequential(
      Shipped("ma_tau_wai.yaml", {"analysis.method=modal", "road.roughness.seed=3"}),
      Shipped("ma_tau_wai.yaml", {"analysis.method=modal", "vehicles[0].speed=14"}));
}

// Full method: both threads solve with the one shared CHOLMOD factorization.
TEST(ThreadSafety, FullRunsSharingOneFactorization) {
  ExpectParallelEqualsSequential(
      Shipped("table1_10m_slab.yaml", {"analysis.method=full", "vehicles[0].speed=15", "bridge.mesh.longitudinal=12",
                                       "bridge.mesh.transverse=6"}),
      Shipped("table1_10m_slab.yaml", {"analysis.method=full", "vehicles[0].speed=20", "bridge.mesh.longitudinal=12",
                                       "bridge.mesh.transverse=6"}));
}

// Independent preparations (assembly, factorization, eigen-solution) in
// parallel threads equal the sequential ones.
TEST(ThreadSafety, PreparationsInParallel) {
  const Config a = Shipped("table1_10m_slab.yaml", {"analysis.method=modal"});
  const Config b = Shipped("ma_tau_wai.yaml", {"analysis.method=modal"});
  const auto sa = PrepareBridge(a), sb = PrepareBridge(b);
  std::shared_ptr<const PreparedBridge> pa, pb;
  std::thread ta([&] { pa = PrepareBridge(a); });
  std::thread tb([&] { pb = PrepareBridge(b); });
  ta.join();
  tb.join();
  ASSERT_TRUE(sa && pa && sb && pb);
  EXPECT_TRUE(sa->modes.omega == pa->modes.omega);
  EXPECT_TRUE(sb->modes.omega == pb->modes.omega);
}

}  // namespace
}  // namespace brvean
