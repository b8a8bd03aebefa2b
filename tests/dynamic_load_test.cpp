// Identification of the dynamic part of real axle loads: the
// baseline of tools/bench_dynamic_loads on two of its cases, so that a change
// to identify that loses what it has is seen. The record: a library vehicle
// with leaf-spring hysteresis on an ISO 8608 class B road (tyre patch
// 0.24 m) at 15 m/s over the seed's Table 1 20 m beam, from full FE on 80
// elements at 0.5 ms; identified on 20 elements (its modes' impulse
// responses), 3 moment channels at 1 kHz, 2% noise, the default spec. The
// truth: the run's axle forces averaged over each identification sample.
// These are measurements of the current method, not the targets
// (dynamic part within 30%, correlation 0.95): the two-axle truck meets
// them here, the three-axle truck (a tandem 1.35 m apart) does not
// (docs/identification.md has the whole table).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "brvean/force_identification.h"
#include "brvean/identification_score.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

Config Beam(const std::string& vehicle, bool truth, const std::string& road = "B", double speed = 15.0) {
  const std::string text =
      std::string("bridge: {type: beam, span: 20.0, flexural_rigidity: 14.45e9, mass_per_length: 8613.5, ") +
      "mesh: {longitudinal: " + (truth ? "80" : "20") + "}, damping: {ratio: 0.02, modes: [1, 2]}}\n" +
      "outputs: {sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}, {name: q3, x: 15.0}]}\n" +
      "vehicles: [{include: vehicles/" + vehicle + ".yaml, speed: " + std::to_string(speed) + "}]\n" +
      "road: {approach: 20.0, roughness: {model: iso8608, class: " + road + ", seed: 7, tyre_patch: 0.24}}\n" +
      "analysis: {time_step: " + (truth ? "0.0005, method: full" : "0.001, method: modal") +
      ", modes: 30, free_vibration: 0.3}\n";
  ConfigDocument doc = ConfigDocumentFromString(text, std::string(BRVEAN_SOURCE_DIR) + "/configs/dynamic_load.yaml");
  ExpandVehicleIncludes(&doc);
  return ParseConfig(doc);
}

struct Mean {
  double static_error = 0, dynamic_error = 0, correlation = 0;
};

// The record's road of class `road`; the identification's config states
// `stated` (a known-vehicle prior simulates that class).
Mean ScoreSpec(const std::string& vehicle, const IdentificationSpec& spec, const std::string& road,
               const std::string& stated, double speed, IdentificationResult* out) {
  const Config truth = Beam(vehicle, true, road, speed), model = Beam(vehicle, false, stated, speed);
  const SimulationResult run = Simulate(truth);
  const MeasuredRecord rec = MakeSyntheticRecord(run, {"moment:q1", "moment:mid", "moment:q3"}, 1000, 0.02, 1);
  const IdentificationResult id = IdentifyForces(model, rec, spec);
  if (out) *out = id;
  std::vector<double> loads;
  for (const auto& a : AxleLayoutOf(model.vehicles[0], model.bridge).axles) loads.push_back(a.load);
  Mean m;
  const std::vector<AxleScore> scores = ScoreIdentification(run, id, loads);
  for (const AxleScore& s : scores) {
    std::printf("%s %s: static %+.2f%%, RPE %.2f%%, dynamic part error %.3f, correlation %.3f (RMS %.0f N)\n",
                vehicle.c_str(), s.axle.c_str(), 100 * s.static_error, 100 * s.rpe, s.dynamic_error,
                s.dynamic_correlation, s.dynamic_rms);
    m.static_error = std::max(m.static_error, std::abs(s.static_error));
    m.dynamic_error += s.dynamic_error / scores.size();
    m.correlation += s.dynamic_correlation / scores.size();
  }
  return m;
}

Mean Score(const std::string& vehicle, ForcePrior prior = ForcePrior::kAuto, const std::string& road = "B",
           double speed = 15.0, IdentificationResult* out = nullptr) {
  IdentificationSpec spec;
  spec.prior = prior;
  return ScoreSpec(vehicle, spec, road, road, speed, out);
}

// Measured (mean over axles, the default prior, which picks the vehicle
// prior here): control truck static errors <= 0.75%, dynamic error 0.137,
// correlation 0.990; three-axle truck static <= 0.95%, dynamic error 0.285,
// correlation 0.959 (the tandem's split identified since the vehicle prior
// joined auto; before it, 0.849 / 0.702). Asserted at about 1.4x the
// measured errors: a change that loses 40% of the accuracy fails.
TEST(DynamicLoads, BaselineOnTheBeam) {
  const Mean two = Score("control_truck");
  EXPECT_LT(two.static_error, 0.01);
  EXPECT_LT(two.dynamic_error, 0.19);
  EXPECT_GT(two.correlation, 0.97);
  const Mean three = Score("rigid_3axle");
  EXPECT_LT(three.static_error, 0.015);
  EXPECT_LT(three.dynamic_error, 0.40);
  EXPECT_GT(three.correlation, 0.92);
}

// The spectral prior where it failed worst on bench_dynamic_loads' cases:
// the three-axle truck at 25 m/s on class C and B roads. Its iteration
// prunes a line for good when the line's amplitude falls below 1e-6 of the
// weight; the lines left can make a dropped one wanted again, and its Bayes
// factor was then credited to the criterion (the evidence with the
// precisions integrated out) while its forces were not in the posterior:
// class C criterion +3237 against a maximised evidence of -2192, auto
// picked the line spectrum, dynamic error 3.44, RPE 40%; class B, where
// lines alternated in and out until the rounds ran out, +202 nats over it,
// 1.07. With the hyperpriors normalised, the integrated evidence cannot
// exceed the maximised one by more than what the lines left out are
// allowed (1 nat each below the readmission threshold, kReadmit):
// asserted, with lines_searched nats. Measured with the readmission:
// spectral 0.421 / 0.440 (C / B), asserted below 0.6 (the smooth prior on
// C: 0.440). Auto picks the vehicle prior on both: 0.250 / 0.240 (before it
// was among the candidates, the smooth prior: 0.440 / 0.440); asserted
// below 0.35.
TEST(DynamicLoads, SpectralPriorKeepsTheLinesItsCriterionCounts) {
  for (const char* road : {"C", "B"}) {
    IdentificationResult spectral, automatic;
    const Mean lines = Score("rigid_3axle", ForcePrior::kSpectral, road, 25.0, &spectral);
    EXPECT_LE(spectral.criterion_spectral, spectral.evidence_spectral + spectral.lines_searched) << road;
    EXPECT_LT(lines.dynamic_error, 0.6) << road;
    const Mean chosen = Score("rigid_3axle", ForcePrior::kAuto, road, 25.0, &automatic);
    EXPECT_LT(chosen.dynamic_error, 0.35) << road;
    std::printf("three-axle truck, class %s, 25 m/s: spectral criterion %.2f, maximised evidence %.2f, %zu of %d "
                "lines; auto chose %s\n", road, spectral.criterion_spectral, spectral.evidence_spectral,
                spectral.line_frequency.size(), spectral.lines_searched, ForcePriorName(automatic.prior));
  }
}

// The vehicle prior (a linear rigid body with bounce and pitch on a
// suspension, unsprung mass and tyre per axle, every axle on one road
// delayed by the spacing over the speed, its parameters by evidence) on the
// same records, against the smooth prior's on each: measured control truck
// 0.137 / 0.251 (correlation 0.991 / 0.967), three-axle truck 0.285 / 0.553
// (0.959 / 0.848): the common road separates the tandem's axles, which reach
// each point of it at different times. (Independent quarter cars on one
// road, the prior before the rigid body: 0.151 and 0.313 here; the rigid
// body searched by Nelder-Mead instead of with the evidence's gradient:
// 0.140 and 0.349; with the gradient but without the axles' dynamic
// scales: 0.145 and 0.341.) On the 12 road x speed cases of
// bench_dynamic_loads the vehicle prior's mean is 0.158 / 0.281 against the
// smooth prior's 0.257 / 0.521
// (docs/identification.md). Asserted: the two-axle truck gains at least
// 30% on the smooth prior, its correlation above 0.975; the three-axle
// truck at least 40%, its correlation above 0.94.
TEST(DynamicLoads, VehiclePriorOnTheBeam) {
  const Mean two = Score("control_truck", ForcePrior::kVehicle), two_smooth = Score("control_truck", ForcePrior::kSmooth);
  EXPECT_LT(two.static_error, 0.01);
  EXPECT_LT(two.dynamic_error, 0.7 * two_smooth.dynamic_error);
  EXPECT_GT(two.correlation, 0.975);
  const Mean three = Score("rigid_3axle", ForcePrior::kVehicle), three_smooth = Score("rigid_3axle", ForcePrior::kSmooth);
  EXPECT_LT(three.static_error, 0.02);
  EXPECT_LT(three.dynamic_error, 0.6 * three_smooth.dynamic_error);
  EXPECT_GT(three.correlation, 0.94);
}

// The known-vehicle prior (the truck known, the road not: its joint force
// covariances from the truck simulated on 8 other roads of class B, seeds 8
// .. 15; the record's road is seed 7) on the same records, against the
// vehicle prior's, which knows neither. Measured: control truck 0.114
// (correlation 0.994) against 0.137 (the joint bound, what a
// linear-Gaussian estimator that knew the truth's own statistics could
// expect: 0.127); three-axle truck 0.317 (0.946) against 0.285 — on this
// case worse; over bench_dynamic_loads' 12 road x speed cases better, 0.245
// against 0.280 (docs/identification.md). Asserted: the control truck at
// least 10% better than the vehicle prior, correlation above 0.99, static
// error below 1%; the three-axle truck below 0.35, correlation above 0.93.
TEST(DynamicLoads, KnownVehiclePriorOnTheBeam) {
  const Mean two = Score("control_truck", ForcePrior::kKnownVehicle);
  const Mean two_vehicle = Score("control_truck", ForcePrior::kVehicle);
  EXPECT_LT(two.static_error, 0.01);
  EXPECT_LT(two.dynamic_error, 0.9 * two_vehicle.dynamic_error);
  EXPECT_GT(two.correlation, 0.99);
  const Mean three = Score("rigid_3axle", ForcePrior::kKnownVehicle);
  EXPECT_LT(three.static_error, 0.02);
  EXPECT_LT(three.dynamic_error, 0.35);
  EXPECT_GT(three.correlation, 0.93);
}

// The known-vehicle prior's road class by evidence: the record's road is of
// class C (the three-axle truck at 10 m/s), the config states B, and the
// candidates are A - D. The prior's covariances at the record's class
// predict the record best, so the evidence should choose C (measured: by
// 9.4 nats over D, 19.7 over B, 35.6 over A); with the same seeds at each
// class, the chosen candidate is the prior of class C itself: its forces
// equal, bit for bit, those of the config that states C. And the class
// stated wrongly costs: measured 0.419 with B alone against 0.277 with C
// (asserted: the choice at least 15% better than B alone).
TEST(DynamicLoads, KnownVehicleRoadClassByEvidence) {
  IdentificationSpec spec;
  spec.prior = ForcePrior::kKnownVehicle;
  IdentificationResult stated_b, stated_c, chosen;
  const Mean b = ScoreSpec("rigid_3axle", spec, "C", "B", 10.0, &stated_b);
  const Mean c = ScoreSpec("rigid_3axle", spec, "C", "C", 10.0, &stated_c);
  spec.known_vehicle_classes = {"A", "B", "C", "D"};
  const Mean by_evidence = ScoreSpec("rigid_3axle", spec, "C", "B", 10.0, &chosen);
  EXPECT_EQ(stated_b.known_vehicle_class, "B");
  ASSERT_EQ(stated_b.known_vehicle_class_evidence.size(), 1u);
  EXPECT_EQ(chosen.known_vehicle_class, "C");
  ASSERT_EQ(chosen.known_vehicle_class_evidence.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    const auto& [cls, evidence] = chosen.known_vehicle_class_evidence[k];
    std::printf("class %s: log evidence %.2f\n", cls.c_str(), evidence);
    EXPECT_EQ(cls, std::string(1, static_cast<char>('A' + k)));  // class order
    EXPECT_LE(evidence, chosen.evidence_known_vehicle);
  }
  EXPECT_EQ(chosen.known_vehicle_class_evidence[1].second, stated_b.evidence_known_vehicle);
  EXPECT_EQ(chosen.evidence_known_vehicle, stated_c.evidence_known_vehicle);
  ASSERT_EQ(chosen.forces.rows(), stated_c.forces.rows());
  for (Eigen::Index k = 0; k < chosen.forces.size(); ++k) {
    if (!std::isnan(stated_c.forces(k))) {
      ASSERT_EQ(chosen.forces(k), stated_c.forces(k)) << k;
    }
  }
  std::printf("dynamic error: class B stated %.3f, C stated %.3f, chosen by evidence %.3f\n", b.dynamic_error,
              c.dynamic_error, by_evidence.dynamic_error);
  EXPECT_EQ(by_evidence.dynamic_error, c.dynamic_error);
  EXPECT_LT(by_evidence.dynamic_error, 0.85 * b.dynamic_error);
}

// The bound tests' case: the control truck on the beam, its 2% record and
// the record's channel noise at any stated fraction.
struct BoundCase {
  Config model = Beam("control_truck", false);
  SimulationResult run = Simulate(Beam("control_truck", true));
  std::vector<std::string> channels = {"moment:q1", "moment:mid", "moment:q3"};
  MeasuredRecord rec = MakeSyntheticRecord(run, channels, 1000, 0.02, 1);
  MeasuredRecord clean = MakeSyntheticRecord(run, channels, 1000, 0.0, 1);
  MeasuredRecord with_noise(double fraction) const {
    MeasuredRecord r = rec;
    r.noise = RecordNoiseLevels(clean, fraction);
    return r;
  }
};

// The run's force of axle a averaged over the samples in [t - dt/2, t + dt/2),
// written here independently of TruthBlockMean.
double RunBlockMean(const SimulationResult& run, size_t a, double t, double dt) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < run.time.size(); ++i)
    if (run.time[i] >= t - dt / 2 && run.time[i] < t + dt / 2) {
      sum += run.axle_forces(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a));
      ++n;
    }
  return sum / n;
}

// The Bayesian Cramer-Rao bound of the dynamic part (DynamicLoadBound) on the
// control-truck case. With noise 10^3 x the signal the records say nothing
// and the best estimate of the dynamic part d is zero: its expected error is
// the prior's, E ||(I - 11^T/L) d||^2 = tr((I - J) T (I - J)) = L r(0) -
// 1^T T 1 / L (T the Toeplitz matrix of the biased autocovariance r of the
// truth's block-averaged force over the axle's window, the mean's prior
// projected out), so the bound is sqrt(1 - 1^T T 1 / (L^2 r(0))): computed
// here from the truth independently, within 2e-3 (what 10^-6 of the signal's
// information changes). With 1e-7 of the signal the bound goes to zero
// (< 0.02: the operator has full column rank), and at the record's 2% it lies
// between. It is the expected error over loads with this spectrum, not a
// bound for this one realisation: identify's error on the record is printed
// beside it, not compared (measured: bound 0.238 / 0.214, identify 0.204 /
// 0.298 for the front / rear axle).
TEST(DynamicLoads, CramerRaoBoundLimits) {
  const BoundCase bc;
  const Config& model = bc.model;
  const SimulationResult& run = bc.run;
  const MeasuredRecord& rec = bc.rec;
  const IdentificationSpec spec;
  const std::vector<DynamicBound> none = DynamicLoadBound(model, bc.with_noise(1e3), spec, run);
  const std::vector<DynamicBound> two = DynamicLoadBound(model, bc.with_noise(0.02), spec, run);
  const std::vector<DynamicBound> exact = DynamicLoadBound(model, bc.with_noise(1e-7), spec, run);
  const IdentificationResult id = IdentifyForces(model, rec, spec);
  std::vector<double> loads;
  for (const auto& a : AxleLayoutOf(model.vehicles[0], model.bridge).axles) loads.push_back(a.load);
  const std::vector<AxleScore> scores = ScoreIdentification(run, id, loads);
  ASSERT_EQ(none.size(), scores.size());
  const double dt = id.time[1] - id.time[0];
  for (size_t a = 0; a < none.size(); ++a) {
    // The truth over the axle's window (where identify has it on the span).
    std::vector<double> d;
    for (size_t k = 0; k < id.time.size(); ++k) {
      if (!std::isfinite(id.forces(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(a)))) continue;
      d.push_back(RunBlockMean(run, a, id.time[k], dt));
    }
    const int len = static_cast<int>(d.size());
    ASSERT_EQ(len, none[a].samples);
    double mean = 0;
    for (double v : d) mean += v / len;
    for (double& v : d) v -= mean;
    std::vector<double> r(len, 0.0);
    for (int lag = 0; lag < len; ++lag)
      for (int k = 0; k + lag < len; ++k) r[lag] += d[k] * d[k + lag] / len;
    double ones = len * r[0];  // 1^T T 1
    for (int lag = 1; lag < len; ++lag) ones += 2.0 * (len - lag) * r[lag];
    const double prior_only = std::sqrt(1 - ones / (static_cast<double>(len) * len * r[0]));
    std::printf("bound %s: noise 1e3 %.4f (prior alone %.4f), 2%% %.4f, 1e-7 %.5f; identify at 2%%: %.3f\n",
                none[a].axle.c_str(), none[a].relative_error, prior_only, two[a].relative_error,
                exact[a].relative_error, scores[a].dynamic_error);
    EXPECT_NEAR(none[a].relative_error, prior_only, 2e-3);
    EXPECT_LT(exact[a].relative_error, 0.02);
    EXPECT_GT(two[a].relative_error, exact[a].relative_error);
    EXPECT_LT(two[a].relative_error, none[a].relative_error);
  }
}

// The joint-axle bound (BoundPrior::kJointAxles) in its limits. Without
// information (noise 1e3 x the signal) the posterior is the prior: each
// axle's expected error is its own prior's, E ||(I - 11^T/L) d||^2 =
// tr(T) - 1^T T 1 / L with T the window's block of the joint covariance,
// c_aa(i - j) from the whole record's block-averaged force (computed here
// from the run); the mean's wide prior drops out of the centred error. With
// noise 1e-7 the bound goes to zero. At 2% the common road lowers it below
// the independent axles' bound for the two-axle truck (printed). And the
// posterior mean's own error on the record (DynamicBound::estimate_error):
// 1 without information, near the bound at 2% (measured 0.097 / 0.083
// against the bound's 0.139 / 0.115).
TEST(DynamicLoads, JointAxleBoundLimits) {
  const BoundCase bc;
  const Config& model = bc.model;
  const SimulationResult& run = bc.run;
  const MeasuredRecord& rec = bc.rec;
  const IdentificationSpec spec;
  const auto joint = BoundPrior::kJointAxles;
  const std::vector<DynamicBound> none = DynamicLoadBound(model, bc.with_noise(1e3), spec, run, joint);
  const std::vector<DynamicBound> two = DynamicLoadBound(model, bc.with_noise(0.02), spec, run, joint);
  const std::vector<DynamicBound> two_independent = DynamicLoadBound(model, bc.with_noise(0.02), spec, run);
  const std::vector<DynamicBound> exact = DynamicLoadBound(model, bc.with_noise(1e-7), spec, run, joint);
  const IdentificationResult id = IdentifyForces(model, rec, spec);
  ASSERT_EQ(none.size(), 2u);
  const double dt = id.time[1] - id.time[0];
  const int nt = static_cast<int>(id.time.size());
  for (size_t a = 0; a < none.size(); ++a) {
    // The block-averaged force over the whole grid, its mean removed.
    std::vector<double> g(nt);
    std::vector<int> window;
    double mean = 0;
    for (int k = 0; k < nt; ++k) {
      g[k] = RunBlockMean(run, a, id.time[k], dt);
      mean += g[k] / nt;
      if (std::isfinite(id.forces(k, static_cast<Eigen::Index>(a)))) window.push_back(k);
    }
    for (double& v : g) v -= mean;
    const int len = static_cast<int>(window.size());
    ASSERT_EQ(len, none[a].samples);
    std::vector<double> c(nt, 0.0);  // c_aa(lag), biased, over the whole grid
    for (int lag = 0; lag < nt; ++lag)
      for (int k = 0; k + lag < nt; ++k) c[lag] += g[k] * g[k + lag] / nt;
    double trace = 0, ones = 0;
    for (int i = 0; i < len; ++i) {
      trace += c[0];
      for (int j = 0; j < len; ++j) ones += c[std::abs(window[i] - window[j])];
    }
    // The scored dynamic part: the window's force minus its own mean.
    double wmean = 0, wrms = 0;
    for (int k : window) wmean += (g[k] + mean) / len;
    for (int k : window) wrms += std::pow(g[k] + mean - wmean, 2) / len;
    const double prior_only = std::sqrt((trace - ones / len) / len) / std::sqrt(wrms);
    std::printf("joint bound %s: noise 1e3 %.4f (prior alone %.4f), 2%% %.4f (independent axles %.4f), 1e-7 %.5f\n",
                none[a].axle.c_str(), none[a].relative_error, prior_only, two[a].relative_error,
                two_independent[a].relative_error, exact[a].relative_error);
    EXPECT_NEAR(none[a].relative_error, prior_only, 2e-3);
    EXPECT_LT(exact[a].relative_error, 0.02);
    EXPECT_LT(two[a].relative_error, none[a].relative_error);
    // The posterior mean on this record: without information the prior's
    // mean, a dynamic part of zero (error 1); at the record's own 2% the
    // linear MMSE estimate, whose error on one realisation scatters about
    // its expectation, the bound (within 2x: a wrong sign or scale of the
    // estimate would put it at or above 1).
    std::printf("  its estimate on this record: noise 1e3 %.4f, 2%% %.4f\n", none[a].estimate_error,
                two[a].estimate_error);
    EXPECT_NEAR(none[a].estimate_error, 1.0, 1e-2);
    EXPECT_LT(two[a].estimate_error, 2 * two[a].relative_error);
    EXPECT_GT(two[a].estimate_error, 0.5 * two[a].relative_error);
    // The whole force's (relative_rpe, estimate_rpe). Its expected squared
    // error is the dynamic part's plus L times the mean's, so relative_rpe
    // >= relative_error x rms(d) / rms(f), rms(f)^2 = mean^2 + rms(d)^2;
    // without information the mean's prior (10 x the largest force wide)
    // makes it > 1; with 1e-7 of the signal it goes to zero. At 2% the
    // posterior mean's RPE on the record scatters about it (within 2x;
    // measured 1.07 / 0.85% expected, 0.75 / 0.61% on the record).
    const double frms = std::sqrt(wmean * wmean + wrms);
    std::printf("  whole force: expected RPE noise 1e3 %.3f, 2%% %.5f, 1e-7 %.2e; the estimate's at 2%% %.5f\n",
                none[a].relative_rpe, two[a].relative_rpe, exact[a].relative_rpe, two[a].estimate_rpe);
    EXPECT_GT(none[a].relative_rpe, 1.0);
    EXPECT_LT(exact[a].relative_rpe, 1e-3);
    EXPECT_GE(two[a].relative_rpe, two[a].relative_error * std::sqrt(wrms) / frms * (1 - 1e-9));
    EXPECT_LT(two[a].estimate_rpe, 2 * two[a].relative_rpe);
    EXPECT_GT(two[a].estimate_rpe, 0.5 * two[a].relative_rpe);
  }
  // The statistics from given runs: the truth's own run twice averages to
  // its own covariance (the same numbers); a run on another road of the
  // class (seed 8) gives another prior, an estimate still informative
  // (error below 0.5; the prior alone's is 1): measured 0.157 / 0.145
  // against the truth's own statistics' 0.097 / 0.083 (one road's
  // statistics; bench_dynamic_loads --vehicle-statistics averages several).
  const std::vector<SimulationResult> same = {run, run};
  const std::vector<DynamicBound> two_same = DynamicLoadBound(model, bc.with_noise(0.02), spec, run, joint, &same);
  Config other_road = Beam("control_truck", false);
  other_road.road.roughness.seed = 8;
  const std::vector<SimulationResult> other = {Simulate(other_road)};
  const std::vector<DynamicBound> two_other = DynamicLoadBound(model, bc.with_noise(0.02), spec, run, joint, &other);
  for (size_t a = 0; a < two.size(); ++a) {
    EXPECT_NEAR(two_same[a].estimate_error, two[a].estimate_error, 1e-9 * two[a].estimate_error);
    EXPECT_NEAR(two_same[a].relative_error, two[a].relative_error, 1e-9 * two[a].relative_error);
    std::printf("  with the statistics of another road: %.4f (its own: %.4f)\n", two_other[a].estimate_error,
                two[a].estimate_error);
    EXPECT_LT(two_other[a].estimate_error, 0.5);
  }
}

// A perfect identification scores 0 / 0 / 1: the truth itself, averaged
// the same way, scored against the run.
TEST(DynamicLoads, ScoreOfTheTruthIsPerfect) {
  const Config truth = Beam("control_truck", true);
  const SimulationResult run = Simulate(truth);
  IdentificationResult id;
  id.axle_columns = run.axle_columns;
  const double dt = 0.005;
  for (double t = dt / 2; t < run.time.back() - dt; t += dt) id.time.push_back(t);
  id.forces = Matrix::Constant(static_cast<Eigen::Index>(id.time.size()), 2, NAN);
  std::vector<double> loads;
  for (const auto& a : AxleLayoutOf(truth.vehicles[0], truth.bridge).axles) loads.push_back(a.load);
  for (size_t k = 0; k < id.time.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      if (id.time[k] < 2.0 || id.time[k] > 3.0) continue;  // "on the span" for 1 s
      id.forces(static_cast<Eigen::Index>(k), a) = RunBlockMean(run, static_cast<size_t>(a), id.time[k], dt);
    }
  id.static_weights = loads;
  for (const AxleScore& s : ScoreIdentification(run, id, loads)) {
    EXPECT_NEAR(s.rpe, 0.0, 1e-12);
    EXPECT_NEAR(s.dynamic_error, 0.0, 1e-9);
    EXPECT_NEAR(s.dynamic_correlation, 1.0, 1e-12);
    EXPECT_GT(s.dynamic_rms, 100.0);  // there is a dynamic part to find
    EXPECT_EQ(s.samples, 200);
  }
}

}  // namespace
}  // namespace brvean
