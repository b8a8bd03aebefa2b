// Calibration of the forward model to measured records (docs/calibration.md, section
// `calibration`): nonlinear least squares over any numeric config values,
// with bounds, an optional time shift between record and model, per-channel
// noise weights and a robust loss, solved by Ceres (Levenberg-Marquardt).
//
// The inverse layer never reads YAML: the caller passes a function that maps
// parameter values onto a complete Config (tools/ does it on the YAML tree).
// Each evaluation is a forward run (interaction_solver.h), made once per
// point by Ceres' EvaluationCallback; the Jacobian is by finite differences
// over the parameters, the perturbed runs done in parallel threads, except
// the road knots' columns (fit: profile), which the tangent-linear model of
// the run gives for all knots at once (RoadSensitivity); the time shift's
// column comes free from the simulated signal's time derivative.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "brvean/config.h"
#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/linear_algebra.h"
#include "brvean/model_adequacy.h"
#include "brvean/record.h"

namespace brvean {

struct CalibrationParameter {
  std::string path;  // what the factory substitutes (tools: a config path); the inverse layer only reports it
  double initial = 0.0, lower = 0.0, upper = 0.0;
  // Flag as poorly determined when std_dev > 25% of the estimate (off for
  // values near zero by nature, e.g. roughness knots, judged against their prior).
  bool relative_check = true;
  double prior_sigma = 0.0;  // for relative_check == false: poorly determined if std_dev > 0.7 prior_sigma
  // The road knot (index into road.roughness profile_x / profile_elevation)
  // whose elevation this parameter is, or -1: such columns come from the
  // tangent-linear model (RoadSensitivity) instead of finite differences.
  int road_knot = -1;
};

// A Gaussian prior residual (theta_a - theta_b - mean) / sigma (b = -1: theta_b = 0),
// e.g. the roughness PSD's increments between profile knots.
struct PriorResidual {
  int a = -1, b = -1;
  double sigma = 1.0;
  double mean = 0.0;  // (theta_a - theta_b - mean) / sigma
};

enum class LossType { kNone, kHuber, kCauchy, kSoftL1 };

// One iteration of the fit, for progress reports.
struct CalibrationIteration {
  int iteration = 0;
  double cost = 0.0, cost_change = 0.0, step_norm = 0.0;
  bool successful = true;
};

struct CalibrationSpec {
  std::vector<CalibrationParameter> parameters;
  std::vector<PriorResidual> priors;
  bool fit_time_shift = false;
  double time_shift_initial = 0.0, time_shift_lower = 0.0, time_shift_upper = 0.0;
  // Sensor realities: a gain per channel (the gauge factor, the bridge's
  // transverse distribution at the gauge), fitted with a Gaussian prior about
  // 1 of std dev channel_gain_std, within [0.5, 1.5]; an offset per channel
  // (SI), free. The model's channel c is then gain_c * response_c + offset_c.
  // The gains' common factor trades with the bridge's stiffness (a static
  // response is proportional to both): the prior decides it where the
  // dynamics do not.
  bool channel_gains = false, channel_offsets = false;
  double channel_gain_std = 0.05;
  LossType loss = LossType::kNone;
  double loss_scale = 1.0;  // SI units of the channels (e.g. strain)
  int max_iterations = 50;
  int threads = 0;  // 0: hardware concurrency
  double relative_step = 1e-3;  // finite-difference step in scaled parameters
  // Estimate the estimates' discretisation error by one refinement (mesh x1.5
  // both ways, half the time step) at the estimate; it enters std_dev.
  bool discretization_check = true;
  // Jacobian columns of road knot elevations (road.roughness.elevation[i],
  // i.e. fit: profile) by the tangent-linear model of the run, all knots in
  // one run (RoadSensitivitySupported: modal, moving_force, the rigid
  // trucks undamped or with axle hop);
  // false, or where unsupported: finite differences, one run per knot.
  bool profile_tangent = true;
  // Jacobian columns of bridge values (modal method): the finite difference
  // runs on a first-order perturbation of the base point's preparation
  // (PerturbPreparation: no eigen solve, no factorisation) instead of a fresh
  // preparation; false, or where it does not apply: fresh preparations.
  bool bridge_perturbation = true;
  // Called after each Levenberg-Marquardt iteration (the CLI prints a line);
  // empty: silent.
  std::function<void(const CalibrationIteration&)> progress;
};

// Builds the complete forward config for parameter values (in `parameters` order).
using ConfigFactory = std::function<Config(const std::vector<double>&)>;

struct ChannelFit {
  std::string name;
  double rms_error = 0.0;            // SI
  double peak_error_percent = 0.0;   // (simulated peak - measured peak) / measured peak
  double rms_error_percent = 0.0;    // of the measured RMS
};

// Uncertainty of each estimate (SI):
//  std_dev_noise: ceres::Covariance (DENSE_SVD) of the weighted problem times
//    the residual variance 2 cost / (m - n), inflated by the residuals'
//    integrated autocorrelation (model error is not white: Geyer's initial
//    positive sequence per channel);
//  discretization_error: the shift of the estimate that one mesh/time-step
//    refinement produces (linearised, Gauss-Newton from the optimum), scaled
//    by Richardson's q^2/(q^2 - 1) for q = 1.5, second order;
//  std_dev = sqrt(std_dev_noise^2 + discretization_error^2).
struct CalibrationResult {
  std::vector<double> initial, estimate, std_dev, std_dev_noise, discretization_error;
  double correlation_factor = 1.0;  // autocorrelation inflation of the covariance
  std::vector<bool> at_bound;
  double time_shift = 0.0, time_shift_std_dev = 0.0;
  // Per channel (CalibrationSpec::channel_gains / channel_offsets; empty
  // when not fitted): estimate and std dev (noise, with the residuals'
  // correlation factor, combined with the discretisation error as the
  // parameters' are). The time shift's std dev likewise.
  std::vector<double> channel_gain, channel_gain_std_dev, channel_offset, channel_offset_std_dev;
  // Std dev of the unknowns after the parameters and the time shift (the
  // gains, then the offsets), SI; and their discretisation errors (zero
  // without the check), the time shift's too.
  std::vector<double> extra_std_dev, extra_discretization_error;
  double time_shift_discretization_error = 0.0;
  Matrix correlation;  // over parameters (+ time shift, + gains, + offsets, if fitted)
  bool covariance_ok = false;
  std::vector<std::string> poorly_determined;
  double cost_initial = 0.0, cost_final = 0.0;
  double residual_sigma = 0.0;  // sqrt(2 cost / (m - n)), in noise units
  int iterations = 0;
  int evaluations = 0;    // forward runs (a tangent-linear run counts as one)
  int tangent_runs = 0;   // of which runs with the knot sensitivities
  std::string profile_jacobian;  // "tangent-linear", "finite differences", or empty (no knots)
  std::string termination;
  bool converged = false;
  std::vector<ChannelFit> channels;
  // The final fit's residual against the record's own noise: whether the
  // model explains the record (model_adequacy.h); its warning in `warnings`.
  ModelAdequacy adequacy;
  std::vector<std::string> warnings;
  Matrix fit_simulated;  // record samples x channels, SI, final model
  SimulationResult final_run;
  double wall_seconds = 0.0;
  // Where the time went: forming Jacobians (forward runs), the Levenberg-
  // Marquardt linear solves, the covariance.
  double jacobian_seconds = 0.0, linear_solver_seconds = 0.0, covariance_seconds = 0.0;
};

// Throws InputError for inconsistent inputs (unknown channel, bounds),
// RunError if the forward model fails at the initial point.
CalibrationResult Calibrate(const ConfigFactory& factory, const MeasuredRecord& record,
                            const CalibrationSpec& spec);

// Silences Ceres' own log output (glog) in this process: brvean reports rank
// deficiency and failures itself. The library does not call it (a host
// application's logging is its own); the command line does, once.
void QuietCeresLogging();

}  // namespace brvean
