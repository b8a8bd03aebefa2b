// Golden outputs of the library entry points that no shipped config reaches
// through the command line (see golden_digest.h): the identification
// benchmark of bench_identify with each prior, influence-line calibration
// and axle kinematics, the tangent-linear road sensitivities, and a profile
// calibration with the tangent-linear knot columns and the large-problem
// covariance. Configs are given as YAML text, so the digests do not depend
// on how the structs are laid out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "brvean/calibration.h"
#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"
#include "golden_digest.h"
#include "small_deck.h"

namespace brvean {
namespace {

using brvean_test::CheckGolden;
using brvean_test::Digest;

// bench_identify's case (1): the 40 m benchmark beam, two moving forces 4 m
// apart at 40 m/s, three moments at 200 Hz with 1% noise (seed 1).
const std::string kBenchmarkBeam = R"(bridge:
  type: beam
  span: 40
  flexural_rigidity: 1.274916e11
  mass_per_length: 12000
  mesh: {longitudinal: 40}
vehicles:
  - {model: moving_force, speed: 40, axle_offsets: [0, 4], axle_load: [5.0e3, 20.0e3]}
road: {approach: 0}
analysis: {method: modal, modes: 20, free_vibration: 0.9}
outputs:
  sections: [{name: q1, x: 10}, {name: mid, x: 20}, {name: q3, x: 30}]
)";

Config FromYaml(const std::string& text, const std::string& name) {
  return ParseConfig(ConfigDocumentFromString(text, name));
}

void AddIdentification(Digest* d, const std::string& label, const IdentificationResult& r) {
  std::vector<std::string> cols = r.axle_columns;
  d->add_matrix(label + "|forces", cols, r.forces);
  d->add_matrix(label + "|fit", r.channels, r.fit);
  for (size_t a = 0; a < r.static_weights.size(); ++a) d->add_number(label + "|static_weight " + cols[a], r.static_weights[a]);
  d->add_number(label + "|gross_weight", r.gross_weight);
  d->add_number(label + "|residual_norm", r.residual_norm);
  d->add_number(label + "|lambda", r.lambda);
  d->add_number(label + "|noise_scale", r.noise_scale);
  d->add_text(label + "|prior", ForcePriorName(r.prior));
  d->add_text(label + "|lines_kept", std::to_string(r.line_frequency.size()));
  if (!std::isnan(r.criterion_smooth)) d->add_number(label + "|criterion_smooth", r.criterion_smooth);
  if (!std::isnan(r.criterion_spectral)) d->add_number(label + "|criterion_spectral", r.criterion_spectral);
  if (!std::isnan(r.criterion_vehicle)) d->add_number(label + "|criterion_vehicle", r.criterion_vehicle);
}

TEST(GoldenLibrary, BenchmarkIdentificationEachPrior) {
  const Config c = FromYaml(kBenchmarkBeam, "benchmark");
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(c), {"q1", "mid", "q3"}, 200, 0.01, 1);
  Digest d;
  for (const auto& [name, prior] : {std::pair{"auto", ForcePrior::kAuto}, {"smooth", ForcePrior::kSmooth},
                                    {"spectral", ForcePrior::kSpectral}}) {
    IdentificationSpec spec;
    spec.prior = prior;
    AddIdentification(&d, name, IdentifyForces(c, rec, spec));
  }
  IdentificationSpec order2;
  order2.prior = ForcePrior::kSmooth;
  order2.order = 2;
  order2.rule = WeightRule::kDiscrepancy;
  MeasuredRecord stated = rec;
  stated.noise = {5e3, 5e3, 5e3};
  AddIdentification(&d, "smooth_order2_discrepancy", IdentifyForces(c, stated, order2));
  order2.rule = WeightRule::kLcurve;
  order2.order = 0;
  AddIdentification(&d, "smooth_order0_lcurve", IdentifyForces(c, rec, order2));
  AddIdentification(&d, "moses", IdentifyStaticWeights(c, rec));
  CheckGolden("library_benchmark_identification", d);
}

// The vehicle prior (also among auto's candidates) on a leaf-spring truck's
// record (ISO B road, 15 m/s, 3 moments, 2% noise; brvean's own model): its
// forces, evidence and the vehicle (quarter car, pitch ratio) it chose. The hyperparameters are a
// quasi-Newton optimum converged to 0.002 nats, fixed by it only to ~1e-3:
// held to 1e-6 relative (round-off moves them by far less); the forces,
// which depend on them smoothly, to the usual 1e-9 of their scale.
TEST(GoldenLibrary, TruckIdentificationVehiclePrior) {
  ConfigDocument doc = ConfigDocumentFromString(
      "bridge: {type: beam, span: 20.0, flexural_rigidity: 14.45e9, mass_per_length: 8613.5, mesh: {longitudinal: 20},"
      " damping: {ratio: 0.02, modes: [1, 2]}}\n"
      "outputs: {sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}, {name: q3, x: 15.0}]}\n"
      "vehicles: [{include: vehicles/control_truck.yaml, speed: 15.0}]\n"
      "road: {approach: 20.0, roughness: {model: iso8608, class: B, seed: 7, tyre_patch: 0.24}}\n"
      "analysis: {time_step: 0.001, method: modal, modes: 30, free_vibration: 0.3}\n",
      std::string(BRVEAN_SOURCE_DIR) + "/configs/golden_truck.yaml");
  ExpandVehicleIncludes(&doc);
  const Config c = ParseConfig(doc);
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(c), {"moment:q1", "moment:mid", "moment:q3"}, 1000, 0.02, 1);
  IdentificationSpec spec;
  spec.prior = ForcePrior::kVehicle;
  const IdentificationResult r = IdentifyForces(c, rec, spec);
  Digest d;
  AddIdentification(&d, "vehicle", r);
  d.add_number("vehicle|evidence", r.evidence_vehicle, 1e-6);
  d.add_number("vehicle|criterion", r.criterion_vehicle, 1e-6);
  d.add_number("vehicle|body_hz", r.vehicle_spectrum.body_hz, 1e-6);
  d.add_number("vehicle|hop_hz", r.vehicle_spectrum.hop_hz, 1e-6);
  d.add_number("vehicle|damping", r.vehicle_spectrum.damping, 1e-6);
  d.add_number("vehicle|mass_ratio", r.vehicle_spectrum.mass_ratio, 1e-6);
  d.add_number("vehicle|road_coherence", r.road_coherence, 1e-6);
  d.add_number("vehicle|pitch_ratio", r.vehicle_pitch_ratio, 1e-6);
  for (size_t a = 0; a < r.vehicle_axle_scales.size(); ++a)
    d.add_number("vehicle|axle_scale|" + std::to_string(a), r.vehicle_axle_scales[a], 1e-6);
  d.add_number("vehicle|dynamic_load_coefficient", r.dynamic_load_coefficient, 1e-6);
  d.add_text("vehicle|evaluations", std::to_string(r.evidence_evaluations));
  CheckGolden("library_truck_vehicle_prior", d);
}

TEST(GoldenLibrary, InfluenceLineCalibrationAndKinematics) {
  Config c = FromYaml(kBenchmarkBeam, "benchmark");
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(c), {"q1", "mid", "q3"}, 200, 0.01, 2);
  Digest d;
  const InfluenceLineTable table = CalibrateInfluenceLines(c, rec, 20);
  d.add_matrix("influence_lines", table.channels, table.values);
  d.add_number("influence_lines|smoothing", table.smoothing);
  AddIdentification(&d, "moses_calibrated", IdentifyStaticWeights(c, rec, &table));
  Config off = c;
  off.vehicles[0].speed = 37;
  off.vehicles[0].entry_time = 0.02;
  off.vehicles[0].get<MovingForceParameters>()->axle_offsets = {0, 4.4};
  KinematicsEstimate what;
  what.speed = what.spacing = what.entry_time = true;
  const KinematicsResult k = EstimateAxleKinematics(off, rec, what);
  d.add_number("kinematics|speed", k.speed);
  d.add_number("kinematics|entry_time", k.entry_time);
  d.add_number("kinematics|offset 1", k.axle_offsets[1]);
  d.add_number("kinematics|residual_final", k.residual_final);
  d.add_text("kinematics|evaluations", std::to_string(k.evaluations));
  CheckGolden("library_influence_lines_kinematics", d);
}

// The small deck on a road of cubic knots every 0.5 m, interleaf friction,
// modal: the run and its tangent-linear knot sensitivities.
const std::string kKnotRoad = R"(road:
  approach: 8.0
  roughness:
    model: knots
    x: [-8, -6, -4, -2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17]
    elevation: [0, 0.002, -0.001, 0.003, -0.002, 0.001, 0.004, -0.003, 0.0, 0.002, -0.001, 0.003, -0.002, 0.0,
                0.001, -0.004, 0.002, 0.0, -0.001, 0.002, 0.0, 0.0]
analysis: {time_step: 0.001, free_vibration: 0.3, method: modal, modes: 12}
)";

TEST(GoldenLibrary, RoadSensitivities) {
  const Config c = FromYaml(brvean_test::kSmallDeck + kKnotRoad, "knot_road");
  ASSERT_TRUE(RoadSensitivitySupported(c));
  RoadSensitivity s;
  for (int j = 0; j < static_cast<int>(c.road.roughness.profile_x.size()); ++j) s.knots.push_back(j);
  const SimulationResult r = Simulate(c, nullptr, &s);
  Digest d;
  d.add_matrix("outputs", r.output_columns, r.outputs);
  d.add_matrix("wheel_forces", r.wheel_columns, r.wheel_forces);
  // Every third knot's column (approach, span, run-out).
  for (size_t o = 0; o < r.output_sensitivity.size(); ++o)
    for (int j = 0; j < r.output_sensitivity[o].rows(); j += 3)
      d.add_matrix("sensitivity " + r.output_columns[o] + " knot " + std::to_string(j), {"d/dz"},
                   r.output_sensitivity[o].row(j).transpose());
  CheckGolden("library_road_sensitivities", d);
}

// A profile calibration (tire stiffness + 60 knots: the large-problem normal
// equations and covariance, tangent-linear knot columns) on the small deck,
// the record from a finer full-FE model with 2% noise.
TEST(GoldenLibrary, ProfileCalibration) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("brvean_golden_cal_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string road = "road: {approach: 8.0, roughness: {model: psd, coefficient: 4.0e-6, seed: 3}}\n";
  const std::string truth_text = brvean_test::kSmallDeck + road +
                                 "analysis: {time_step: 0.0005, free_vibration: 0.3, method: full}\n";
  ConfigDocument truth_doc = ConfigDocumentFromString(truth_text, "truth");
  for (const char* set : {"vehicles[0].interleaf_friction=0", "bridge.mesh.longitudinal=18", "bridge.mesh.transverse=9"})
    ApplyOverride(&truth_doc, set);
  const MeasuredRecord rec = MakeSyntheticRecord(Simulate(ParseConfig(truth_doc)), {"g1", "deflection:mid"}, 500.0,
                                                 0.02, 11);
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
                           "  measured: {file: " + (dir / "rec.csv").string() +
                           ", units: si, channels: [g1, deflection:mid]}\n"
                           "  time_shift: {initial: 0.0, bounds: [-0.02, 0.02]}\n"
                           "  parameters:\n"
                           "    - {path: \"vehicles[0].tire_stiffness\", initial: 1.6e6, bounds: [0.5e6, 5.0e6]}\n"
                           "    - {path: road.roughness, fit: profile, knots: 60}\n"
                           "  max_iterations: 8\n";
  ConfigDocument doc = ConfigDocumentFromString(text, (dir / "c.yaml").string());
  ApplyOverride(&doc, "vehicles[0].interleaf_friction=0");
  const CalibrationSetup s = LoadCalibration(doc);
  CalibrationSpec spec = s.spec;
  const CalibrationResult r = Calibrate(s.factory, s.record, spec);
  fs::remove_all(dir);
  Digest d;
  // Estimates to 1e-6 of their std dev, std devs to 1e-6 (golden_digest.h).
  for (size_t j = 0; j < r.estimate.size(); ++j) {
    d.add_number_within("estimate " + spec.parameters[j].path, r.estimate[j], 1e-6 * r.std_dev[j]);
    d.add_number("std_dev " + spec.parameters[j].path, r.std_dev[j], 1e-6);
  }
  d.add_number_within("time_shift", r.time_shift, 1e-6 * r.time_shift_std_dev);
  d.add_number("time_shift_std_dev", r.time_shift_std_dev, 1e-6);
  d.add_number("cost_final", r.cost_final);
  d.add_text("iterations", std::to_string(r.iterations));
  d.add_text("profile_jacobian", r.profile_jacobian);
  d.add_matrix("fit", s.record.channels, r.fit_simulated);
  CheckGolden("library_profile_calibration", d);
}

}  // namespace
}  // namespace brvean
