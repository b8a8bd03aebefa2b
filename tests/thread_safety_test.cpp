// Thread safety of the forward layer: the sweep and the calibration run
// crossings in parallel threads, sharing one bridge preparation (model,
// modes, factorization); and of identification, which runs its operator's
// columns and its priors on threads. Two runs in parallel must give bit-identical results
// to the same runs in sequence. This executable is small on purpose: .ci/run
// also builds it with ThreadSanitizer (tools/tsan.sh), which reports any data
// race these runs contain even when the numbers happen to agree.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"
#include "brvean/interrupt.h"
#include "brvean/natural_modes.h"
#include "brvean/synthetic_record.h"
#include "brvean/thread_pool.h"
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

// Two roads along the same wheel paths: the threads share one preparation's
// kept wheel-site table (PreparedBridge::wheel_sites), each making it if it
// finds none (one is kept) or reading the kept one.
TEST(ThreadSafety, ModalRunsAlongOnePathShareTheirSiteTable) {
  ExpectParallelEqualsSequential(
      Shipped("ma_tau_wai.yaml", {"analysis.method=modal", "road.roughness.seed=3"}),
      Shipped("ma_tau_wai.yaml", {"analysis.method=modal", "road.roughness.seed=4"}));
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

// Identification runs on the hardware threads inside one call: the
// moving-force operator's columns, the priors of `auto` side by side, the
// vehicle prior's Laplace Hessian. A small record (40 m beam, two constant
// axles, 3 moments at 100 Hz, 1% noise: ~200 unknowns) so that TSan's
// slowdown stays small; two calls must agree bit for bit (each thread
// writes only its own outputs), and TSan reports any race between them.
TEST(ThreadSafety, IdentificationOnThreadsIsDeterministic) {
  Config c = ParseConfig(ConfigDocumentFromString(
      "bridge: {type: beam, span: 40, flexural_rigidity: 1.274916e11, mass_per_length: 12000, mesh: {longitudinal: "
      "20}, damping: {ratio: 0.02}}\n"
      "vehicles: [{model: moving_force, speed: 40, axle_offsets: [0, 4], axle_load: [5000, 20000]}]\n"
      "road: {approach: 0}\nanalysis: {method: modal, modes: 10, free_vibration: 0.5}\n"
      "outputs: {sections: [{name: q1, x: 10}, {name: mid, x: 20}, {name: q3, x: 30}]}\n",
      "thread_identification.yaml"));
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(c), {"q1", "mid", "q3"}, 100, 0.01, 1);
  for (ForcePrior prior : {ForcePrior::kAuto, ForcePrior::kVehicle}) {
    IdentificationSpec spec;
    spec.prior = prior;
    spec.rate_hz = 100;
    const IdentificationResult a = IdentifyForces(c, rec, spec), b = IdentifyForces(c, rec, spec);
    // equal where both are forces; NaN (an axle off the span) in the same places
    EXPECT_EQ(a.forces.cwiseEqual(b.forces).count() + a.forces.array().isNaN().count(), a.forces.size());
    EXPECT_TRUE(a.forces.array().isNaN().cwiseEqual(b.forces.array().isNaN()).all());
    if (prior == ForcePrior::kVehicle) {
      EXPECT_EQ(a.prior, ForcePrior::kVehicle);
      EXPECT_EQ(a.criterion_vehicle, b.criterion_vehicle);
    }
    EXPECT_GT(a.unknowns, 100);
  }
}

// A stop that only the calling thread can see (as Python's signals, which
// run on the interpreter's main thread): the hook says stop on that thread
// once `asked`, and from then on everywhere (sticky, as the module's). The
// calling thread's own job is short; the other job polls for 3 s. The stop
// asked at 100 ms must reach that job through the calling thread's polls
// while it waits: Interrupted within 1 s, not after the 3 s job.
std::atomic<bool> g_asked{false}, g_sticky{false};
std::thread::id g_caller;

bool CallerHook() {
  if (g_sticky) return true;
  if (std::this_thread::get_id() == g_caller && g_asked) g_sticky = true;
  return g_sticky;
}

TEST(Interrupt, AStopSeenByTheWaitingThreadReachesTheOthers) {
  using Clock = std::chrono::steady_clock;
  g_caller = std::this_thread::get_id();
  SetInterruptHook(&CallerHook);
  std::atomic<int> started{0};
  std::thread asker([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    g_asked = true;
  });
  const Clock::time_point t0 = Clock::now();
  bool interrupted = false;
  try {
    ParallelFor(2, 2, [&](size_t) {
      ++started;
      if (std::this_thread::get_id() == g_caller) {
        // Short, once the other job runs (or after 1 s if no second thread).
        for (int k = 0; k < 200 && started < 2; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return;
      }
      for (int k = 0; k < 600; ++k) {
        PollInterrupt();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  } catch (const Interrupted&) {
    interrupted = true;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  asker.join();
  SetInterruptHook(nullptr);
  EXPECT_TRUE(interrupted);
  EXPECT_EQ(started, 2);
  EXPECT_LT(seconds, 1.0);
  std::printf("interrupted after %.3f s (asked at 0.1 s)\n", seconds);
}

}  // namespace
}  // namespace brvean
