// brvean calibrate: fit the model to measured records (docs/calibration.md).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>

#include "brvean/calibration.h"
#include "brvean/errors.h"
#include "cli/command_files.h"
#include "cli/commands.h"
#include "config/calibration_config.h"
#include "io/output_set.h"

namespace brvean {

void WriteSimulation(const Config& config, const SimulationResult& r, double wall, OutputSet* files);

void WriteCalibrateFiles(const CalibrationSetup& setup, const CalibrationResult& r, const std::string& output_dir,
                         OutputSet* out) {
  OutputSet& files = *out;
  const CalibrationSpec& spec = setup.spec;
  files.write_text("calibrated.yaml", setup.emit(r.estimate, output_dir));

  YAML::Emitter y;
  y.SetDoublePrecision(12);
  y << YAML::BeginMap;
  y << YAML::Key << "record" << YAML::Value << setup.record.file;
  y << YAML::Key << "parameters" << YAML::Value << YAML::BeginSeq;
  for (size_t j = 0; j < spec.parameters.size(); ++j) {
    const auto& p = spec.parameters[j];
    y << YAML::BeginMap << YAML::Key << "path" << YAML::Value << p.path;
    y << YAML::Key << "initial" << YAML::Value << r.initial[j];
    y << YAML::Key << "estimate" << YAML::Value << r.estimate[j];
    y << YAML::Key << "std_dev" << YAML::Value;
    if (std::isfinite(r.std_dev[j])) y << r.std_dev[j]; else y << ".inf";
    y << YAML::Key << "std_dev_noise" << YAML::Value;
    if (std::isfinite(r.std_dev_noise[j])) y << r.std_dev_noise[j]; else y << ".inf";
    y << YAML::Key << "discretization_error" << YAML::Value << r.discretization_error[j];
    y << YAML::Key << "bounds" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.lower << p.upper << YAML::EndSeq;
    y << YAML::Key << "at_bound" << YAML::Value << static_cast<bool>(r.at_bound[j]);
    const bool poor = std::find(r.poorly_determined.begin(), r.poorly_determined.end(), p.path) != r.poorly_determined.end();
    y << YAML::Key << "well_determined" << YAML::Value << !poor;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  if (spec.fit_time_shift)
    y << YAML::Key << "time_shift" << YAML::Value << YAML::BeginMap << YAML::Key << "initial" << YAML::Value
      << spec.time_shift_initial << YAML::Key << "estimate" << YAML::Value << r.time_shift << YAML::Key
      << "std_dev" << YAML::Value << r.time_shift_std_dev << YAML::Key << "bounds" << YAML::Value << YAML::Flow
      << YAML::BeginSeq << spec.time_shift_lower << spec.time_shift_upper << YAML::EndSeq << YAML::EndMap;
  for (const bool gains : {true, false}) {
    const std::vector<double>& v = gains ? r.channel_gain : r.channel_offset;
    const std::vector<double>& sd = gains ? r.channel_gain_std_dev : r.channel_offset_std_dev;
    if (v.empty()) continue;
    y << YAML::Key << (gains ? "channel_gains" : "channel_offsets") << YAML::Value << YAML::BeginMap;
    for (size_t c = 0; c < v.size(); ++c) {
      y << YAML::Key << setup.record.channels[c] << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "estimate" << YAML::Value << v[c] << YAML::Key << "std_dev" << YAML::Value;
      if (std::isfinite(sd[c])) y << sd[c]; else y << ".inf";
      y << YAML::EndMap;
    }
    y << YAML::EndMap;
  }
  if (!r.channel_gain.empty() || !r.channel_offset.empty())
    y << YAML::Key << "channel_corrections_note" << YAML::Value
      << "the model's channel = gain x response + offset (offsets in SI); gains with a Gaussian prior about 1 "
         "(calibration.channel_gain_std)";
  y << YAML::Key << "covariance" << YAML::Value
    << (r.covariance_ok ? "ceres::Covariance (DENSE_SVD) scaled by the residual variance"
                        : "rank deficient: the records do not determine every parameter");
  y << YAML::Key << "correlation" << YAML::Value << YAML::BeginSeq;
  for (int i = 0; i < r.correlation.rows(); ++i) {
    y << YAML::Flow << YAML::BeginSeq;
    for (int j = 0; j < r.correlation.cols(); ++j) {
      if (std::isfinite(r.correlation(i, j))) y << r.correlation(i, j); else y << ".nan";
    }
    y << YAML::EndSeq;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "poorly_determined" << YAML::Value << YAML::Flow << r.poorly_determined;
  y << YAML::Key << "cost_initial" << YAML::Value << r.cost_initial;
  y << YAML::Key << "cost_final" << YAML::Value << r.cost_final;
  y << YAML::Key << "residual_sigma" << YAML::Value << r.residual_sigma;
  y << YAML::Key << "residual_correlation_factor" << YAML::Value << r.correlation_factor;
  y << YAML::Key << "iterations" << YAML::Value << r.iterations;
  y << YAML::Key << "forward_runs" << YAML::Value << r.evaluations;
  if (!r.profile_jacobian.empty()) {
    y << YAML::Key << "profile_jacobian" << YAML::Value << r.profile_jacobian;
    y << YAML::Key << "tangent_runs" << YAML::Value << r.tangent_runs;
  }
  y << YAML::Key << "termination" << YAML::Value << r.termination;
  y << YAML::Key << "converged" << YAML::Value << r.converged;
  y << YAML::Key << "channels" << YAML::Value << YAML::BeginMap;
  for (const auto& c : r.channels)
    y << YAML::Key << c.name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "rms_error"
      << YAML::Value << c.rms_error << YAML::Key << "rms_error_percent" << YAML::Value << c.rms_error_percent
      << YAML::Key << "peak_error_percent" << YAML::Value << c.peak_error_percent << YAML::EndMap;
  y << YAML::EndMap;
  WriteAdequacy(r.adequacy, &y);
  std::vector<std::string> warnings = setup.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  if (!warnings.empty()) y << YAML::Key << "warnings" << YAML::Value << warnings;
  y << YAML::Key << "wall_time_s" << YAML::Value << r.wall_seconds;
  y << YAML::Key << "time_s" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "jacobians" << YAML::Value
    << r.jacobian_seconds << YAML::Key << "linear_solver" << YAML::Value << r.linear_solver_seconds << YAML::Key
    << "covariance" << YAML::Value << r.covariance_seconds << YAML::EndMap;
  y << YAML::EndMap;
  files.write_text("calibration.yaml", std::string(y.c_str()) + "\n");

  // fit.csv on the record's time base.
  const auto& rec = setup.record;
  std::vector<std::string> header = {"time"};
  for (const auto& ch : rec.channels) {
    header.push_back("measured:" + ch);
    header.push_back("simulated:" + ch);
  }
  Matrix fit(static_cast<int>(rec.time.size()), static_cast<int>(header.size()));
  for (size_t k = 0; k < rec.time.size(); ++k) {
    fit(k, 0) = rec.time[k];
    for (size_t c = 0; c < rec.channels.size(); ++c) {
      fit(k, 1 + 2 * c) = rec.values(k, c);
      fit(k, 2 + 2 * c) = r.fit_simulated(k, c);
    }
  }
  files.write_csv("fit.csv", header, fit);
  Matrix forces(r.final_run.wheel_forces.rows(), r.final_run.wheel_forces.cols() + r.final_run.axle_forces.cols());
  forces << r.final_run.wheel_forces, r.final_run.axle_forces;
  std::vector<std::string> fcols = {"time"};
  fcols.insert(fcols.end(), r.final_run.wheel_columns.begin(), r.final_run.wheel_columns.end());
  fcols.insert(fcols.end(), r.final_run.axle_columns.begin(), r.final_run.axle_columns.end());
  Matrix wf(forces.rows(), forces.cols() + 1);
  wf.col(0) = Eigen::Map<const Vector>(r.final_run.time.data(), r.final_run.time.size());
  wf.rightCols(forces.cols()) = forces;
  files.write_csv("wheel_forces.csv", fcols, wf);
}

int RunCalibrate(const CommonOptions& common) {
  ConfigDocument doc = LoadConfigDocument(common.config);
  for (const auto& o : common.overrides) ApplyOverride(&doc, o);
  CalibrationSetup setup = LoadCalibrationForRun(doc);
  if (!common.quiet)
    setup.spec.progress = [](const CalibrationIteration& s) {
      std::fprintf(stderr, "calibrate: iteration %3d  cost %.6e  change %+.3e  |step| %.3e  %s\n", s.iteration, s.cost,
                   s.cost_change, s.step_norm, s.successful ? "" : "(rejected)");
    };
  for (const auto& w : setup.warnings) std::fprintf(stderr, "brvean: warning: %s\n", w.c_str());
  OutputSet files(common.output_dir);
  const CalibrationResult r = Calibrate(setup.factory, setup.record, setup.spec);
  const CalibrationSpec& spec = setup.spec;
  WriteCalibrateFiles(setup, r, common.output_dir, &files);
  files.commit();
  for (const auto& w : r.warnings) std::fprintf(stderr, "brvean: warning: %s\n", w.c_str());
  if (!common.quiet) {
    std::printf("calibrate: %d iterations, %d forward runs, cost %.6g -> %.6g (%s)\n", r.iterations,
                r.evaluations, r.cost_initial, r.cost_final, r.converged ? "converged" : "not converged");
    for (size_t j = 0; j < spec.parameters.size(); ++j)
      std::printf("  %-36s %.6g +- %.3g%s\n", spec.parameters[j].path.c_str(), r.estimate[j], r.std_dev[j],
                  r.at_bound[j] ? "  (at bound)" : "");
    if (spec.fit_time_shift) std::printf("  %-36s %.6g +- %.3g s\n", "time_shift", r.time_shift, r.time_shift_std_dev);
    for (size_t c = 0; c < r.channel_gain.size(); ++c)
      std::printf("  gain %-31s %.6g +- %.3g\n", r.channels[c].name.c_str(), r.channel_gain[c], r.channel_gain_std_dev[c]);
    for (size_t c = 0; c < r.channel_offset.size(); ++c)
      std::printf("  offset %-29s %.6g +- %.3g\n", r.channels[c].name.c_str(), r.channel_offset[c],
                  r.channel_offset_std_dev[c]);
    for (const auto& c : r.channels)
      std::printf("  %-8s rms error %.3g%%  peak error %+.3g%%\n", c.name.c_str(), c.rms_error_percent,
                  c.peak_error_percent);
    std::printf("wrote %s/calibrated.yaml, calibration.yaml, fit.csv, wheel_forces.csv (%.1f s)\n",
                common.output_dir.c_str(), r.wall_seconds);
  }
  if (!r.converged) {
    std::fprintf(stderr, "brvean: error: calibration did not converge (%s); results written to %s\n",
                 r.termination.c_str(), common.output_dir.c_str());
    return 1;
  }
  return 0;
}

}  // namespace brvean
