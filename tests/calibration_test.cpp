// Calibration against records made by a different discretisation (84 x 30
// full FE, 0.5 ms; the fit uses 56 x 20 modal, 1 ms), with and without noise.
// True values: datasets/ma_tau_wai/truth.yaml.
#include <gtest/gtest.h>
#include <malloc.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <random>

#include "brvean/calibration.h"
#include "brvean/interaction_solver.h"
#include "brvean/road_profile.h"
#include "brvean/trajectory.h"
#include "brvean/synthetic_record.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"
#include "small_deck.h"

namespace brvean {
namespace {

const std::vector<double> kTruth = {2.6e6, 700, 0.14, 4.25e10};  // truth.yaml, in config order

CalibrationSetup Test3Setup(const std::string& record) {
  ConfigDocument doc =
      LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_calibrate.yaml");
  ApplyOverride(&doc, "calibration.measured.file=../datasets/ma_tau_wai/" + record);
  CalibrationSetup s = LoadCalibration(doc);
  return s;
}

void Report(const char* what, const CalibrationSetup& s, const CalibrationResult& r) {
  for (size_t j = 0; j < kTruth.size(); ++j)
    std::printf("%s %-32s estimate %.6g (true %.6g, error %+.2f%%), std_dev %.3g (noise %.3g, mesh %.3g)\n",
                what, s.spec.parameters[j].path.c_str(), r.estimate[j], kTruth[j],
                100 * (r.estimate[j] / kTruth[j] - 1), r.std_dev[j], r.std_dev_noise[j],
                r.discretization_error[j]);
}

// Noise-free record: the four parameters within 2% of the truth.
TEST(Calibration, RecoversTrueParametersFromNoiseFreeRecord) {
  const CalibrationSetup s = Test3Setup("test3_noise_free.csv");
  ASSERT_EQ(s.spec.parameters.size(), kTruth.size());
  const CalibrationResult r = Calibrate(s.factory, s.record, s.spec);
  Report("noise-free", s, r);
  EXPECT_TRUE(r.converged) << r.termination;
  for (size_t j = 0; j < kTruth.size(); ++j)
    EXPECT_NEAR(r.estimate[j] / kTruth[j], 1.0, 0.02) << s.spec.parameters[j].path;
  EXPECT_LT(std::abs(r.time_shift), 0.002);  // the record is not shifted
  // What is left is the discretisation difference between the two models:
  // 56 x 20 vs 84 x 30 deck meshes differ by a few tenths of a percent.
  for (const auto& c : r.channels) EXPECT_LT(c.rms_error_percent, 1.0) << c.name;
}

// 2% and 5% noise (one noise seed each; two seeds each took four
// calibrations, ~110 s, for the same assertions): within 5% and 10% of the
// truth, and the reported std dev covers the true error, |error| < 3 sigma.
class NoisyCalibration : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(NoisyCalibration, WithinToleranceAndCoveredByStdDev) {
  const CalibrationSetup s = Test3Setup("test3_noise_free.csv");
  const auto [noise, tolerance] = GetParam();
  const unsigned long long seed = 11;
  MeasuredRecord record = s.record;
  AddRecordNoise(&record, noise, seed + static_cast<unsigned long long>(100 * noise));
  const CalibrationResult r = Calibrate(s.factory, record, s.spec);
  char what[64];
  std::snprintf(what, sizeof what, "noise %.0f%% seed %llu", 100 * noise, seed);
  Report(what, s, r);
  for (size_t j = 0; j < kTruth.size(); ++j) {
    const double error = r.estimate[j] - kTruth[j];
    EXPECT_LT(std::abs(error), tolerance * kTruth[j]) << what << " " << s.spec.parameters[j].path;
    EXPECT_LT(std::abs(error), 3 * r.std_dev[j]) << what << " " << s.spec.parameters[j].path;
  }
}

INSTANTIATE_TEST_SUITE_P(Calibration, NoisyCalibration,
                         ::testing::Values(std::pair{0.02, 0.05}, std::pair{0.05, 0.10}),
                         [](const ::testing::TestParamInfo<std::pair<double, double>>& p) {
                           return "Noise" + std::to_string(static_cast<int>(100 * p.param.first)) + "Percent";
                         });

// A parameter the records cannot see: the roll radius of gyration of a
// vehicle driven along the deck centre line on a symmetric deck (roughness is
// the same under both wheel lines, so nothing excites roll). It must come out
// as poorly determined, not as a confident number.
TEST(Calibration, UnobservableParameterIsReportedPoorlyDetermined) {
  ConfigDocument doc =
      LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_calibrate.yaml");
  for (const char* set : {"vehicles[0].centreline_y=4.663", "bridge.mesh.longitudinal=28",
                          "bridge.mesh.transverse=10", "analysis.free_vibration=0.3"})
    ApplyOverride(&doc, set);
  Config truth = ParseConfig(doc);
  truth.bridge.mesh_longitudinal = 42;  // the record: another mesh
  truth.bridge.mesh_transverse = 15;
  truth.analysis.time_step = 0.0005;
  const MeasuredRecord record = MakeSyntheticRecord(
      Simulate(truth), {"ch1", "ch2", "ch3", "ch4", "ch5", "ch6", "ch7"}, 500.0, 0.02, 5);
  CalibrationSetup s = LoadCalibration(doc);
  CalibrationSpec spec = s.spec;
  spec.fit_time_shift = false;
  spec.discretization_check = false;
  spec.parameters = {{"vehicles[0].tire_stiffness", 3.25e6, 1.5e6, 5e6},
                     {"bridge.girders.youngs_modulus", 4.058e10, 3e10, 5e10},
                     {"vehicles[0].radius_of_gyration.roll", 0.898, 0.3, 2.0}};
  auto substituted = [doc, spec](const std::vector<double>& v) {
    ConfigDocument d = doc;
    d.root.reset(YAML::Clone(doc.root));  // reset: operator= would make doc.root alias the clone
    for (size_t j = 0; j < v.size(); ++j) {
      char value[40];
      std::snprintf(value, sizeof value, "%.17g", v[j]);
      ApplyOverride(&d, spec.parameters[j].path + "=" + value);
    }
    return ParseConfig(d);
  };
  const CalibrationResult r = Calibrate(substituted, record, spec);
  std::printf("roll radius: estimate %.4g std_dev %.3g; tire %.4g +- %.3g; covariance %s\n", r.estimate[2],
              r.std_dev[2], r.estimate[0], r.std_dev[0], r.covariance_ok ? "ok" : "rank deficient");
  ASSERT_FALSE(r.poorly_determined.empty());
  EXPECT_EQ(r.poorly_determined.back(), "vehicles[0].radius_of_gyration.roll");
  EXPECT_FALSE(std::isfinite(r.std_dev[2]) && r.std_dev[2] < 0.25 * r.estimate[2]);
  // The tire stiffness, which the records do see, is still estimated near
  // its true value (3.25e6 here) despite the unobservable partner.
  EXPECT_NEAR(r.estimate[0] / 3.25e6, 1.0, 0.05);
  EXPECT_TRUE(std::isfinite(r.std_dev[0]));
}

// Roughness as an unknown (fit: profile, 60 knots over the approach, span and
// run-out, PSD increment prior): the record is made on a 42 x 15 full-FE
// deck with a 0.5 ms step and the config's PSD road (seed 1), 2% noise; the
// fit runs the calibration config's 56 x 20 modal model from a flat road. The
// vehicle is the control vehicle without interleaf friction (with it, Test 3,
// 60 knots cannot represent the road that drives the record; see
// FrictionVehicleNeedsProfileKnotsAtADecimetre below). Reference for "at the
// noise level": the fit model driven by the TRUE road against the same noisy
// record (1.22-1.39%: noise 1.2% of RMS plus the two meshes' difference).
// Measured: fitted RMS error 1.33-1.52%, 1.08-1.12 x the reference; we require
// <= 1.2 x. The fitted knots under the span, both detrended (a constant and a
// grade are invisible to any response), correlate with the true profile
// averaged over a knot spacing: measured 0.859 (amplitude 1.4 x); required
// > 0.75. With a coarser fit model (28 x 10) the RMS is still at the reference
// but the profile absorbs that model's error (correlation -0.65): the profile
// is only as good as the bridge model.
// A profile fit on Ma Tau Wai Test 3: the calibration config with the true
// vehicle and bridge values and `fit: profile` with `knots` knots (with or
// without the vehicle's interleaf friction). `model_true_road` is the fit
// model on the true road; `truth` the 42 x 15 full-FE, 0.5 ms model that
// makes the record.
struct ProfileFitCase {
  ConfigDocument doc;
  Config model_true_road, truth;
};
const std::vector<std::string> kTest3Channels = {"ch1", "ch2", "ch3", "ch4", "ch5", "ch6", "ch7"};

ProfileFitCase MakeProfileFitCase(int knots, bool friction) {
  ProfileFitCase p;
  p.doc = LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_calibrate.yaml");
  std::vector<std::string> sets = {"vehicles[0].tire_stiffness=2.6e6", "vehicles[0].unsprung_mass=700",
                                   "bridge.girders.torsion_ratio=0.14", "bridge.girders.youngs_modulus=4.25e10",
                                   "calibration.parameters=[{path: road.roughness, fit: profile, knots: " +
                                       std::to_string(knots) + "}]"};
  if (!friction) sets.push_back("vehicles[0].interleaf_friction=0");
  for (const auto& set : sets) ApplyOverride(&p.doc, set);
  p.model_true_road = ParseConfig(p.doc);
  p.truth = p.model_true_road;
  p.truth.bridge.mesh_longitudinal = 42;
  p.truth.bridge.mesh_transverse = 15;
  p.truth.analysis.time_step = 0.0005;
  p.truth.analysis.method = SolverMethod::kFull;
  return p;
}

TEST(Calibration, RoughnessProfileFitReachesTheNoiseLevel) {
  const ProfileFitCase fit = MakeProfileFitCase(60, false);
  const ConfigDocument& doc = fit.doc;
  const Config& model_true_road = fit.model_true_road;
  const Config& truth = fit.truth;
  const std::vector<std::string>& channels = kTest3Channels;
  const MeasuredRecord record = MakeSyntheticRecord(Simulate(truth), channels, 500.0, 0.02, 5);
  CalibrationSetup s = LoadCalibration(doc);
  CalibrationSpec spec = s.spec;
  spec.fit_time_shift = false;
  spec.discretization_check = false;
  ASSERT_EQ(spec.parameters.size(), 60u);
  const CalibrationResult r = Calibrate(s.factory, record, spec);
  EXPECT_TRUE(r.converged) << r.termination;
  // The reference: the fit model on the true road, same record.
  const Matrix reference = SampleChannels(Simulate(model_true_road), record, 0.0);
  for (size_t c = 0; c < channels.size(); ++c) {
    const double rms_meas = std::sqrt(record.values.col(c).squaredNorm() / record.values.rows());
    const double ref = 100 * std::sqrt((reference.col(c) - record.values.col(c)).squaredNorm() /
                                       record.values.rows()) / rms_meas;
    std::printf("profile fit %s: rms error %.2f%% (true road in the fit model: %.2f%%)\n", channels[c].c_str(),
                r.channels[c].rms_error_percent, ref);
    EXPECT_LT(r.channels[c].rms_error_percent, 1.2 * ref) << channels[c];
  }
  // Fitted knots under the span vs the true profile, averaged over a knot spacing.
  const double x0 = -truth.road.approach, x1 = truth.bridge.span + AxleLayoutOf(truth.vehicles[0], truth.bridge).length() + 1.0;
  const double d = (x1 - x0) / 59;
  const RoadProfile true_road(truth.road.roughness, x0, x1 + 10, std::min(5.0, truth.road.approach / 2));
  std::vector<double> fitted, actual;
  for (int k = 0; k < 60; ++k) {
    const double x = x0 + k * d;
    if (x < 0 || x > truth.bridge.span) continue;
    double mean = 0;
    for (int q = -50; q <= 50; ++q) mean += true_road.elevation(x + q * d / 100) / 101;
    fitted.push_back(r.estimate[k]);
    actual.push_back(mean);
  }
  // Up to a constant and a grade, which no response sees (the PSD prior on
  // increments leaves them free): both detrended by their least-squares line.
  auto detrend = [](const std::vector<double>& v) {
    const int n = static_cast<int>(v.size());
    Matrix basis(n, 2);
    for (int k = 0; k < n; ++k) basis(k, 0) = 1, basis(k, 1) = k;
    const Vector y = Eigen::Map<const Vector>(v.data(), n);
    return Vector(y - basis * basis.colPivHouseholderQr().solve(y));
  };
  const Vector fc = detrend(fitted), ac = detrend(actual);
  const double correlation = fc.dot(ac) / (fc.norm() * ac.norm());
  std::printf("profile fit: %zu knots under the span, correlation with the true profile %.3f; %d iterations, "
              "%d forward runs, %.1f s\n", fitted.size(), correlation, r.iterations, r.evaluations, r.wall_seconds);
  EXPECT_GT(correlation, 0.75);
}

}  // namespace
}  // namespace brvean
namespace brvean {
namespace {

// Why a friction vehicle needs a fine profile basis: the record is driven by
// roughness wavelengths down to the PSD band's 0.25 m, and with interleaf
// friction the short ones decide when the suspension breaks loose. Measured
// with the knots placed ON the true road (no fit; point values, cubic
// Hermite), Test 3 vehicle, record 42 x 15 full FE, model 56 x 20 modal,
// mean strain RMS error over the seven channels against the record (true
// road in the model: 1.29%):
//   knots   60 (0.91 m): 9.20%   120: 7.19%   240: 3.37%   480 (0.11 m): 1.39%
// and without friction 3.19 / 2.46 / 1.78 / 1.73% (1.27%). So no 60-knot
// profile can reproduce a friction vehicle's record (the fit from the true
// knots stalls at 2.5-3.2%); 480 knots can. Asserted: 60 knots > 3 x the
// true-road error, 480 knots < 1.2 x, with friction.
TEST(Calibration, FrictionVehicleNeedsProfileKnotsAtADecimetre) {
  double error[2] = {0, 0}, reference = 0;
  const int knot_counts[2] = {60, 480};
  const std::vector<std::string>& channels = kTest3Channels;
  // One record for both bases (the truth does not depend on the knots).
  const MeasuredRecord record =
      MakeSyntheticRecord(Simulate(MakeProfileFitCase(knot_counts[0], true).truth), channels, 500.0, 0.02, 5);
  for (int n = 0; n < 2; ++n) {
    const int knots = knot_counts[n];
    const ProfileFitCase fit = MakeProfileFitCase(knots, true);
    const Config& model_true_road = fit.model_true_road;
    ASSERT_GT(model_true_road.vehicles[0].get<RigidTruckParameters>()->interleaf_friction, 0.0);
    const Config& truth = fit.truth;
    CalibrationSetup s = LoadCalibration(fit.doc);
    const double x0 = -truth.road.approach,
                 x1 = truth.bridge.span + AxleLayoutOf(truth.vehicles[0], truth.bridge).length() + 1.0;
    const RoadProfile true_road(truth.road.roughness, x0, x1 + 10, std::min(5.0, truth.road.approach / 2));
    std::vector<double> values(s.spec.parameters.size());
    for (int k = 0; k < knots; ++k) values[k] = true_road.elevation(x0 + k * (x1 - x0) / (knots - 1));
    const Matrix sim = SampleChannels(Simulate(s.factory(values)), record, 0.0);
    const Matrix ref = n == 0 ? SampleChannels(Simulate(model_true_road), record, 0.0) : Matrix();
    for (size_t c = 0; c < channels.size(); ++c) {
      const double rms = std::sqrt(record.values.col(c).squaredNorm() / record.values.rows());
      error[n] += 100 * std::sqrt((sim.col(c) - record.values.col(c)).squaredNorm() / record.values.rows()) / rms / 7;
      if (n == 0)
        reference += 100 * std::sqrt((ref.col(c) - record.values.col(c)).squaredNorm() / record.values.rows()) / rms / 7;
    }
    std::printf("friction vehicle, %d knots through the true road: strain RMS error %.2f%% (true road %.2f%%)\n",
                knots, error[n], reference);
  }
  EXPECT_GT(error[0], 3 * reference);
  EXPECT_LT(error[1], 1.2 * reference);
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// The Jacobian's road-knot columns by the tangent-linear model (one run for
// all knots, CalibrationSpec::profile_tangent, the default) give the same fit
// as finite differences (one run per knot). Small deck, frictionless vehicle
// (there the run is linear in the road and the two Jacobians agree to the
// differencing error), tire stiffness + a 24-knot profile from a flat road;
// the record is made by full FE on a finer mesh (18 x 9, 0.5 ms) on the
// config's PSD road, 2% noise.
// Measured: 46 iterations either way, costs equal to 6e-7 relative, the knots
// to 5.6e-4 of their std dev (the profile has poorly determined directions,
// along which the two stop at slightly different points of the same cost
// valley); 253 forward runs (83 with the knot sensitivities), 3.3 s, against
// 2110 runs, 9.6 s. Required: costs and tire stiffness within 1e-4, knots
// within 1% of their std dev, fewer than a quarter of the runs.
TEST(Calibration, ProfileJacobianByTangentLinearEqualsFiniteDifferences) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("brvean_tangent_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string road = "road: {approach: 8.0, roughness: {model: psd, coefficient: 4.0e-6, seed: 3}}\n";
  Config truth = ParseConfig(ConfigDocumentFromString(
      brvean_test::kSmallDeck + road + "analysis: {time_step: 0.0005, free_vibration: 0.3, method: full}\n", "truth"));
  truth.vehicles[0].get<RigidTruckParameters>()->interleaf_friction = 0;
  truth.bridge.mesh_longitudinal = 18;
  truth.bridge.mesh_transverse = 9;
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(truth), {"g1", "deflection:mid"}, 500.0, 0.02, 11);
  {
    std::ofstream csv(dir / "rec.csv");
    csv << "time,g1,deflection:mid\n";
    csv.precision(17);
    for (size_t k = 0; k < rec.time.size(); ++k)
      csv << rec.time[k] << "," << rec.values(k, 0) << "," << rec.values(k, 1) << "\n";
  }
  const std::string text = brvean_test::kSmallDeck + road +
                           "analysis: {time_step: 0.001, free_vibration: 0.3, method: modal, modes: 12}\n"
                           "calibration:\n"
                           "  measured: {file: " + (dir / "rec.csv").string() + ", units: si, channels: [g1, deflection:mid]}\n"
                           "  parameters:\n"
                           "    - {path: \"vehicles[0].tire_stiffness\", initial: 1.6e6, bounds: [0.5e6, 5.0e6]}\n"
                           "    - {path: road.roughness, fit: profile, knots: 24}\n"
                           "  discretization_check: false\n";
  ConfigDocument doc = ConfigDocumentFromString(text, (dir / "c.yaml").string());
  ApplyOverride(&doc, "vehicles[0].interleaf_friction=0");
  const CalibrationSetup s = LoadCalibration(doc);
  CalibrationSpec spec = s.spec;
  ASSERT_TRUE(spec.profile_tangent);
  const CalibrationResult tangent = Calibrate(s.factory, s.record, spec);
  spec.profile_tangent = false;
  const CalibrationResult differences = Calibrate(s.factory, s.record, spec);
  fs::remove_all(dir);
  std::printf("profile Jacobian: tangent-linear %d iterations, %d forward runs (%d with sensitivities), %.2f s, "
              "cost %.10g; finite differences %d iterations, %d forward runs, %.2f s, cost %.10g\n",
              tangent.iterations, tangent.evaluations, tangent.tangent_runs, tangent.wall_seconds, tangent.cost_final,
              differences.iterations, differences.evaluations, differences.wall_seconds, differences.cost_final);
  EXPECT_EQ(tangent.profile_jacobian, "tangent-linear");
  EXPECT_EQ(differences.profile_jacobian, "finite differences");
  EXPECT_GT(tangent.tangent_runs, 0);
  EXPECT_EQ(differences.tangent_runs, 0);
  EXPECT_NEAR(tangent.cost_final / differences.cost_final, 1.0, 1e-4);
  EXPECT_NEAR(tangent.estimate[0] / differences.estimate[0], 1.0, 1e-4);
  double worst = 0;
  for (size_t j = 1; j < spec.parameters.size(); ++j)
    worst = std::max(worst, std::abs(tangent.estimate[j] - differences.estimate[j]) / tangent.std_dev[j]);
  std::printf("profile Jacobian: largest knot difference %.3g of its std dev; converged %d %d (%s)\n", worst,
              tangent.converged, differences.converged, tangent.termination.c_str());
  EXPECT_LT(worst, 1e-2);
  EXPECT_LT(tangent.evaluations * 4, differences.evaluations);
}

// The seed paper's control truck (6.2) as in configs/ma_tau_wai.yaml.
VehicleConfig ControlTruck(double speed) {
  VehicleConfig v;
  v.model = "two_axle_3d";
  v.speed = speed;
  RigidTruckParameters t;
  t.axle_offsets = {0.0, 4.6};
  t.axle_mass = {6520, 8860};
  t.unsprung_mass = {500, 500};
  t.tire_stiffness = {3.25e6, 3.25e6};
  t.suspension_stiffness = {4.67e5, 7.95e5};
  t.interleaf_friction = 0.1;
  t.track_width = 2.0;
  v.parameters = t;
  return v;
}

// A record of every output of `run` (its channels in the run's column order)
// with white noise of 2% of each channel's RMS, stated as the record's noise.
MeasuredRecord NoisyRecord(const SimulationResult& run, const std::vector<std::string>& channels,
                           const std::string& file, unsigned seed) {
  MeasuredRecord record;
  record.file = file;
  record.channels = channels;
  record.time = run.time;
  record.values = run.outputs;
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (Eigen::Index c = 0; c < record.values.cols(); ++c) {
    const double sigma = 0.02 * std::sqrt(record.values.col(c).squaredNorm() / record.values.rows());
    record.noise.push_back(sigma);
    for (Eigen::Index k = 0; k < record.values.rows(); ++k) record.values(k, c) += sigma * unit(gen);
  }
  return record;
}

// Bearings and bending stiffness of a two-span continuous beam from a pier
// load cell and a deflection transducer at 10 m: the record is made
// by a different discretisation (full FE, 120 elements, 0.25 ms) of the
// paper's two-axle hysteretic truck at 5 m/s on an ISO class A road, with 2%
// noise (of each channel's RMS, seed 16); the fit is modal (20 modes), 40
// elements, 0.5 ms. True bearing stiffness 1.2e9 N/m and EI 1.445e10 N m^2;
// starting 50% and 30% off. Expected within 5% and covered by 3 reported sigma.
// A crawl test, as stiffness calibrations are run: at 15 m/s on class B the
// misfit of the pier reaction stays at 12-14 noise units over the whole
// region and drops to 1 only at the truth (the beam bouncing on its
// bearings, ~16 Hz, dominates it by its phase), and Levenberg-Marquardt
// ended at a bound; adding a midspan accelerometer made it worse (its
// misfit is far from convex in EI, and moves 12% between 1 and 0.5 ms).
TEST(Calibration, BearingStiffnessFromPierReactionAndDeflection) {
  auto make = [](double bearing, double ei, bool fine) {
    Config c;
    c.bridge.type = BridgeType::kBeam;
    c.bridge.spans = {20.0, 20.0};
    c.bridge.span = 40.0;
    c.bridge.bearing_stiffness = {bearing};
    c.bridge.flexural_rigidity = ei;
    c.bridge.mass_per_length = 8613.5;
    c.bridge.mesh_longitudinal = fine ? 120 : 40;
    c.vehicles = {ControlTruck(5.0)};
    c.road.approach = 10.0;
    c.road.roughness.model = RoughnessModel::kIso8608;
    c.road.roughness.iso_class = "A";
    c.road.roughness.seed = 4;
    c.analysis.time_step = fine ? 0.00025 : 0.0005;
    c.analysis.method = fine ? SolverMethod::kFull : SolverMethod::kModal;
    c.analysis.modes = 20;
    c.analysis.free_vibration = 0.3;
    c.outputs.deflections = {{"d1", 10.0, 0.0}};
    c.outputs.reactions = {{"pier", 1}};
    return c;
  };
  const double k_true = 1.2e9, ei_true = 1.445e10;
  const SimulationResult truth = Simulate(make(k_true, ei_true, true));
  const MeasuredRecord record = NoisyRecord(truth, {"d1", "pier"}, "two_span_record", 16);
  CalibrationSpec spec;
  spec.parameters = {{"bridge.bearings.stiffness", 0.6e9, 2e8, 5e9}, {"bridge.flexural_rigidity", 1.0e10, 5e9, 3e10}};
  const ConfigFactory factory = [&](const std::vector<double>& x) { return make(x[0], x[1], false); };
  const CalibrationResult r = Calibrate(factory, record, spec);
  const double truths[2] = {k_true, ei_true};
  for (int j = 0; j < 2; ++j) {
    std::printf("two-span beam: %-28s estimate %.5g (true %.5g, error %+.2f%%), std_dev %.3g\n",
                spec.parameters[j].path.c_str(), r.estimate[j], truths[j], 100 * (r.estimate[j] / truths[j] - 1),
                r.std_dev[j]);
    EXPECT_NEAR(r.estimate[j] / truths[j], 1.0, 0.05) << spec.parameters[j].path;
    EXPECT_LT(std::abs(r.estimate[j] - truths[j]), 3 * r.std_dev[j]) << spec.parameters[j].path;
  }
  EXPECT_TRUE(r.converged) << r.termination;
}

// Damage localisation by per-segment updating: a 30 m simply
// supported beam in five 6 m segments, the third with 30% of its EI lost
// (factor 0.7), crossed at 5 m/s by the paper's hysteretic truck on an ISO
// class A road; three strain gauges (7.5, 15, 22.5 m) and two deflections
// (10, 20 m). Record: full FE, 150 elements, 0.25 ms, 2% noise (seed 17). Fit:
// modal (20 modes), 45 elements, 0.5 ms, all five factors from 1.0. Expected:
// each factor within 0.02 of the truth (measured: 0.003 at most, at the end
// segments, which the gauges see least) and the damaged segment the lowest.
TEST(Calibration, PerSegmentUpdatingLocatesAStiffnessLoss) {
  const std::vector<double> truth = {1.0, 1.0, 0.7, 1.0, 1.0};
  auto make = [](const std::vector<double>& f, bool fine) {
    Config c;
    c.bridge.type = BridgeType::kBeam;
    c.bridge.span = 30.0;
    c.bridge.flexural_rigidity = 3.0e10;
    c.bridge.mass_per_length = 10000;
    c.bridge.bottom_fibre = 0.9;
    c.bridge.mesh_longitudinal = fine ? 150 : 45;
    for (int k = 0; k < 5; ++k) c.bridge.segments.push_back({6.0 * k, 6.0 * (k + 1), f[k]});
    c.vehicles = {ControlTruck(5.0)};
    c.road.approach = 10.0;
    c.road.roughness.model = RoughnessModel::kIso8608;
    c.road.roughness.iso_class = "A";
    c.road.roughness.seed = 5;
    c.analysis.time_step = fine ? 0.00025 : 0.0005;
    c.analysis.method = fine ? SolverMethod::kFull : SolverMethod::kModal;
    c.analysis.modes = 20;
    c.analysis.free_vibration = 0.3;
    c.outputs.gauges = {{"g1", 7.5, {}}, {"g2", 15.0, {}}, {"g3", 22.5, {}}};
    c.outputs.deflections = {{"d1", 10.0, 0.0}, {"d2", 20.0, 0.0}};
    return c;
  };
  const SimulationResult run = Simulate(make(truth, true));
  // response.csv order: deflections, then gauges
  const MeasuredRecord record = NoisyRecord(run, {"d1", "d2", "g1", "g2", "g3"}, "segments_record", 17);
  CalibrationSpec spec;
  for (int k = 0; k < 5; ++k)
    spec.parameters.push_back({"bridge.segments[" + std::to_string(k) + "].stiffness_factor", 1.0, 0.3, 1.5});
  spec.discretization_check = false;
  const CalibrationResult r =
      Calibrate([&](const std::vector<double>& x) { return make(x, false); }, record, spec);
  int lowest = 0;
  for (int k = 0; k < 5; ++k) {
    std::printf("segment %d: stiffness factor %.4f (true %.2f), std_dev %.4f\n", k, r.estimate[k], truth[k], r.std_dev[k]);
    EXPECT_NEAR(r.estimate[k], truth[k], 0.02) << "segment " << k;
    if (r.estimate[k] < r.estimate[lowest]) lowest = k;
  }
  EXPECT_EQ(lowest, 2);
  EXPECT_TRUE(r.converged) << r.termination;
}


// The same on a deck: two continuous slab-on-girder spans of
// 16 m (the Ma Tau Wai sections, assumed) on bearings of 2e9 N/m, in four
// 8 m segments, the second (8-16 m, the pier side of span 1) with its
// girders' stiffness 30% down; the paper's truck at 5 m/s on an ISO class A
// road; four gauges (mean of the girders) at 5, 11, 21, 27 m, two midspan
// deflections and the pier reaction. Record: full FE on a finer mesh (48 x
// 10, 0.5 ms), 2% noise (seed 18). Fit: modal (30 modes), 32 x 8, 1 ms, all
// four factors from 1.0. Expected: each within 0.03 of the truth and the
// damaged segment the lowest. Measured: 0.991, 0.694, 0.994, 0.993 (a
// common -0.7% from the coarser mesh's extra stiffness, about 4 of the
// reported sigma, which leave the discretisation out here).
TEST(Calibration, PerSegmentUpdatingOnAContinuousDeck) {
  const std::vector<double> truth = {1.0, 0.7, 1.0, 1.0};
  auto make = [](const std::vector<double>& f, bool fine) {
    Config c;
    BridgeConfig& b = c.bridge;
    b.type = BridgeType::kSlabOnGirder;
    b.spans = {16.0, 16.0};
    b.span = 32.0;
    b.width = 9.326;
    b.deck = {0.20, 3.4e10, 0.2, 2400};
    b.girders.y = {0.933, 2.799, 4.663, 6.527, 8.393};
    for (auto* v : {&b.girders.eccentricity, &b.girders.area, &b.girders.inertia, &b.girders.inertia_lateral,
                    &b.girders.torsion_ratio, &b.girders.youngs_modulus, &b.girders.density, &b.girders.bottom_fibre})
      v->assign(5, 0.0);
    for (int g = 0; g < 5; ++g) {
      b.girders.eccentricity[g] = 0.849, b.girders.area[g] = 0.485, b.girders.inertia[g] = 0.1156;
      b.girders.inertia_lateral[g] = 0.0114, b.girders.torsion_ratio[g] = 0.1, b.girders.youngs_modulus[g] = 3.4e10;
      b.girders.density[g] = 2500, b.girders.bottom_fibre[g] = 0.651;
    }
    b.bearing_stiffness = {2.0e9};
    b.mesh_longitudinal = fine ? 48 : 32;
    b.mesh_transverse = fine ? 10 : 8;
    for (int k = 0; k < 4; ++k) b.segments.push_back({8.0 * k, 8.0 * (k + 1), f[k]});
    VehicleConfig truck = ControlTruck(5.0);
    truck.centreline_y = 2.648;
    c.vehicles = {truck};
    c.road.approach = 10.0;
    c.road.roughness.model = RoughnessModel::kIso8608;
    c.road.roughness.iso_class = "A";
    c.road.roughness.seed = 5;
    c.analysis.time_step = fine ? 0.0005 : 0.001;
    c.analysis.method = fine ? SolverMethod::kFull : SolverMethod::kModal;
    c.analysis.modes = 30;
    c.analysis.free_vibration = 0.3;
    c.outputs.gauges = {{"g1", 5.0, {0, 1, 2, 3, 4}}, {"g2", 11.0, {0, 1, 2, 3, 4}}, {"g3", 21.0, {0, 1, 2, 3, 4}},
                        {"g4", 27.0, {0, 1, 2, 3, 4}}};
    c.outputs.deflections = {{"d1", 8.0, 4.663}, {"d2", 24.0, 4.663}};
    c.outputs.reactions = {{"pier", 1}};
    return c;
  };
  const SimulationResult run = Simulate(make(truth, true));
  // response.csv order: deflections, gauges, reactions
  const MeasuredRecord record = NoisyRecord(run, {"d1", "d2", "g1", "g2", "g3", "g4", "pier"}, "deck_segments_record", 18);
  CalibrationSpec spec;
  for (int k = 0; k < 4; ++k)
    spec.parameters.push_back({"bridge.segments[" + std::to_string(k) + "].stiffness_factor", 1.0, 0.3, 1.5});
  spec.discretization_check = false;
  const CalibrationResult r =
      Calibrate([&](const std::vector<double>& x) { return make(x, false); }, record, spec);
  int lowest = 0;
  for (int k = 0; k < 4; ++k) {
    std::printf("deck segment %d: stiffness factor %.4f (true %.2f), std_dev %.4f\n", k, r.estimate[k], truth[k],
                r.std_dev[k]);
    EXPECT_NEAR(r.estimate[k], truth[k], 0.03) << "segment " << k;
    if (r.estimate[k] < r.estimate[lowest]) lowest = k;
  }
  EXPECT_EQ(lowest, 1);
  EXPECT_TRUE(r.converged) << r.termination;
}

}  // namespace
}  // namespace brvean
