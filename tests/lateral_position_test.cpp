// The vehicle's lateral position from the record (identification.estimate:
// lateral) on the Ma Tau Wai deck (configs/ma_tau_wai.yaml: five girders,
// its hysteretic two-axle truck 6520 / 8860 kg at 10 m/s on its rough road,
// whose dynamic amplification of the quarter-point strains reaches 2).
// The records come from a richer model than the one fitted: 42 x 15 mesh,
// full FE, the truck's own dynamics, 200 Hz, 2% noise; the fit uses the
// static lines of a 28 x 10 mesh. Channels: bottom-flange gauges on each of
// the five girders at midspan and at x = 7 m (one girder each), and, for the
// unobservable case, series-circuit gauges over all girders (their reading
// is the mean strain, nearly the same wherever the truck runs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

Config MaTauWai(int longitudinal, int transverse, SolverMethod method, double centreline_y) {
  const ConfigDocument doc = LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml");
  Config c = ParseConfig(doc);
  c.bridge.mesh_longitudinal = longitudinal;
  c.bridge.mesh_transverse = transverse;
  c.analysis.method = method;
  c.analysis.free_vibration = 0.3;
  c.vehicles[0].centreline_y = centreline_y;
  c.outputs = OutputsConfig{};
  for (int g = 0; g < 5; ++g) {
    c.outputs.gauges.push_back({"m" + std::to_string(g + 1), 14.0, {g}});
    c.outputs.gauges.push_back({"q" + std::to_string(g + 1), 7.0, {g}});
  }
  c.outputs.gauges.push_back({"sum_m", 14.0, {0, 1, 2, 3, 4}});
  c.outputs.gauges.push_back({"sum_q", 7.0, {0, 1, 2, 3, 4}});
  return c;
}

const std::vector<std::string> kGirderChannels = {"m1", "m2", "m3", "m4", "m5", "q1", "q2", "q3", "q4", "q5"};

// Per-girder gauges: for the paper's path (y = 2.648, over the second
// girder) and one near the other kerb (y = 7.2), started 1.4-3.8 m away, the
// estimate lies within 0.1 m and 3 sigma of the truth with sigma under
// 0.1 m and no warning (measured: 2.640 +- 0.017 and 7.213 +- 0.023).
// Moses' weights at the estimate are within 3% of the
// weighbridge values, where at the starting position they are off by more
// than 5% on some axle (so the check can tell a wrong position).
TEST(LateralPosition, FromPerGirderGaugesWithinItsSigma) {
  for (const auto& [truth, start] : {std::pair{2.648, 6.5}, std::pair{7.2, 5.8}}) {
    const Config built = MaTauWai(42, 15, SolverMethod::kFull, truth);
    const SimulationResult run = Simulate(built);
    const MeasuredRecord record = MakeSyntheticRecord(run, kGirderChannels, 200, 0.02, 11);
    const Config model = MaTauWai(28, 10, SolverMethod::kModal, start);
    KinematicsEstimate what;
    what.lateral = true;
    Config updated;
    const KinematicsResult k = EstimateAxleKinematics(model, record, what, &updated);
    std::printf("lateral: truth %.3f, start %.3f -> %.4f +- %.4f m (%d evaluations, %.2f s)\n", truth, start,
                k.centreline_y, k.centreline_y_std, k.evaluations, k.seconds);
    EXPECT_NEAR(k.centreline_y, truth, 0.1);
    EXPECT_LT(std::abs(k.centreline_y - truth), 3 * k.centreline_y_std);
    EXPECT_LT(k.centreline_y_std, 0.1);
    EXPECT_TRUE(k.warning.empty()) << k.warning;
    ASSERT_TRUE(updated.vehicles[0].centreline_y.has_value());
    EXPECT_DOUBLE_EQ(*updated.vehicles[0].centreline_y, k.centreline_y);
    const IdentificationResult at_estimate = IdentifyStaticWeights(updated, record);
    const IdentificationResult at_start = IdentifyStaticWeights(model, record);
    const double true_kg[2] = {6520, 8860};
    double worst_start = 0;
    for (int a = 0; a < 2; ++a) {
      EXPECT_NEAR(at_estimate.static_weights[a] / (true_kg[a] * kGravity), 1.0, 0.03);
      worst_start = std::max(worst_start, std::abs(at_start.static_weights[a] / (true_kg[a] * kGravity) - 1));
      std::printf("  axle %d: %.0f kg at the estimate, %.0f kg at the start (true %.0f)\n", a + 1,
                  at_estimate.static_weights[a] / kGravity, at_start.static_weights[a] / kGravity, true_kg[a]);
    }
    EXPECT_GT(worst_start, 0.05);
  }
}

// Series-circuit gauges read the girders' mean: the lateral position is not
// in the record. The estimate must say so (a warning, sigma of metres), not
// report a confident position.
TEST(LateralPosition, SeriesCircuitGaugesSayTheyCannotTell) {
  const Config built = MaTauWai(42, 15, SolverMethod::kFull, 2.648);
  const MeasuredRecord record = MakeSyntheticRecord(Simulate(built), {"sum_m", "sum_q"}, 200, 0.02, 12);
  KinematicsEstimate what;
  what.lateral = true;
  const KinematicsResult k = EstimateAxleKinematics(MaTauWai(28, 10, SolverMethod::kModal, 4.0), record, what);
  std::printf("series circuit: %.3f +- %.3f m; %s\n", k.centreline_y, k.centreline_y_std, k.warning.c_str());
  EXPECT_FALSE(k.warning.empty());
  EXPECT_GT(k.centreline_y_std, 1.0);
}

// A beam has no transverse position: InputError, from the library.
TEST(LateralPosition, RefusedOnABeam) {
  const ConfigDocument doc =
      ConfigDocumentFromString("bridge: {type: beam, span: 20.0, flexural_rigidity: 1.4e10, mass_per_length: 8000, "
                               "bottom_fibre: 0.6, mesh: {longitudinal: 20}}\n"
                               "outputs: {gauges: [{name: g1, x: 5.0}, {name: g2, x: 10.0}]}\n"
                               "vehicles: [{model: moving_force, speed: 10, axle_load: [50e3, 80e3], "
                               "axle_offsets: [0, 4.0]}]\n"
                               "analysis: {time_step: 0.005, method: modal, modes: 10, free_vibration: 0.0}\n",
                               "beam.yaml");
  const Config c = ParseConfig(doc);
  const SimulationResult run = Simulate(c);
  const MeasuredRecord record = MakeSyntheticRecord(run, {"g1", "g2"}, 100, 0.0, 1);
  KinematicsEstimate what;
  what.lateral = true;
  EXPECT_THROW(EstimateAxleKinematics(c, record, what), InputError);
}

// Is sigma honest? Over roads and noise draws (and three positions 0.3 m
// apart) the realised RMS error must not exceed the mean stated sigma, and
// no error may exceed 3 sigma. Measured over 10 draws: RMS error 4.6 mm
// (mostly a -4 mm bias, the two meshes' difference), mean sigma 12.2 mm.
TEST(LateralPosition, SigmaCoversTheRealisedErrorOverRoadsAndNoise) {
  double squared = 0, sigmas = 0;
  constexpr int kDraws = 4;
  for (int seed = 1; seed <= kDraws; ++seed) {
    Config built = MaTauWai(42, 15, SolverMethod::kFull, 2.648 + 0.3 * (seed % 3));
    built.road.roughness.seed = seed + 100;
    const MeasuredRecord record = MakeSyntheticRecord(Simulate(built), kGirderChannels, 200, 0.02, seed);
    KinematicsEstimate what;
    what.lateral = true;
    const KinematicsResult k = EstimateAxleKinematics(MaTauWai(28, 10, SolverMethod::kModal, 5.0), record, what);
    const double e = k.centreline_y - *built.vehicles[0].centreline_y;
    std::printf("draw %d: error %.4f m, sigma %.4f m\n", seed, e, k.centreline_y_std);
    EXPECT_LT(std::abs(e), 3 * k.centreline_y_std);
    squared += e * e;
    sigmas += k.centreline_y_std;
  }
  std::printf("RMS error %.4f m, mean sigma %.4f m\n", std::sqrt(squared / kDraws), sigmas / kDraws);
  EXPECT_LE(std::sqrt(squared / kDraws), sigmas / kDraws);
}

}  // namespace
}  // namespace brvean
