// brvean plan's expected errors (PlanInstrumentation) against what the
// estimators realise on simulated field tests, and the properties the
// Bayesian and least-squares errors must have whatever the numbers.
//
// The bridge: the 20 m beam of the seed's Table 1 (EI 14.45e9 N m^2, 8613.5
// kg/m, 2% damping), the seed's hysteretic two-axle control truck at 15 m/s
// on an ISO 8608 class-B road. The plan's model: 20 elements, modal. The
// field tests: a richer discretisation (80 elements, full FE, 0.5 ms) on
// other roads of the class (seeds 101 ..), sampled at 1 kHz with white
// Gaussian noise of the plan's stated std dev per channel.
#include "brvean/instrumentation_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "brvean/calibration.h"
#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/identification_score.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "brvean/wim.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

Config Beam(int elements, SolverMethod method, double dt, int seed) {
  const std::string text =
      "bridge: {type: beam, span: 20.0, flexural_rigidity: 14.45e9, mass_per_length: 8613.5, mesh: "
      "{longitudinal: " +
      std::to_string(elements) +
      "}, damping: {ratio: 0.02, modes: [1, 2]}}\n"
      "outputs:\n  sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}, {name: q3, x: 15.0}, "
      "{name: s2, x: 2.5},\n"
      "             {name: s7, x: 7.5}, {name: s12, x: 12.5}, {name: s17, x: 17.5}]\n"
      "  deflections: [{name: dmid, x: 10.0}]\n  accelerations: [{name: amid, x: 10.0}]\n"
      "vehicles: [{include: vehicles/control_truck.yaml, speed: 15}]\n"
      "road: {approach: 20.0, roughness: {model: iso8608, class: B, seed: " +
      std::to_string(seed) +
      ", tyre_patch: 0.24}}\n"
      "analysis: {time_step: 0.001, method: modal, modes: 30, free_vibration: 0.3}\n";
  ConfigDocument doc =
      ConfigDocumentFromString(text, std::string(BRVEAN_SOURCE_DIR) + "/configs/plan_test.yaml");
  ExpandVehicleIncludes(&doc);
  Config c = ParseConfig(doc);
  c.analysis.method = method;
  c.analysis.time_step = dt;
  return c;
}

PlanSpec ThreeMoments() {
  PlanSpec s;
  s.channels = {"q1", "mid", "q3"};
  s.noise_fraction = 0.02;
  s.roads = 16;
  return s;
}

// COST 323's gross-weight tolerances 5, 7, 10, 15, 20, 25%: a normal error
// of std s meets delta with share erf(delta / (sqrt 2 s)); at s = 2.5% the
// share within 5% is erf(1.414) = 0.9545 >= 0.95 (A), at s = 2.6% 0.9454
// (not A) and within 7% erf(1.904) = 0.9929 (B+).
TEST(Plan, GrossClassFromTheNormalShare) {
  EXPECT_EQ(ExpectedGrossClass(0.025, 0.95), "A(5)");
  EXPECT_EQ(ExpectedGrossClass(0.026, 0.95), "B+(7)");
  // 25% / 12.8% = 1.953 sigma: share 0.9492 < 0.95: no class.
  EXPECT_EQ(ExpectedGrossClass(0.128, 0.95), "E");
  EXPECT_EQ(ExpectedGrossClass(0.127, 0.95), "D(25)");
}

// Properties that hold for any bridge: the posterior error of the dynamic
// part can only fall as channels are added (more data never raises a
// Gaussian posterior's variance), rises to the prior's (1) as the noise
// grows and falls towards 0 as it vanishes; the least-squares weights' mean
// square error is bias^2 + noise variance, the variance in proportion to
// the noise's: e(m)^2 = b^2 + m^2 v exactly, so three noise factors are
// one straight line in m^2. The search's result is at least as good as the
// proposed layout of the same size drawn from the same candidates.
TEST(Plan, ErrorsBehaveAsPosteriorAndLeastSquaresMust) {
  PlanSpec s = ThreeMoments();
  s.roads = 6;
  s.simulated_tests = 0;
  s.noise_factors = {0.5, 1.0, 2.0, 1e4, 1e-4};
  s.candidates = {"q1", "mid", "q3", "s2", "s7", "s12", "s17", "dmid"};
  s.budget = 3;
  const PlanResult r = PlanInstrumentation(Beam(20, SolverMethod::kModal, 0.001, 7), s);
  ASSERT_EQ(r.greedy.size(), 3u);
  for (size_t k = 1; k < r.greedy.size(); ++k)
    for (size_t a = 0; a < 2; ++a)
      EXPECT_LE(r.greedy[k].scenarios[0].axles[a].dynamic_known_vehicle,
                r.greedy[k - 1].scenarios[0].axles[a].dynamic_known_vehicle + 1e-9);
  EXPECT_LE(r.chosen.criterion, r.proposed.criterion);
  ASSERT_EQ(r.noise_curve.size(), 5u);
  for (size_t a = 0; a < 2; ++a) {
    EXPECT_NEAR(r.noise_curve[3].scenarios[0].axles[a].dynamic_known_vehicle, 1.0,
                0.01);  // the prior's own error
    EXPECT_LT(r.noise_curve[4].scenarios[0].axles[a].dynamic_known_vehicle, 0.02);  // noise 1e-4 x
    EXPECT_LT(r.noise_curve[0].scenarios[0].axles[a].dynamic_known_vehicle,
              r.noise_curve[1].scenarios[0].axles[a].dynamic_known_vehicle);
    EXPECT_LT(r.noise_curve[1].scenarios[0].axles[a].dynamic_known_vehicle,
              r.noise_curve[2].scenarios[0].axles[a].dynamic_known_vehicle);
    const double e05 = std::pow(r.noise_curve[0].scenarios[0].axles[a].static_error, 2);
    const double e1 = std::pow(r.noise_curve[1].scenarios[0].axles[a].static_error, 2);
    const double e2 = std::pow(r.noise_curve[2].scenarios[0].axles[a].static_error, 2);
    // On the line through (0.25, e05) and (1, e1), m^2 = 4 gives e2.
    const double slope = (e1 - e05) / 0.75;
    EXPECT_NEAR(e2, e1 + 3 * slope, 1e-9 * e2);
    EXPECT_GT(slope, 0);
  }
  EXPECT_EQ(r.proposed.noise, r.noise_curve[1].noise);
}

// The stated expectations against realisations. Static: Moses' weights
// (IdentifyStaticWeights, the model's lines) on 12 field tests; their RMS
// relative error over tests per axle against the plan's static_error. With
// 12 tests the realised RMS of a normal error has a relative spread of
// 1 / sqrt(2 x 12) = 0.20 per axle: the band 0.55 - 1.6 is beyond 2 of them
// either way, and the finer mesh's model error may push realisations up.
// Dynamic: identify with the known-vehicle prior (16 simulated roads) on
// the same records; sqrt(sum ||d_hat - d||^2 / sum ||d||^2) over the tests
// against the plan's dynamic_error_known_vehicle, the best linear
// estimator's posterior error: the realisation may be worse than the best
// estimator (the prior's scale and the noise are estimated, the record
// comes from another mesh) but not better by more than the spread. The
// default prior (which knows neither the vehicle nor the road) on the
// field tests against the plan's own simulated tests of it.
TEST(Plan, ExpectedErrorsMatchSimulatedFieldTests) {
  const Config model = Beam(20, SolverMethod::kModal, 0.001, 7);
  PlanSpec s = ThreeMoments();
  s.simulated_tests = 8;
  const PlanResult plan = PlanInstrumentation(model, s);
  ASSERT_EQ(plan.proposed.scenarios[0].axles.size(), 2u);
  const std::vector<std::string> channels = {"moment:q1", "moment:mid", "moment:q3"};
  IdentificationSpec spec;
  spec.prior = ForcePrior::kKnownVehicle;
  spec.known_vehicle_roads = 16;
  const int tests = 12;
  std::vector<double> static_sq(2, 0.0), dyn_err(2, 0.0), dyn_norm(2, 0.0), auto_err(2, 0.0);
  std::vector<double> loads = {plan.proposed.scenarios[0].axles[0].static_load,
                               plan.proposed.scenarios[0].axles[1].static_load};
  for (int t = 0; t < tests; ++t) {
    const SimulationResult run = Simulate(Beam(80, SolverMethod::kFull, 0.0005, 101 + t));
    MeasuredRecord rec = MakeSyntheticRecord(run, channels, 1000, 0.0, 1);
    std::mt19937_64 rng(1000 + t);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index k = 0; k < rec.values.rows(); ++k)
        rec.values(k, c) += plan.proposed.noise[c] * g(rng);
    rec.noise = plan.proposed.noise;
    const IdentificationResult moses = IdentifyStaticWeights(model, rec);
    for (int a = 0; a < 2; ++a)
      static_sq[a] += std::pow(moses.static_weights[a] / loads[a] - 1, 2) / tests;
    const IdentificationResult id = IdentifyForces(model, rec, spec);
    const std::vector<AxleScore> scores = ScoreIdentification(run, id, loads);
    const std::vector<AxleScore> auto_scores =
        ScoreIdentification(run, IdentifyForces(model, rec, {}), loads);
    for (int a = 0; a < 2; ++a) {
      auto_err[a] += std::pow(auto_scores[a].dynamic_error * auto_scores[a].dynamic_rms, 2) *
                     auto_scores[a].samples;
      // dynamic_error = ||d_hat - d|| / ||d||, ||d|| = dynamic_rms sqrt(samples).
      const double norm2 = std::pow(scores[a].dynamic_rms, 2) * scores[a].samples;
      dyn_err[a] += std::pow(scores[a].dynamic_error, 2) * norm2;
      dyn_norm[a] += norm2;
    }
  }
  for (int a = 0; a < 2; ++a) {
    const double realised_static = std::sqrt(static_sq[a]),
                 expected_static = plan.proposed.scenarios[0].axles[a].static_error;
    const double realised_dynamic = std::sqrt(dyn_err[a] / dyn_norm[a]);
    const double expected_dynamic = plan.proposed.scenarios[0].axles[a].dynamic_known_vehicle;
    const double realised_auto = std::sqrt(auto_err[a] / dyn_norm[a]);
    const double simulated_auto = plan.proposed.scenarios[0].axles[a].dynamic_default_prior;
    std::printf(
        "axle %d: static RMS error realised %.4f expected %.4f; dynamic realised %.3f expected "
        "%.3f; "
        "default prior realised %.3f, the plan's simulated %.3f\n",
        a + 1, realised_static, expected_static, realised_dynamic, expected_dynamic, realised_auto,
        simulated_auto);
    // The plan's own simulated tests (8 crossings of its model) against 12
    // of the richer one: two samples of the same estimator's error, each
    // with a relative spread ~0.2.
    EXPECT_GT(realised_auto / simulated_auto, 0.6);
    EXPECT_LT(realised_auto / simulated_auto, 1.6);
    EXPECT_GT(realised_static / expected_static, 0.55);
    EXPECT_LT(realised_static / expected_static, 1.6);
    EXPECT_GT(realised_dynamic / expected_dynamic, 0.75);
    EXPECT_LT(realised_dynamic / expected_dynamic, 1.6);
  }
}

// The WIM detector's smallest axle in closed form. A moment at a = 1 m
// from the support of a simple span L = 20 m: while a unit load at xi < a,
// M = xi (L - a) / L, so at speed v the detector (dM/dt) is a box of height
// v (L - a) / L = 14.25 N m/s per N at 15 m/s, lasting a / v = 67 ms >> the
// smoothing s = 4 ms (the plateau reaches full height). The smoothed
// derivative of white noise of std dev sigma per sample (dt = 1 ms) has std
// dev sigma ||h||, h_k = dt g'(k dt) for the Gaussian g of scale s:
// ||h||^2 ~ dt int g'^2 = dt / (4 sqrt(pi) s^3) = 2204 s^-2, ||h|| = 46.95
// /s. With sigma = 800 N m and threshold 8: P_min = 8 x 800 x 46.95 /
// 14.25 = 21.1 kN.
TEST(Plan, DetectorSmallestAxleInClosedForm) {
  Config model = Beam(20, SolverMethod::kModal, 0.001, 7);
  model.outputs.sections.push_back({"near", 1.0});
  PlanSpec s = ThreeMoments();
  s.roads = 2;
  s.simulated_tests = 0;
  s.noise_si["moment"] = 800.0;
  s.wim_detectors = {"near"};
  const PlanResult r = PlanInstrumentation(model, s);
  ASSERT_EQ(r.detectors.size(), 1u);
  const double s3 = std::pow(0.004, 3), gain = std::sqrt(0.001 / (4 * std::sqrt(M_PI) * s3));
  const double expected = 8 * 800 * gain / (15.0 * 19.0 / 20.0);
  std::printf("smallest axle %.1f N, closed form %.1f N\n", r.detectors[0].smallest_axle, expected);
  EXPECT_NEAR(r.detectors[0].smallest_axle, expected, 0.02 * expected);
  EXPECT_NEAR(expected, 21.1e3, 0.1e3);
  // And wim's own detector (SmoothedDerivative, DetectAxleBoxes at 8 robust
  // std devs) on records of one axle at 1.4 and 0.6 x that load crossing
  // the beam (moving force, the bridge's dynamics included), 800 N m of
  // noise, 10 seeds each: the heavier one is found (the box's height is
  // 11.2 noise std devs, a miss ~1e-4 a sample), the lighter one not
  // (4.8: above 8 only at 3.2 std devs of noise on the plateau's 67
  // samples, ~5e-2 chance a record).
  for (double factor : {1.4, 0.6}) {
    Config c = model;
    c.vehicles[0] = VehicleConfig{};
    c.vehicles[0].model = "moving_force";
    c.vehicles[0].speed = 15.0;
    MovingForceParameters axle;
    axle.axle_offsets = {0.0};
    axle.axle_load = {factor * r.detectors[0].smallest_axle};
    c.vehicles[0].parameters = axle;
    const SimulationResult run = Simulate(c);
    int found = 0;
    for (int seed = 1; seed <= 10; ++seed) {
      MeasuredRecord rec = MakeSyntheticRecord(run, {"moment:near"}, 1000, 0.0, 1);
      AddNoiseLevels(&rec, {800.0}, static_cast<unsigned long long>(seed));
      const Vector detector = SmoothedDerivative(rec.values.col(0), 0.001, 0.004);
      found += DetectAxleBoxes(detector, 0.0, 0.001, 8.0).empty() ? 0 : 1;
    }
    std::printf("axle of %.2f x the smallest: found on %d of 10 records\n", factor, found);
    if (factor > 1)
      EXPECT_GE(found, 9) << "x" << factor;
    else
      EXPECT_LE(found, 2) << "x" << factor;
  }
}

// The calibration a layout supports: the plan's std dev of EI from one
// simulated crossing against the spread of EI calibrated on 8 crossings of
// the richer model (80 elements, full FE, 0.5 ms) with independent noise
// of the layout's level. The sample std dev of 8 normal draws has a
// relative spread of 1 / sqrt(2 x 7) = 0.27: the band 0.45 - 1.8 is beyond
// two of them either way.
TEST(Plan, CalibrationStdDevMatchesTheSpreadOfCalibrations) {
  const Config model = Beam(20, SolverMethod::kModal, 0.001, 7);
  PlanSpec s = ThreeMoments();
  s.roads = 2;
  s.simulated_tests = 0;
  const PlanResult r = PlanInstrumentation(model, s);
  CalibrationSpec cal;
  cal.parameters.push_back({"bridge.flexural_rigidity", 14.45e9, 7e9, 30e9});
  cal.discretization_check = false;
  const ConfigFactory factory = [&](const std::vector<double>& v) {
    Config c = model;
    c.bridge.flexural_rigidity = v[0];
    return c;
  };
  const PlanCalibration planned = PlanCalibrationCrossing(factory, cal, r.proposed, 1000);
  ASSERT_EQ(planned.parameters.size(), 1u);
  const SimulationResult truth = Simulate(Beam(80, SolverMethod::kFull, 0.0005, 7));
  std::vector<double> estimates;
  for (int seed = 1; seed <= 8; ++seed) {
    MeasuredRecord rec = MakeSyntheticRecord(truth, r.proposed.channels, 1000, 0.0, 1);
    AddNoiseLevels(&rec, r.proposed.noise, 500 + static_cast<unsigned long long>(seed));
    rec.noise = r.proposed.noise;
    estimates.push_back(Calibrate(factory, rec, cal).estimate[0]);
  }
  double mean = 0, var = 0;
  for (double e : estimates) mean += e / estimates.size();
  for (double e : estimates) var += (e - mean) * (e - mean) / (estimates.size() - 1);
  const double spread = std::sqrt(var), stated = planned.parameters[0].std_dev_noise;
  std::printf("EI: stated std dev %.4g, spread of 8 calibrations %.4g (mean %.5g)\n", stated,
              spread, mean);
  EXPECT_GT(spread / stated, 0.45);
  EXPECT_LT(spread / stated, 1.8);
}

// Scenarios (vehicles x speeds): each scenario of one plan equals the plan
// of that vehicle at that speed alone (the same numbers: the bookkeeping
// adds nothing), and the layout's figures are the scenarios' means (the
// gross error their RMS). Noise in SI, so that it does not follow the
// first scenario's response.
TEST(Plan, ScenariosEqualTheirOwnPlans) {
  const Config model = Beam(20, SolverMethod::kModal, 0.001, 7);
  PlanSpec s = ThreeMoments();
  s.roads = 3;
  s.simulated_tests = 0;
  s.noise_si["moment"] = 3000.0;
  const Config three = [&] {
    ConfigDocument doc = ConfigDocumentFromString(
        "bridge: {type: beam, span: 20.0, flexural_rigidity: 1e10, mass_per_length: 8000}\n"
        "vehicles: [{include: vehicles/rigid_3axle.yaml, speed: 10}]\n",
        std::string(BRVEAN_SOURCE_DIR) + "/configs/plan_test.yaml");
    ExpandVehicleIncludes(&doc);
    return ParseConfig(doc);
  }();
  s.vehicles = {model.vehicles[0], three.vehicles[0]};
  s.vehicle_names = {"control_truck", "rigid_3axle"};
  s.speeds = {10.0, 20.0};
  const PlanResult all = PlanInstrumentation(model, s);
  ASSERT_EQ(all.proposed.scenarios.size(), 4u);
  double dynamic = 0, gross2 = 0;
  for (int k = 0; k < 4; ++k) {
    const PlanScenario& sc = all.proposed.scenarios[k];
    Config alone = model;
    alone.vehicles = {s.vehicles[k / 2]};
    alone.vehicles[0].speed = s.speeds[k % 2];
    PlanSpec one = ThreeMoments();
    one.roads = 3;
    one.simulated_tests = 0;
    one.noise_si["moment"] = 3000.0;
    const PlanScenario& own = PlanInstrumentation(alone, one).proposed.scenarios[0];
    EXPECT_EQ(sc.vehicle, s.vehicle_names[k / 2]);
    EXPECT_EQ(sc.speed, s.speeds[k % 2]);
    ASSERT_EQ(sc.axles.size(), own.axles.size());
    EXPECT_EQ(sc.axles.size(), k < 2 ? 2u : 3u);
    for (size_t a = 0; a < sc.axles.size(); ++a) {
      EXPECT_NEAR(sc.axles[a].static_error, own.axles[a].static_error, 1e-12);
      EXPECT_NEAR(sc.axles[a].dynamic_known_vehicle, own.axles[a].dynamic_known_vehicle, 1e-12);
    }
    dynamic += sc.dynamic_mean / 4;
    gross2 += sc.gross_error * sc.gross_error / 4;
  }
  EXPECT_NEAR(all.proposed.dynamic_mean, dynamic, 1e-12);
  EXPECT_NEAR(all.proposed.gross_error, std::sqrt(gross2), 1e-12);
}

TEST(Plan, BadSpecsAreInputErrors) {
  const Config model = Beam(20, SolverMethod::kModal, 0.001, 7);
  auto expect_input_error = [&](PlanSpec s, const std::string& part) {
    try {
      PlanInstrumentation(model, s);
      ADD_FAILURE() << "no error for " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  PlanSpec s = ThreeMoments();
  s.channels = {"q1", "nowhere"};
  expect_input_error(s, "'nowhere' is not an output");
  s.channels = {"q1", "amid"};
  expect_input_error(s, "acceleration");
  s.channels = {"q1", "q1"};
  expect_input_error(s, "listed twice");
  s = ThreeMoments();
  s.roads = 1;
  expect_input_error(s, "roads must be 2 - 64");
  s = ThreeMoments();
  s.rate_hz = 2000;
  expect_input_error(s, "at most record_rate");
  s = ThreeMoments();
  s.candidates = {"q1", "mid"};
  s.budget = 3;
  expect_input_error(s, "search.budget must be 1 to the number of candidates (2)");
  s = ThreeMoments();
  s.noise_fraction = NAN;
  expect_input_error(s, "noise must be a fraction");
  s = ThreeMoments();
  s.speeds = {15.0, -1.0};
  expect_input_error(s, "speeds must be in (0, 150]");
  Config moving = model;
  moving.vehicles[0].model = "moving_force";
  s = ThreeMoments();
  try {
    PlanInstrumentation(moving, s);
    ADD_FAILURE() << "a vehicle without dynamics was planned for";
  } catch (const InputError&) {
  }
}

}  // namespace
}  // namespace brvean
