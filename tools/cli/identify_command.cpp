// brvean identify: moving axle forces from measured records (docs/identification.md).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "cli/command_files.h"
#include "cli/commands.h"
#include "cli/identify_run.h"
#include "config/calibration_config.h"
#include "io/output_set.h"

namespace brvean {
namespace {
const char* RuleName(WeightRule rule) {
  switch (rule) {
    case WeightRule::kGcv:
      return "gcv";
    case WeightRule::kLcurve:
      return "lcurve";
    case WeightRule::kDiscrepancy:
      return "discrepancy";
    case WeightRule::kGiven:
      break;
  }
  return "given";
}

// regularization: the prior used and its hyperparameters.
void WriteSpectralPrior(const IdentificationSetup& setup, const IdentificationResult& r,
                        YAML::Emitter& y) {
  y << YAML::Key << "regularization" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "prior" << YAML::Value << "spectral";
  y << YAML::Key << "prior_note" << YAML::Value
    << "sparse Bayesian learning of a line spectrum shared by the axles (amplitudes in proportion "
       "to axle_scale); "
       "line weights and the noise scale maximise the evidence";
  y << YAML::Key << "max_frequency" << YAML::Value << r.max_frequency;
  y << YAML::Key << "frequency_step" << YAML::Value << r.frequency_step;
  y << YAML::Key << "lines_searched" << YAML::Value << r.lines_searched;
  y << YAML::Key << "lines_kept" << YAML::Value << r.line_frequency.size();
  y << YAML::Key << "iterations" << YAML::Value << r.iterations;
  y << YAML::Key << "noise_scale" << YAML::Value << r.noise_scale;
  y << YAML::Key << "noise_scale_note" << YAML::Value
    << "the records' noise estimated from the evidence, as a multiple of measured.noise (or of 1% "
       "of each "
       "channel's RMS when not stated)";
  y << YAML::Key << "log_evidence" << YAML::Value << r.evidence_spectral;
  y << YAML::Key << "scale" << YAML::Value
    << (setup.spec.scale_by_weight ? "static_weights" : "none");
  y << YAML::Key << "axle_scale" << YAML::Value << YAML::Flow << r.regularization_scale;
  y << YAML::EndMap;
  // The kept lines, strongest first: the identified dynamic loads' spectrum.
  std::vector<int> order(r.line_frequency.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
    return r.line_amplitude.row(p).squaredNorm() > r.line_amplitude.row(q).squaredNorm();
  });
  y << YAML::Key << "line_spectrum" << YAML::Value << YAML::BeginSeq;
  for (int k : order) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "frequency" << YAML::Value
      << r.line_frequency[k];
    for (size_t a = 0; a < r.axle_columns.size(); ++a)
      y << YAML::Key << r.axle_columns[a] << YAML::Value
        << r.line_amplitude(k, static_cast<int>(a));
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "line_spectrum_note" << YAML::Value
    << "kept lines, strongest first: frequency (Hz) and each axle's amplitude (N) over its time on "
       "the span";
}

void WriteVehiclePrior(const IdentificationSetup& setup, const IdentificationResult& r,
                       YAML::Emitter& y) {
  y << YAML::Key << "regularization" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "prior" << YAML::Value << "vehicle";
  y << YAML::Key << "prior_note" << YAML::Value
    << "each vehicle's axle dynamic forces a Gaussian process: the tyre forces of a linear rigid "
       "body (bounce and "
       "pitch) on a suspension, unsprung mass and tyre per axle, its shares in proportion to "
       "axle_scale, every axle on "
       "the same road of white vertical velocity (a single axle: a quarter car), each axle's "
       "dynamic scale its own "
       "(axle_dynamic_scale); its parameters and the noise scale maximise the evidence";
  const QuarterCarSpectrum& q = r.vehicle_spectrum;
  y << YAML::Key << "quarter_car" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
    << "body_hz" << YAML::Value << q.body_hz << YAML::Key << "hop_hz" << YAML::Value << q.hop_hz
    << YAML::Key << "damping" << YAML::Value << q.damping << YAML::Key << "mass_ratio"
    << YAML::Value << q.mass_ratio << YAML::EndMap;
  y << YAML::Key << "quarter_car_note" << YAML::Value
    << "per axle: the body's bounce frequency on its suspension, the axle's hop frequency, the "
       "suspension's damping "
       "ratio, the unsprung over the sprung mass";
  y << YAML::Key << "pitch_ratio" << YAML::Value << r.vehicle_pitch_ratio;
  y << YAML::Key << "pitch_ratio_note" << YAML::Value
    << "the rigid body's pitch over its bounce frequency (vehicles of two or more axles; 1 "
       "otherwise)";
  y << YAML::Key << "axle_dynamic_scale" << YAML::Value << YAML::Flow << r.vehicle_axle_scales;
  y << YAML::Key << "axle_dynamic_scale_note" << YAML::Value
    << "per axle: its dynamic force's scale relative to its static share of the vehicle's (1 for "
       "each vehicle's "
       "first axle)";
  y << YAML::Key << "road_coherence" << YAML::Value << r.road_coherence;
  y << YAML::Key << "road_coherence_note" << YAML::Value
    << "the share of each axle's dynamic force that the rigid body on the vehicle's common road "
       "holds, the rest the "
       "axle's own (0 for single-axle vehicles)";
  y << YAML::Key << "dynamic_load_coefficient" << YAML::Value << r.dynamic_load_coefficient;
  y << YAML::Key << "dynamic_load_coefficient_note" << YAML::Value
    << "the prior's RMS dynamic force relative to the mean static axle weight (times axle_scale "
       "per axle)";
  y << YAML::Key << "noise_scale" << YAML::Value << r.noise_scale;
  y << YAML::Key << "log_evidence" << YAML::Value << r.evidence_vehicle;
  y << YAML::Key << "evidence_evaluations" << YAML::Value << r.evidence_evaluations;
  y << YAML::Key << "scale" << YAML::Value
    << (setup.spec.scale_by_weight ? "static_weights" : "none");
  y << YAML::Key << "axle_scale" << YAML::Value << YAML::Flow << r.regularization_scale;
  y << YAML::EndMap;
}

void WriteKnownVehiclePrior(const IdentificationResult& r, YAML::Emitter& y) {
  y << YAML::Key << "regularization" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "prior" << YAML::Value << "known_vehicle";
  y << YAML::Key << "prior_note" << YAML::Value
    << "the config's vehicle simulated on other roads of its road.roughness (seeds "
       "road.roughness.seed + 1 ..): its "
       "axle forces' joint auto- and cross-covariances, each axle's mean free; their scale and the "
       "noise scale "
       "maximise the evidence";
  y << YAML::Key << "roads" << YAML::Value << r.known_vehicle_roads;
  if (!r.known_vehicle_class.empty())
    y << YAML::Key << "road_class" << YAML::Value << r.known_vehicle_class;
  if (r.known_vehicle_class_evidence.size() > 1) {
    y << YAML::Key << "road_class_evidence" << YAML::Value << YAML::BeginMap;
    for (const auto& [c, e] : r.known_vehicle_class_evidence)
      y << YAML::Key << c << YAML::Value << e;
    y << YAML::EndMap;
    y << YAML::Key << "road_class_note" << YAML::Value
      << "the road_classes' log evidences (the same seeds at each class's level, the dynamic scale "
         "maximised in "
         "each): the largest chosen";
  }
  y << YAML::Key << "dynamic_scale" << YAML::Value << r.known_vehicle_scale;
  y << YAML::Key << "dynamic_scale_note" << YAML::Value
    << "the dynamic forces' scale relative to the simulated roads' (their roughness amplitude "
       "ratio, were the vehicle "
       "linear)";
  y << YAML::Key << "noise_scale" << YAML::Value << r.noise_scale;
  y << YAML::Key << "log_evidence" << YAML::Value << r.evidence_known_vehicle;
  y << YAML::Key << "expected_errors" << YAML::Value << YAML::BeginMap;
  for (size_t a = 0; a < r.axle_columns.size() && a < r.static_weight_std.size(); ++a) {
    y << YAML::Key << r.axle_columns[a] << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "static_weight_std" << YAML::Value << r.static_weight_std[a];
    y << YAML::Key << "dynamic_part" << YAML::Value << r.dynamic_error_expected[a];
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  y << YAML::Key << "expected_errors_valid" << YAML::Value << r.expected_errors_valid;
  y << YAML::Key << "expected_errors_note" << YAML::Value
    << "the posterior's: each axle's static weight std dev (N) and its dynamic part's expected "
       "error (a fraction of "
       "the dynamic part's RMS), if the forces were Gaussian with the simulated roads' covariances "
       "at dynamic_scale "
       "(an assumption; model error not included: false expected_errors_valid when the "
       "model-adequacy check fails)";
  y << YAML::EndMap;
}

void WriteSmoothPrior(const IdentificationSetup& setup, const IdentificationResult& r,
                      YAML::Emitter& y) {
  y << YAML::Key << "regularization" << YAML::Value << YAML::BeginMap << YAML::Key << "prior"
    << YAML::Value << "smooth" << YAML::Key << "order" << YAML::Value << setup.spec.order
    << YAML::Key << "rule" << YAML::Value << RuleName(setup.spec.rule) << YAML::Key << "weight"
    << YAML::Value << r.lambda << YAML::Key << "weight_note" << YAML::Value
    << "relative to trace(A^T W^2 A) / trace(L^T L)" << YAML::Key << "scale" << YAML::Value
    << (setup.spec.scale_by_weight ? "static_weights" : "none") << YAML::Key << "axle_scale"
    << YAML::Value << YAML::Flow << r.regularization_scale << YAML::Key << "correlation_time"
    << YAML::Value << (setup.spec.order > 0 ? setup.spec.correlation_time : 0.0) << YAML::EndMap;
}

// prior: auto's comparison, every prior's criterion.
void WritePriorComparison(const IdentificationResult& r, YAML::Emitter& y) {
  y << YAML::Key << "prior_comparison" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "chosen" << YAML::Value << ForcePriorName(r.prior);
  y << YAML::Key << "log_evidence_smooth" << YAML::Value << r.criterion_smooth;
  y << YAML::Key << "log_evidence_spectral" << YAML::Value << r.criterion_spectral;
  y << YAML::Key << "log_evidence_vehicle" << YAML::Value << r.criterion_vehicle;
  y << YAML::Key << "note" << YAML::Value
    << "each prior's log evidence with its hyperparameters integrated out (log-uniform "
       "hyperpriors; the vehicle "
       "prior's by Laplace's approximation), the noise scale maximised; the largest wins "
       "(regularization.prior: "
       "auto)";
  y << YAML::EndMap;
}

}  // namespace

void WriteAdequacy(const ModelAdequacy& a, YAML::Emitter* out) {
  YAML::Emitter& y = *out;
  y << YAML::Key << "model_adequacy" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "ratio" << YAML::Value << a.ratio << YAML::Key << "threshold" << YAML::Value
    << a.threshold;
  y << YAML::Key << "adequate" << YAML::Value << a.adequate;
  y << YAML::Key << "note" << YAML::Value
    << "residual RMS over the record's noise (estimated from the residual's second differences: "
       "white noise at "
       "the record's rate assumed), the largest channel's; about 1 when the model explains the "
       "record";
  y << YAML::Key << "channels" << YAML::Value << YAML::BeginMap;
  for (const ChannelAdequacy& c : a.channels) {
    y << YAML::Key << c.name << YAML::Value << YAML::Flow << YAML::BeginMap;
    y << YAML::Key << "ratio" << YAML::Value << c.ratio << YAML::Key << "residual_rms"
      << YAML::Value << c.residual_rms << YAML::Key << "noise_estimate" << YAML::Value
      << c.noise_estimate;
    if (c.noise_stated > 0) y << YAML::Key << "noise_stated" << YAML::Value << c.noise_stated;
    y << YAML::Key << "lag1_autocorrelation" << YAML::Value << c.lag1_autocorrelation
      << YAML::EndMap;
  }
  y << YAML::EndMap << YAML::EndMap;
}

namespace {
// influence_lines.csv (when calibrated from the record), forces.csv, fit.csv.
void WriteIdentifyTables(const IdentifyRun& run, OutputSet* files) {
  if (run.calibrated_lines) {
    const InfluenceLineTable& calibrated = run.lines;
    std::vector<std::string> ih = {"x"};
    ih.insert(ih.end(), calibrated.channels.begin(), calibrated.channels.end());
    Matrix il(static_cast<int>(calibrated.x.size()), static_cast<int>(ih.size()));
    il.col(0) = Eigen::Map<const Vector>(calibrated.x.data(), calibrated.x.size());
    il.rightCols(calibrated.values.cols()) = calibrated.values;
    files->write_csv("influence_lines.csv", ih, il);
  }
  const IdentificationResult& r = run.result;
  std::vector<std::string> header = {"time"};
  header.insert(header.end(), r.axle_columns.begin(), r.axle_columns.end());
  Matrix forces(static_cast<int>(r.time.size()), static_cast<int>(header.size()));
  forces.col(0) = Eigen::Map<const Vector>(r.time.data(), r.time.size());
  forces.rightCols(r.forces.cols()) = r.forces;
  files->write_csv("forces.csv", header, forces);

  std::vector<std::string> fh = {"time"};
  for (const auto& ch : r.channels) {
    fh.push_back("measured:" + ch);
    fh.push_back("simulated:" + ch);
  }
  Matrix fit(static_cast<int>(r.time.size()), static_cast<int>(fh.size()));
  for (size_t k = 0; k < r.time.size(); ++k) {
    fit(k, 0) = r.time[k];
    for (size_t c = 0; c < r.channels.size(); ++c) {
      fit(k, 1 + 2 * c) = r.measured(k, c);
      fit(k, 2 + 2 * c) = r.fit(k, c);
    }
  }
  files->write_csv("fit.csv", fh, fit);
}

// identification.yaml's static weights: per axle, gross, per group and vehicle.
void WriteWeights(const IdentificationSetup& setup, const IdentificationResult& r,
                  YAML::Emitter& y) {
  y << YAML::Key << "static_axle_weights" << YAML::Value << YAML::BeginMap;
  for (size_t a = 0; a < r.axle_columns.size(); ++a)
    y << YAML::Key << r.axle_columns[a] << YAML::Value << r.static_weights[a];
  y << YAML::EndMap;
  y << YAML::Key << "static_axle_weights_note" << YAML::Value
    << "mean of each identified force while the axle is on the span (N); forces.csv is nan off the "
       "span";
  y << YAML::Key << "gross_weight" << YAML::Value << r.gross_weight;
  const Config& weighed = setup.config;  // with the estimated offsets, if estimated
  y << YAML::Key << "axle_group_weights" << YAML::Value << YAML::BeginMap;
  for (const GroupWeight& g : AxleGroupWeights(weighed, r.static_weights))
    y << YAML::Key << g.name << YAML::Value << g.weight;
  y << YAML::EndMap;
  y << YAML::Key << "axle_group_weights_note" << YAML::Value
    << "sums over axles less than 2.0 m apart (tandems, tridems; EU Directive 96/53/EC) and single "
       "axles (N)";
  if (weighed.vehicles.size() > 1) {
    y << YAML::Key << "vehicle_gross_weights" << YAML::Value << YAML::BeginMap;
    for (const GroupWeight& g : VehicleWeights(weighed, r.static_weights))
      y << YAML::Key << g.name << YAML::Value << g.weight;
    y << YAML::EndMap;
  }
}

// identification.yaml's `estimated`: the kinematics estimated from the record.
void WriteEstimated(const KinematicsEstimate& est, const KinematicsResult& kin, YAML::Emitter& y) {
  y << YAML::Key << "estimated" << YAML::Value << YAML::BeginMap;
  if (est.speed) y << YAML::Key << "speed" << YAML::Value << kin.speed;
  y << YAML::Key << "entry_time" << YAML::Value << kin.entry_time;
  if (est.spacing)
    y << YAML::Key << "axle_offsets" << YAML::Value << YAML::Flow << kin.axle_offsets;
  if (est.lateral) {
    y << YAML::Key << "centreline_y" << YAML::Value << kin.centreline_y;
    y << YAML::Key << "centreline_y_std" << YAML::Value << kin.centreline_y_std;
    if (!kin.warning.empty()) y << YAML::Key << "warning" << YAML::Value << kin.warning;
  }
  y << YAML::Key << "residual_initial" << YAML::Value << kin.residual_initial;
  y << YAML::Key << "residual_final" << YAML::Value << kin.residual_final;
  y << YAML::Key << "method" << YAML::Value
    << "influence-line least squares over the whole record, weights projected out (grid + "
       "Nelder-Mead)";
  y << YAML::EndMap;
}

// identification.yaml's `discretization_check`: the weights' shift on the refined mesh.
void WriteDiscretization(const IdentificationResult& r, const DiscretizationCheck& c,
                         YAML::Emitter& y) {
  y << YAML::Key << "discretization_check" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "refined_mesh" << YAML::Value << YAML::Flow << YAML::BeginSeq
    << c.mesh_longitudinal;
  if (c.mesh_transverse > 0) y << c.mesh_transverse;
  y << YAML::EndSeq;
  y << YAML::Key << "refined_time_step" << YAML::Value << c.time_step;
  y << YAML::Key << "gross_weight_error" << YAML::Value << c.gross_weight_error;
  y << YAML::Key << "static_axle_weight_errors" << YAML::Value << YAML::BeginMap;
  for (size_t a = 0; a < c.static_weight_error.size() && a < r.axle_columns.size(); ++a)
    y << YAML::Key << r.axle_columns[a] << YAML::Value << c.static_weight_error[a];
  y << YAML::EndMap;
  y << YAML::Key << "converged" << YAML::Value << c.warning.empty();
  y << YAML::Key << "note" << YAML::Value
    << "the weights' shift on the mesh refined 1.5x both ways at half the time step, times 1.8 "
       "(Richardson), N";
  y << YAML::EndMap;
}

// identification.yaml's `baseline`: the drift removed.
void WriteBaseline(const IdentificationResult& r, YAML::Emitter& y) {
  y << YAML::Key << "baseline" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "removed" << YAML::Value << r.baseline.method;
  y << YAML::Key << "unloaded_samples" << YAML::Value << r.baseline.unloaded_samples;
  y << YAML::Key << "channels" << YAML::Value << YAML::BeginMap;
  for (size_t c = 0; c < r.baseline.offset.size(); ++c)
    y << YAML::Key << r.channels[c] << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "offset" << YAML::Value << r.baseline.offset[c] << YAML::Key << "slope" << YAML::Value
      << r.baseline.slope[c] << YAML::EndMap;
  y << YAML::EndMap;
  y << YAML::Key << "note" << YAML::Value
    << "offset + slope t (SI, SI/s) fitted where no axle is on the bridge and subtracted before "
       "identifying";
  y << YAML::EndMap;
}

}  // namespace

void WriteIdentifyFiles(const IdentificationSetup& setup, const IdentifyRun& run, OutputSet* out) {
  const bool moses = setup.method == "moses";
  const bool calibrate_il = run.calibrated_lines;
  WriteIdentifyTables(run, out);
  const IdentificationResult& r = run.result;

  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "method" << YAML::Value << setup.method;
  y << YAML::Key << "record" << YAML::Value << setup.record.file;
  if (!setup.channel_gains.empty() || !setup.channel_offsets.empty()) {
    y << YAML::Key << "channel_corrections" << YAML::Value << YAML::BeginMap;
    for (size_t c = 0; c < setup.record.channels.size(); ++c) {
      y << YAML::Key << setup.record.channels[c] << YAML::Value << YAML::Flow << YAML::BeginMap;
      if (!setup.channel_gains.empty())
        y << YAML::Key << "gain" << YAML::Value << setup.channel_gains[c];
      if (!setup.channel_offsets.empty())
        y << YAML::Key << "offset" << YAML::Value << setup.channel_offsets[c];
      y << YAML::EndMap;
    }
    y << YAML::Key << "note" << YAML::Value
      << "undone before identifying: (value - offset) / gain, offsets in SI";
    y << YAML::EndMap;
  }
  WriteWeights(setup, r, y);
  if (run.estimated) WriteEstimated(setup.estimate, run.kinematics, y);
  const bool spectral = !moses && r.prior == ForcePrior::kSpectral;
  if (spectral)
    WriteSpectralPrior(setup, r, y);
  else if (!moses && r.prior == ForcePrior::kVehicle)
    WriteVehiclePrior(setup, r, y);
  else if (!moses && r.prior == ForcePrior::kKnownVehicle)
    WriteKnownVehiclePrior(r, y);
  else if (!moses)
    WriteSmoothPrior(setup, r, y);
  if (moses)
    y << YAML::Key << "influence_lines" << YAML::Value
      << (calibrate_il ? std::string("calibrated from this record with the configured axle loads "
                                     "(influence_lines.csv)")
          : setup.influence_lines != "model"
              ? "calibrated, read from " + setup.influence_lines
              : std::string("static, from the bridge model (Moses 1979)"));
  if (!moses && !std::isnan(r.criterion_smooth) && !std::isnan(r.criterion_spectral))
    WritePriorComparison(r, y);
  y << YAML::Key << "residual_norm" << YAML::Value << r.residual_norm;
  y << YAML::Key << "solution_norm" << YAML::Value << r.solution_norm;
  y << YAML::Key << "unknowns" << YAML::Value << r.unknowns << YAML::Key << "equations"
    << YAML::Value << r.equations;
  if (!moses) y << YAML::Key << "effective_parameters" << YAML::Value << r.effective_parameters;
  if (!moses) y << YAML::Key << "static_fit_gross_weight" << YAML::Value << r.static_check_gross;
  if (moses) y << YAML::Key << "condition_number" << YAML::Value << r.condition_number;
  if (!moses) y << YAML::Key << "rate_hz" << YAML::Value << setup.spec.rate_hz;
  if (!moses) WriteAdequacy(r.adequacy, &y);
  if (setup.spec.baseline != Baseline::kNone) WriteBaseline(r, y);
  if (run.checked) WriteDiscretization(r, run.discretization, y);
  if (!r.warning.empty()) y << YAML::Key << "warning" << YAML::Value << r.warning;
  if (!moses && !spectral) {
    y << YAML::Key << "curves" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "weight" << YAML::Value << YAML::Flow << r.lambdas;
    y << YAML::Key << "gcv" << YAML::Value << YAML::Flow << r.gcv;
    y << YAML::Key << "lcurve_residual" << YAML::Value << YAML::Flow << r.lcurve_residual;
    y << YAML::Key << "lcurve_solution" << YAML::Value << YAML::Flow << r.lcurve_solution;
    y << YAML::EndMap;
  }
  y << YAML::Key << "wall_time_s" << YAML::Value << r.seconds;
  y << YAML::EndMap;
  out->write_text("identification.yaml", std::string(y.c_str()) + "\n");
}

int RunIdentify(const CommonOptions& common) {
  ConfigDocument doc = LoadConfigDocument(common.config);
  for (const auto& o : common.overrides) ApplyOverride(&doc, o);
  IdentificationSetup setup = LoadIdentification(doc);
  OutputSet files(common.output_dir);
  const IdentifyRun run = RunIdentification(&setup);
  const KinematicsResult& kin = run.kinematics;
  if (run.estimated && !common.quiet) {
    std::printf("estimate: speed %.4g m/s, entry time %.4g s, axle offsets", kin.speed,
                kin.entry_time);
    for (double o : kin.axle_offsets) std::printf(" %.4g", o);
    if (setup.estimate.lateral)
      std::printf(" m, centre line y %.3f +- %.3f", kin.centreline_y, kin.centreline_y_std);
    std::printf(" m; influence-line residual %.4g -> %.4g (%d evaluations, %.2f s)\n",
                kin.residual_initial, kin.residual_final, kin.evaluations, kin.seconds);
  }
  const IdentificationResult& r = run.result;
  if (run.estimated && !kin.warning.empty() && !common.quiet)
    std::fprintf(stderr, "brvean: warning: identification.estimate: %s\n", kin.warning.c_str());
  if (!r.warning.empty() && !common.quiet)
    std::fprintf(stderr, "brvean: warning: %s\n", r.warning.c_str());
  WriteIdentifyFiles(setup, run, &files);
  files.commit();
  const bool moses = setup.method == "moses";
  const bool spectral = !moses && r.prior == ForcePrior::kSpectral;
  const bool calibrate_il = run.calibrated_lines;
  if (!common.quiet) {
    if (spectral)
      std::printf(
          "identify (%s, spectral prior): %d unknowns, %d equations, %zu of %d lines kept up to "
          "%.3g Hz, "
          "noise %.3g x stated, %d iterations, %.2f s\n",
          setup.method.c_str(), r.unknowns, r.equations, r.line_frequency.size(), r.lines_searched,
          r.max_frequency, r.noise_scale, r.iterations, r.seconds);
    else if (!moses && r.prior == ForcePrior::kVehicle)
      std::printf(
          "identify (%s, vehicle prior): %d unknowns, %d equations, body %.3g Hz, pitch x%.3g, hop "
          "%.3g Hz, "
          "damping %.3g, road coherence %.3g, dynamic load coefficient %.3g, noise %.3g x stated, "
          "%.2f s\n",
          setup.method.c_str(), r.unknowns, r.equations, r.vehicle_spectrum.body_hz,
          r.vehicle_pitch_ratio, r.vehicle_spectrum.hop_hz, r.vehicle_spectrum.damping,
          r.road_coherence, r.dynamic_load_coefficient, r.noise_scale, r.seconds);
    else if (!moses && r.prior == ForcePrior::kKnownVehicle)
      std::printf(
          "identify (%s, known-vehicle prior): %d unknowns, %d equations, %d simulated roads%s%s, "
          "dynamic "
          "scale %.3g, noise %.3g x stated, %.2f s\n",
          setup.method.c_str(), r.unknowns, r.equations, r.known_vehicle_roads,
          r.known_vehicle_class.empty() ? "" : " of class ", r.known_vehicle_class.c_str(),
          r.known_vehicle_scale, r.noise_scale, r.seconds);
    else
      std::printf("identify (%s): %d unknowns, %d equations, weight %.3g (%s), %.2f s\n",
                  setup.method.c_str(), r.unknowns, r.equations, r.lambda,
                  moses ? "none" : RuleName(setup.spec.rule), r.seconds);
    for (size_t a = 0; a < r.axle_columns.size(); ++a)
      std::printf("  %-12s static weight %.1f N (%.1f kg)\n", r.axle_columns[a].c_str(),
                  r.static_weights[a], r.static_weights[a] / 9.81);
    for (const GroupWeight& g : AxleGroupWeights(setup.config, r.static_weights))
      if (g.last_axle > g.first_axle)
        std::printf("  %-12s group weight %.1f N (%.1f kg)\n", g.name.c_str(), g.weight,
                    g.weight / 9.81);
    std::printf(
        "  gross weight %.1f N (%.1f kg)\nwrote %s/forces.csv, identification.yaml, fit.csv%s\n",
        r.gross_weight, r.gross_weight / 9.81, common.output_dir.c_str(),
        calibrate_il ? ", influence_lines.csv" : "");
  }
  return 0;
}

}  // namespace brvean
