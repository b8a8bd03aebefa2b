// Calibration by Ceres. See calibration.h; the forward model behind the
// residuals is calibration_evaluator.h, the uncertainty calibration_uncertainty.h.
#include "brvean/calibration.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "brvean/errors.h"
#include "calibration_evaluator.h"
#include "calibration_uncertainty.h"

namespace brvean {
namespace {

using calibration::Evaluator;
using calibration::kLargeProblem;

// One residual of the record (sample-major, channel-minor), read from the
// evaluator's forward run at the point Ceres evaluates.
class ResidualCost : public ceres::CostFunction {
 public:
  ResidualCost(Evaluator* e, int index) : e_(e), index_(index) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(e->unknowns());
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    try {
      e_->ensure(params[0], jacobians != nullptr && jacobians[0] != nullptr);
    } catch (const RunError&) {
      return false;  // Ceres treats the step as unsuccessful and shrinks it
    }
    residuals[0] = e_->residual()(index_);
    if (jacobians && jacobians[0]) std::copy_n(e_->jacobian().row(index_).data(), e_->unknowns(), jacobians[0]);
    return true;
  }

 private:
  Evaluator* e_;
  int index_;
};

// (x_a s_a - x_b s_b - mean) / sigma on the scaled unknowns.
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(int nx, const PriorResidual& p, double scale_a, double scale_b) : nx_(nx), p_(p), sa_(scale_a), sb_(scale_b) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(nx);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double* x = params[0];
    residuals[0] = (x[p_.a] * sa_ - (p_.b >= 0 ? x[p_.b] * sb_ : 0.0) - p_.mean) / p_.sigma;
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + nx_, 0.0);
      jacobians[0][p_.a] = sa_ / p_.sigma;
      if (p_.b >= 0) jacobians[0][p_.b] = -sb_ / p_.sigma;
    }
    return true;
  }

 private:
  int nx_;
  PriorResidual p_;
  double sa_, sb_;
};

class Progress : public ceres::IterationCallback {
 public:
  explicit Progress(const std::function<void(const CalibrationIteration&)>& report) : report_(report) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    report_({s.iteration, s.cost, -s.cost_change, s.step_norm, s.step_is_successful});
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(const CalibrationIteration&)>& report_;
};

// Ends the fit once a successful step has moved every unknown by less than
// kStepInSigma of its standard deviation from the noise as calibration.yaml
// reports it (std_dev_noise: (J^T J)^-1 at the new point times the residual
// variance 2 cost / (m - n) and the residuals' correlation factor). Each further trial
// costs a forward run, and none can move an estimate by a meaningful part of
// its uncertainty: near the solution Gauss-Newton's steps shrink faster than
// linearly (the shipped Ma Tau Wai fit: 0.27, 0.094, 0.0029 in scaled units,
// then only rejected trials). ASSUMPTION: 0.1 sigma, so the step after it
// would be ~0.01 sigma or less. Small problems only (a roughness profile's
// hundreds of unknowns end by Ceres' tolerances).
constexpr double kStepInSigma = 0.1;

class SmallStep : public ceres::IterationCallback {
 public:
  SmallStep(Evaluator* ev, const double* x, int nx, int channels)
      : ev_(ev), x_(x), nx_(nx), channels_(channels), before_(x, x + nx) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (!s.step_is_successful || s.iteration == 0) return ceres::SOLVER_CONTINUE;
    const std::vector<double> before = before_;
    before_.assign(x_, x_ + nx_);
    try {
      ev_->ensure(x_, true);  // Ceres has just evaluated the Jacobian here: no run
    } catch (const RunError&) {
      return ceres::SOLVER_CONTINUE;
    }
    const Matrix j = ev_->full_jacobian();
    const Eigen::LDLT<Matrix> normal(j.transpose() * j);
    if (normal.info() != Eigen::Success || !normal.isPositive()) return ceres::SOLVER_CONTINUE;
    const Matrix inverse = normal.solve(Matrix::Identity(nx_, nx_));
    const double s2 = 2 * s.cost / std::max<double>(1.0, static_cast<double>(j.rows() - nx_)) *
                      calibration::ResidualCorrelationFactor(ev_->residual(), channels_);
    for (int k = 0; k < nx_; ++k) {
      const double sigma = std::sqrt(inverse(k, k) * s2);
      if (!(std::abs(x_[k] - before[k]) < kStepInSigma * sigma)) return ceres::SOLVER_CONTINUE;
    }
    stopped_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  bool stopped() const { return stopped_; }

 private:
  Evaluator* ev_;
  const double* x_;
  int nx_, channels_;
  std::vector<double> before_;
  bool stopped_ = false;
};

ceres::LossFunction* MakeLoss(LossType type, double scale) {
  switch (type) {
    case LossType::kHuber:
      return new ceres::HuberLoss(scale);
    case LossType::kCauchy:
      return new ceres::CauchyLoss(scale);
    case LossType::kSoftL1:
      return new ceres::SoftLOneLoss(scale);
    case LossType::kNone:
      break;
  }
  return nullptr;
}

void ValidateSpec(const CalibrationSpec& spec, const MeasuredRecord& record) {
  auto bad = [](const std::string& what) { throw InputError("CalibrationSpec: " + what); };
  if (spec.parameters.empty() && !spec.fit_time_shift && !spec.channel_gains && !spec.channel_offsets)
    bad("nothing to fit (no parameters, no time shift, no channel gains or offsets)");
  const int nc = static_cast<int>(record.channels.size());
  const int nx = static_cast<int>(spec.parameters.size()) + (spec.fit_time_shift ? 1 : 0) +
                 (spec.channel_gains ? nc : 0) + (spec.channel_offsets ? nc : 0);
  if (spec.channel_gains && !(spec.channel_gain_std > 0 && spec.channel_gain_std <= 0.5))
    bad("channel_gain_std must be in (0, 0.5] (the gauges' gain uncertainty, e.g. 0.05)");
  for (const CalibrationParameter& p : spec.parameters) {
    if (!(std::isfinite(p.lower) && std::isfinite(p.upper) && p.lower < p.upper))
      bad(p.path + ": bounds must be finite with lower < upper");
    if (!(p.initial >= p.lower && p.initial <= p.upper)) bad(p.path + ": initial must lie within the bounds");
  }
  if (spec.fit_time_shift && !(spec.time_shift_lower < spec.time_shift_upper &&
                               spec.time_shift_initial >= spec.time_shift_lower &&
                               spec.time_shift_initial <= spec.time_shift_upper))
    bad("time_shift: bounds lower < upper with the initial value within");
  for (const PriorResidual& p : spec.priors)
    if (p.a < 0 || p.a >= nx || p.b >= nx || !(p.sigma > 0)) bad("a prior residual names no unknown or has sigma <= 0");
  if (spec.loss != LossType::kNone && !(spec.loss_scale > 0)) bad("loss.scale must be positive");
  if (spec.max_iterations < 1) bad("max_iterations must be at least 1");
  if (!(spec.relative_step > 0)) bad("relative_step must be positive");
  if (record.values.rows() != static_cast<Eigen::Index>(record.time.size()) ||
      record.values.cols() != static_cast<Eigen::Index>(record.channels.size()))
    bad(record.file + ": one value per channel and sample");
  if (record.time.size() < 4 || static_cast<int>(record.values.size()) <= nx)
    throw InputError(record.file + ": too short a record (" + std::to_string(record.time.size()) + " samples of " +
                     std::to_string(record.channels.size()) + " channels for " + std::to_string(nx) +
                     " unknowns): calibration needs more samples than unknowns, and at least 4");
}

// The record must be a record of this crossing: most of its samples inside
// the simulated time (a record in milliseconds or epoch seconds, or of another
// run, would be compared with the model's held first or last value: a
// "converged" fit with a zero gradient). And enough samples for the unknowns.
void CheckOverlap(const MeasuredRecord& record, const SimulationResult& run, double shift) {
  const double t0 = run.time.front(), t1 = run.time.back();
  size_t inside = 0;
  for (double t : record.time) inside += t + shift >= t0 && t + shift <= t1;
  if (2 * inside < record.time.size()) {
    char what[300];
    std::snprintf(what, sizeof what,
                  ": the record runs from %.6g to %.6g s, the simulated crossing from %.6g to %.6g s: %zu of %zu samples "
                  "fall inside (times in seconds from the run's start are expected; analysis.free_vibration "
                  "lengthens the run)",
                  record.time.front(), record.time.back(), t0, t1, inside, record.time.size());
    throw InputError(record.file + what);
  }
}

ceres::Solver::Options SolverOptions(const CalibrationSpec& spec, int nx) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Dense QR (2 m n^2) is the accurate choice for a handful of parameters;
  // with hundreds (a fine roughness profile) the normal equations (m n^2 / 2
  // for the symmetric product) halve the solve, and the PSD prior keeps them
  // well conditioned. Measured on Ma Tau Wai with 485 unknowns (49k
  // residuals): 2.1 s per iteration with QR.
  options.linear_solver_type = nx > kLargeProblem ? ceres::DENSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  options.max_num_iterations = spec.max_iterations;
  options.function_tolerance = 1e-10;
  options.parameter_tolerance = 1e-9;
  options.gradient_tolerance = 1e-14;
  options.num_threads = 1;  // the residual blocks read one forward run
  options.logging_type = ceres::SILENT;
  return options;
}

// The residual blocks (the record's, the priors'), the bounds.
void AddResiduals(Evaluator* ev, const CalibrationSpec& spec, int channels, std::vector<double>* x,
                  ceres::Problem* problem) {
  const int nx = ev->unknowns(), np = static_cast<int>(spec.parameters.size());
  for (int i = 0; i < ev->residuals(); ++i)  // the loss scale is given in SI; residuals are in noise units
    problem->AddResidualBlock(new ResidualCost(ev, i),
                              MakeLoss(spec.loss, spec.loss_scale * ev->weight(i % channels)), x->data());
  for (const PriorResidual& p : spec.priors)
    problem->AddResidualBlock(new PriorCost(nx, p, ev->scale(p.a), p.b >= 0 ? ev->scale(p.b) : 1.0), nullptr,
                              x->data());
  for (int j = 0; j < np; ++j) {
    problem->SetParameterLowerBound(x->data(), j, spec.parameters[j].lower / ev->scale(j));
    problem->SetParameterUpperBound(x->data(), j, spec.parameters[j].upper / ev->scale(j));
  }
  if (spec.fit_time_shift) {
    problem->SetParameterLowerBound(x->data(), np, spec.time_shift_lower / ev->scale(np));
    problem->SetParameterUpperBound(x->data(), np, spec.time_shift_upper / ev->scale(np));
  }
  if (ev->gain_index() >= 0)
    for (int c = 0; c < channels; ++c) {
      problem->SetParameterLowerBound(x->data(), ev->gain_index() + c, 0.5);
      problem->SetParameterUpperBound(x->data(), ev->gain_index() + c, 1.5);
    }
}

// The spec with the gains' priors (gain_c - 1) / channel_gain_std added.
CalibrationSpec WithGainPriors(const CalibrationSpec& spec, int channels) {
  CalibrationSpec s = spec;
  if (!spec.channel_gains) return s;
  const int first = static_cast<int>(spec.parameters.size()) + (spec.fit_time_shift ? 1 : 0);
  for (int c = 0; c < channels; ++c) s.priors.push_back({first + c, -1, spec.channel_gain_std, 1.0});
  return s;
}

// The gains' and offsets' estimates and std devs into the result.
void ChannelCorrections(const Evaluator& ev, const std::vector<double>& x, int channels, CalibrationResult* res) {
  const int first = ev.gain_index() >= 0 ? ev.gain_index() : ev.offset_index();
  for (int c = 0; c < channels; ++c) {
    if (ev.gain_index() >= 0) {
      res->channel_gain.push_back(x[ev.gain_index() + c] * ev.scale(ev.gain_index() + c));
      res->channel_gain_std_dev.push_back(res->extra_std_dev[ev.gain_index() - first + c]);
    }
    if (ev.offset_index() >= 0) {
      res->channel_offset.push_back(x[ev.offset_index() + c] * ev.scale(ev.offset_index() + c));
      res->channel_offset_std_dev.push_back(res->extra_std_dev[ev.offset_index() - first + c]);
    }
  }
}

}  // namespace

void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("brvean");
    FLAGS_minloglevel = google::FATAL;
    FLAGS_logtostderr = true;
  });
}

CalibrationResult Calibrate(const ConfigFactory& factory, const MeasuredRecord& record,
                            const CalibrationSpec& requested) {
  const auto start = std::chrono::steady_clock::now();
  ValidateSpec(requested, record);
  // With channel gains or offsets, the bridge and vehicle values are fitted
  // first with the channels as measured, then everything together from
  // there: started together from the design values, the cheap linear gains
  // take up what the stiffness or restraint should (a static response is
  // in proportion to gain / EI), and the fit settles in that valley.
  CalibrationSpec given = requested;
  int first_stage_runs = 0;
  if ((given.channel_gains || given.channel_offsets) && !given.parameters.empty()) {
    CalibrationSpec first = given;
    first.channel_gains = first.channel_offsets = false;
    first.discretization_check = false;
    const CalibrationResult r0 = Calibrate(factory, record, first);
    for (size_t j = 0; j < given.parameters.size(); ++j) given.parameters[j].initial = r0.estimate[j];
    if (given.fit_time_shift) given.time_shift_initial = r0.time_shift;
    first_stage_runs = r0.evaluations;
  }
  const CalibrationSpec spec = WithGainPriors(given, static_cast<int>(record.channels.size()));
  const int np = static_cast<int>(spec.parameters.size());
  std::vector<double> x;
  Evaluator ev(factory, record, spec, nullptr);
  const int nx = ev.unknowns();
  x.assign(nx, 0.0);
  ev.set_block(x.data());
  for (int j = 0; j < np; ++j) x[j] = spec.parameters[j].initial / ev.scale(j);
  if (spec.fit_time_shift) x[np] = spec.time_shift_initial / ev.scale(np);
  if (ev.gain_index() >= 0) std::fill_n(x.begin() + ev.gain_index(), record.channels.size(), 1.0);
  CalibrationResult res;
  for (const auto& p : requested.parameters) res.initial.push_back(p.initial);
  ev.ensure(x.data(), false);  // fails loudly (RunError) if the initial model cannot run; checks the channels
  CheckOverlap(record, ev.base_run(), spec.time_shift_initial);

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.evaluation_callback = &ev;
  ceres::Problem problem(problem_options);
  const int nc = static_cast<int>(record.channels.size());
  AddResiduals(&ev, spec, nc, &x, &problem);
  ceres::Solver::Options options = SolverOptions(spec, nx);
  Progress progress(spec.progress);
  if (spec.progress) options.callbacks.push_back(&progress);
  SmallStep small_step(&ev, x.data(), nx, nc);
  if (nx <= kLargeProblem) options.callbacks.push_back(&small_step);
  options.update_state_every_iteration = true;  // the callbacks read x
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  res.linear_solver_seconds = summary.linear_solver_time_in_seconds;
  res.cost_initial = summary.initial_cost;
  res.cost_final = summary.final_cost;
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.termination = summary.message;
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  if (small_step.stopped() && summary.termination_type == ceres::USER_SUCCESS) {
    char m[120];
    std::snprintf(m, sizeof m, "Steps below %.2g of every unknown's standard deviation.", kStepInSigma);
    res.termination = m;
    res.converged = true;
  }
  if (summary.termination_type == ceres::FAILURE) throw RunError("calibration failed: " + summary.message);

  // The estimate, and how well the records determine it.
  ev.ensure(x.data(), true);
  res.estimate = ev.parameters_of(x.data());
  res.time_shift = ev.shift_of(x.data());
  for (int j = 0; j < np; ++j) {
    const double tol = 1e-6 * (spec.parameters[j].upper - spec.parameters[j].lower);
    res.at_bound.push_back(res.estimate[j] <= spec.parameters[j].lower + tol ||
                           res.estimate[j] >= spec.parameters[j].upper - tol);
  }
  const int m_total = ev.residuals() + static_cast<int>(spec.priors.size());
  res.residual_sigma = std::sqrt(2 * res.cost_final / std::max(1, m_total - nx));
  res.correlation_factor = calibration::ResidualCorrelationFactor(ev.residual(), nc);
  res.std_dev.assign(np, INFINITY);
  res.std_dev_noise.assign(np, INFINITY);
  res.extra_std_dev.assign(nx - np - (spec.fit_time_shift ? 1 : 0), INFINITY);
  res.discretization_error.assign(np, 0.0);
  res.correlation = Matrix::Constant(nx, nx, NAN);
  const auto covariance_start = std::chrono::steady_clock::now();
  const auto normal_eigen = calibration::NoiseCovariance(ev, spec, problem, x.data(), &res);
  res.covariance_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - covariance_start).count();
  if (spec.discretization_check && res.covariance_ok)
    calibration::DiscretizationError(ev, x.data(), normal_eigen.get(), &res);
  calibration::CombineUncertainty(spec, &res);

  res.final_run = ev.base_run();
  res.fit_simulated = ev.fitted(res.final_run, res.time_shift);
  ChannelCorrections(ev, x, nc, &res);
  calibration::ChannelFits(record, &res);
  res.adequacy = AssessAdequacy(record.channels, record.values, res.fit_simulated, record.noise, "calibration");
  if (!res.adequacy.adequate) res.warnings.push_back(res.adequacy.warning);
  res.evaluations += ev.evaluations() + first_stage_runs;  // (+ the refinement run of the discretisation check)
  res.tangent_runs = ev.tangent_runs();
  res.jacobian_seconds = ev.jacobian_seconds();
  res.profile_jacobian = ev.profile_jacobian();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace brvean
