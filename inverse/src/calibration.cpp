// Calibration by Ceres. See calibration.h.
#include "brvean/calibration.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "brvean/errors.h"

namespace brvean {
namespace {

int ChannelColumn(const SimulationResult& run, const std::string& channel) {
  for (size_t c = 0; c < run.output_columns.size(); ++c)
    if (OutputColumnMatches(run.output_columns[c], channel)) return static_cast<int>(c);
  return -1;
}

// Runs `configs` through the forward model on `threads` threads and hands
// each result to `use(i, run)` on the thread that made it (so a Jacobian of
// hundreds of columns never holds hundreds of runs); a config whose
// `prepared` entry is set reuses that bridge preparation.
// How a record's samples are read off a run (model time = record time +
// shift, linear interpolation between steps step[k] and step[k] + 1 with
// weight frac[k] on the second), and the run's output column of each channel.
struct RecordSampling {
  std::vector<int> columns, step;
  std::vector<double> frac;
};
RecordSampling SamplingOf(const SimulationResult& run, const MeasuredRecord& record, double shift) {
  RecordSampling r;
  for (const auto& ch : record.channels) {
    const int c = ChannelColumn(run, ch);
    if (c < 0) throw InputError(record.file + ": channel '" + ch + "' is not an output of the config");
    r.columns.push_back(c);
  }
  const int n = static_cast<int>(run.time.size());
  const double t0 = run.time.front(), dt = n > 1 ? run.time[1] - run.time[0] : 1.0;
  for (Eigen::Index k = 0; k < record.values.rows(); ++k) {
    const double u = std::clamp((record.time[k] + shift - t0) / dt, 0.0, n - 1.0);
    r.step.push_back(std::min(static_cast<int>(u), n - 2));
    r.frac.push_back(u - r.step.back());
  }
  return r;
}

// Runs job(0) ... job(n - 1) on `threads` threads (the first error is rethrown).
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& job) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int t_count = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < t_count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

void ForEachRun(const std::vector<Config>& configs, int threads, const std::vector<const PreparedBridge*>& prepared,
                const std::function<void(size_t, const SimulationResult&)>& use) {
  ParallelFor(configs.size(), threads,
              [&](size_t i) { use(i, Simulate(configs[i], i < prepared.size() ? prepared[i] : nullptr)); });
}

std::vector<SimulationResult> RunAll(const std::vector<Config>& configs, int threads,
                                     const std::vector<const PreparedBridge*>& prepared = {}) {
  std::vector<SimulationResult> out(configs.size());
  ForEachRun(configs, threads, prepared, [&](size_t i, const SimulationResult& run) { out[i] = run; });
  return out;
}

// Residuals r(x) and their Jacobian, x the scaled unknowns (parameters, then
// the time shift). Cached per x: Ceres evaluates every residual block at the
// same point.
// Above this many unknowns (parameters + time shift) the normal equations
// serve the step and the covariance (see Calibrate).
constexpr int kLargeProblem = 50;

class Evaluator {
 public:
  Evaluator(const ConfigFactory& factory, const MeasuredRecord& record, const CalibrationSpec& spec)
      : factory_(factory), record_(record), spec_(spec) {
    np_ = static_cast<int>(spec.parameters.size());
    nx_ = np_ + (spec.fit_time_shift ? 1 : 0);
    for (const auto& p : spec.parameters)
      scale_.push_back(p.initial != 0.0 ? std::abs(p.initial) : p.upper - p.lower);
    if (spec.fit_time_shift) scale_.push_back(kShiftScale);
    const int nc = static_cast<int>(record.channels.size());
    weight_.resize(nc);
    for (int c = 0; c < nc; ++c) {
      double sigma = 0;
      if (!record.noise.empty()) {
        sigma = record.noise[c];
      } else {
        sigma = 0.01 * std::sqrt(record.values.col(c).squaredNorm() / record.values.rows());
      }
      if (!(sigma > 0)) throw InputError(record.file + ": channel '" + record.channels[c] + "' is all zeros");
      weight_[c] = 1.0 / sigma;
    }
    threads_ = spec.threads > 0 ? spec.threads : std::max(1u, std::thread::hardware_concurrency());
    for (const auto& p : spec.parameters) knot_.push_back(p.road_knot);
  }
  int tangent_runs() const { return tangent_runs_; }
  double jacobian_seconds() const { return jacobian_seconds_; }
  // How the knot columns are formed (empty: no knot parameters).
  std::string profile_jacobian() const {
    if (std::all_of(knot_.begin(), knot_.end(), [](int k) { return k < 0; })) return "";
    return use_tangent() ? "tangent-linear" : "finite differences";
  }

  int unknowns() const { return nx_; }
  double weight(int channel) const { return weight_[channel]; }
  int residuals() const { return static_cast<int>(record_.values.size()); }
  double scale(int j) const { return scale_[j]; }
  int evaluations() const { return evaluations_; }

  std::vector<double> parameters_of(const double* x) const {
    std::vector<double> p(np_);
    for (int j = 0; j < np_; ++j) p[j] = x[j] * scale_[j];
    return p;
  }
  double shift_of(const double* x) const { return spec_.fit_time_shift ? x[np_] * kShiftScale : spec_.time_shift_initial; }

  Config config_of(const double* x) const {
    Config c = factory_(parameters_of(x));
    // Finite differences need the coupling converged far below their step.
    c.analysis.coupling_tolerance = std::min(c.analysis.coupling_tolerance, 1e-10);
    c.analysis.coupling_max_iterations = std::max(c.analysis.coupling_max_iterations, 200);
    return c;
  }

  // Ensures residuals (and the Jacobian if asked) at x.
  void ensure(const double* x, bool jacobian) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool same = have_ && std::equal(x, x + nx_, x_.begin());
    if (!same) {
      // The bridge preparation (modes, factorisation) is kept while only
      // vehicle and road values change (a roughness profile fit).
      x_.assign(x, x + nx_);
      const Config c = config_of(x);
      if (!prepared_ || prepared_->key != PreparationKey(c)) prepared_ = PrepareBridge(c);
      base_ = Simulate(c, prepared_.get());
      ++evaluations_;
      residual_ = residual_of(base_, shift_of(x));
      have_ = true;
      have_jacobian_ = false;
    }
    if (jacobian && !have_jacobian_) compute_jacobian();
  }
  const Vector& residual() const { return residual_; }
  // Row-major: Ceres takes it one residual (row) at a time.
  using JacobianMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const JacobianMatrix& jacobian() const { return jacobian_; }
  const SimulationResult& base_run() const { return base_; }

  Vector residual_of(const SimulationResult& run, double shift) const {
    const Matrix sim = SampleChannels(run, record_, shift);
    const int ns = static_cast<int>(record_.values.rows()), nc = static_cast<int>(record_.values.cols());
    Vector r(ns * nc);
    for (int k = 0; k < ns; ++k)
      for (int c = 0; c < nc; ++c) r(k * nc + c) = weight_[c] * (sim(k, c) - record_.values(k, c));
    return r;
  }

 private:
  static constexpr double kShiftScale = 0.01;  // s

  bool use_tangent() const {
    return spec_.profile_tangent && std::any_of(knot_.begin(), knot_.end(), [](int k) { return k >= 0; }) &&
           RoadSensitivitySupported(config_of(x_.data()));
  }

  // The columns of knot parameters `param` from one tangent-linear run:
  // d r / d x_j = w_c s_j d y_c / d z_knot, sampled like SampleChannels.
  void tangent_columns(const Config& config, const std::vector<int>& param) {
    RoadSensitivity s;
    for (int j : param) s.knots.push_back(knot_[j]);
    const SimulationResult run = Simulate(config, prepared_.get(), &s);
    const RecordSampling at = SamplingOf(run, record_, shift_of(x_.data()));
    const int nc = static_cast<int>(at.columns.size());
    for (Eigen::Index k = 0; k < record_.values.rows(); ++k) {
      const int i = at.step[k];
      const double f = at.frac[k];
      for (int c = 0; c < nc; ++c) {
        const Matrix& sens = run.output_sensitivity[at.columns[c]];
        for (size_t q = 0; q < param.size(); ++q)
          jacobian_(static_cast<int>(k) * nc + c, param[q]) =
              weight_[c] * scale_[param[q]] * ((1 - f) * sens(static_cast<int>(q), i) + f * sens(static_cast<int>(q), i + 1));
      }
    }
  }

  void compute_jacobian() {
    const int m = residuals();
    jacobian_.resize(m, nx_);
    std::vector<bool> done(np_, false);
    const auto start = std::chrono::steady_clock::now();
    // Knot columns by the tangent-linear model, in contiguous chunks of knots
    // (one run each, on the worker threads beside the finite differences):
    // a knot's work is the rest of the run after the wheels reach it, so the
    // chunks are cut at equal sums of (knots after it + a quarter of all, for
    // the run-out and free vibration).
    std::vector<std::vector<int>> chunks;
    Config tangent_config;
    if (use_tangent()) {
      tangent_config = config_of(x_.data());
      std::vector<int> knots;
      for (int j = 0; j < np_; ++j)
        if (knot_[j] >= 0) knots.push_back(j), done[j] = true;
      const int nk = static_cast<int>(knots.size());
      const int parts = std::max(1, std::min(threads_, nk / 16));
      const double total = 0.5 * nk * (nk + 1) + 0.25 * nk * nk;
      double sum = 0;
      chunks.emplace_back();
      for (int q = 0; q < nk; ++q) {
        if (sum >= total * static_cast<double>(chunks.size()) / parts && !chunks.back().empty() &&
            static_cast<int>(chunks.size()) < parts)
          chunks.emplace_back();
        chunks.back().push_back(knots[q]);
        sum += (nk - q) + 0.25 * nk;
      }
    }
    std::vector<Config> configs;
    std::vector<const PreparedBridge*> prepared;
    std::vector<double> steps;
    std::vector<int> column;
    for (int j = 0; j < np_; ++j) {
      if (done[j]) continue;
      column.push_back(j);
      // Values outside `bridge` leave the bridge as it is: reuse its modes and factors.
      prepared.push_back(nullptr);
      std::vector<double> xp = x_;
      double h = spec_.relative_step * std::max(1.0, std::abs(x_[j]));
      const double hi = spec_.parameters[j].upper / scale_[j];
      if (xp[j] + h > hi) h = -h;  // stay inside the bounds
      xp[j] += h;
      steps.push_back(h);
      configs.push_back(config_of(xp.data()));
      if (PreparationKey(configs.back()) == prepared_->key) prepared.back() = prepared_.get();
    }
    const double shift = shift_of(x_.data());
    // Each column is formed on the thread that ran it (distinct columns: no race).
    ParallelFor(chunks.size() + configs.size(), threads_, [&](size_t i) {
      if (i < chunks.size()) {
        tangent_columns(tangent_config, chunks[i]);
        return;
      }
      const size_t j = i - chunks.size();
      const SimulationResult run = Simulate(configs[j], prepared[j]);
      jacobian_.col(column[j]) = (residual_of(run, shift) - residual_) / steps[j];
    });
    evaluations_ += static_cast<int>(configs.size() + chunks.size());
    tangent_runs_ += static_cast<int>(chunks.size());
    if (spec_.fit_time_shift) {
      // d r / d shift from the simulated signal's slope (linear interpolation).
      const double dt = base_.time.size() > 1 ? base_.time[1] - base_.time[0] : 1.0;
      const Vector plus = residual_of(base_, shift + 0.5 * dt), minus = residual_of(base_, shift - 0.5 * dt);
      jacobian_.col(np_) = (plus - minus) / dt * kShiftScale;
    }
    have_jacobian_ = true;
    jacobian_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  const ConfigFactory& factory_;
  const MeasuredRecord& record_;
  const CalibrationSpec& spec_;
  int np_ = 0, nx_ = 0, threads_ = 1, evaluations_ = 0, tangent_runs_ = 0;
  std::vector<int> knot_;  // per parameter: its road knot index, or -1
  double jacobian_seconds_ = 0.0;
  std::vector<double> scale_, weight_, x_;
  SimulationResult base_;
  std::shared_ptr<const PreparedBridge> prepared_;
  Vector residual_;
  JacobianMatrix jacobian_;
  bool have_ = false, have_jacobian_ = false;
  std::mutex mutex_;
};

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
    if (jacobians && jacobians[0])
      std::copy_n(e_->jacobian().row(index_).data(), e_->unknowns(), jacobians[0]);
    return true;
  }

 private:
  Evaluator* e_;
  int index_;
};

// (x_a s_a - x_b s_b) / sigma on the scaled unknowns.
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(int nx, const PriorResidual& p, double scale_a, double scale_b)
      : nx_(nx), p_(p), sa_(scale_a), sb_(scale_b) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(nx);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double* x = params[0];
    residuals[0] = (x[p_.a] * sa_ - (p_.b >= 0 ? x[p_.b] * sb_ : 0.0)) / p_.sigma;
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
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    std::fprintf(stderr, "calibrate: iteration %3d  cost %.6e  change %+.3e  |step| %.3e  %s\n",
                 s.iteration, s.cost, -s.cost_change, s.step_norm, s.step_is_successful ? "" : "(rejected)");
    return ceres::SOLVER_CONTINUE;
  }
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

}  // namespace

Matrix SampleChannels(const SimulationResult& run, const MeasuredRecord& record, double shift) {
  const RecordSampling at = SamplingOf(run, record, shift);
  Matrix out(record.values.rows(), static_cast<int>(at.columns.size()));
  for (Eigen::Index k = 0; k < record.values.rows(); ++k) {
    const int i = at.step[k];
    const double s = at.frac[k];
    for (size_t c = 0; c < at.columns.size(); ++c)
      out(k, c) = (1 - s) * run.outputs(i, at.columns[c]) + s * run.outputs(i + 1, at.columns[c]);
  }
  return out;
}

CalibrationResult Calibrate(const ConfigFactory& factory, const MeasuredRecord& record,
                            const CalibrationSpec& spec) {
  const auto start = std::chrono::steady_clock::now();
  // Ceres logs through glog; brvean reports rank deficiency itself.
  static std::once_flag quiet_logging;
  std::call_once(quiet_logging, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("brvean");
    FLAGS_minloglevel = google::FATAL;
    FLAGS_logtostderr = true;
  });
  if (spec.parameters.empty() && !spec.fit_time_shift)
    throw InputError("calibration.parameters: nothing to fit");
  Evaluator ev(factory, record, spec);
  const int nx = ev.unknowns(), np = static_cast<int>(spec.parameters.size());
  std::vector<double> x(nx);
  for (int j = 0; j < np; ++j) x[j] = spec.parameters[j].initial / ev.scale(j);
  if (spec.fit_time_shift) x[np] = spec.time_shift_initial / ev.scale(np);

  CalibrationResult res;
  for (const auto& p : spec.parameters) res.initial.push_back(p.initial);
  ev.ensure(x.data(), false);  // fails loudly (RunError) if the initial model cannot run
  // Channels must exist in the model; checked by the first evaluation above.

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const int m = ev.residuals();
  const int nc = static_cast<int>(record.channels.size());
  for (int i = 0; i < m; ++i)  // the loss scale is given in SI; residuals are in noise units
    problem.AddResidualBlock(new ResidualCost(&ev, i), MakeLoss(spec.loss, spec.loss_scale * ev.weight(i % nc)),
                             x.data());
  for (const PriorResidual& p : spec.priors)
    problem.AddResidualBlock(new PriorCost(nx, p, ev.scale(p.a), p.b >= 0 ? ev.scale(p.b) : 1.0), nullptr, x.data());
  for (int j = 0; j < np; ++j) {
    problem.SetParameterLowerBound(x.data(), j, spec.parameters[j].lower / ev.scale(j));
    problem.SetParameterUpperBound(x.data(), j, spec.parameters[j].upper / ev.scale(j));
  }
  if (spec.fit_time_shift) {
    problem.SetParameterLowerBound(x.data(), np, spec.time_shift_lower / ev.scale(np));
    problem.SetParameterUpperBound(x.data(), np, spec.time_shift_upper / ev.scale(np));
  }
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
  options.num_threads = 1;  // residual blocks share one cached forward run
  options.logging_type = ceres::SILENT;
  Progress progress;
  if (!spec.quiet) {
    options.callbacks.push_back(&progress);
    options.update_state_every_iteration = true;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  res.linear_solver_seconds = summary.linear_solver_time_in_seconds;
  res.cost_initial = summary.initial_cost;
  res.cost_final = summary.final_cost;
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.termination = summary.message;
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  if (summary.termination_type == ceres::FAILURE)
    throw RunError("calibration failed: " + summary.message);

  // Final state.
  ev.ensure(x.data(), true);
  res.estimate = ev.parameters_of(x.data());
  res.time_shift = ev.shift_of(x.data());
  for (int j = 0; j < np; ++j) {
    const double tol = 1e-6 * (spec.parameters[j].upper - spec.parameters[j].lower);
    res.at_bound.push_back(res.estimate[j] <= spec.parameters[j].lower + tol ||
                           res.estimate[j] >= spec.parameters[j].upper - tol);
  }
  const int m_total = m + static_cast<int>(spec.priors.size());
  res.residual_sigma = std::sqrt(2 * res.cost_final / std::max(1, m_total - nx));

  // Integrated autocorrelation of the residuals per channel (Geyer's initial
  // positive sequence), averaged over channels: the covariance inflation.
  {
    const Vector& r = ev.residual();
    const int ns = m / nc;
    double tau_sum = 0;
    for (int c = 0; c < nc; ++c) {
      double var = 0;
      for (int k = 0; k < ns; ++k) var += r(k * nc + c) * r(k * nc + c);
      if (var <= 0) {
        tau_sum += 1;
        continue;
      }
      double tau = 1;
      for (int lag = 1; lag + 1 < ns; lag += 2) {
        double a = 0, b = 0;
        for (int k = 0; k + lag + 1 < ns; ++k) {
          a += r(k * nc + c) * r((k + lag) * nc + c);
          b += r(k * nc + c) * r((k + lag + 1) * nc + c);
        }
        if (a + b <= 0) break;
        tau += 2 * (a + b) / var;
      }
      tau_sum += tau;
    }
    res.correlation_factor = std::max(1.0, tau_sum / nc);
  }

  // Covariance (scaled space) by ceres::Covariance, times the residual variance.
  res.std_dev.assign(np, INFINITY);
  res.std_dev_noise.assign(np, INFINITY);
  res.discretization_error.assign(np, 0.0);
  res.correlation = Matrix::Constant(nx, nx, NAN);
  // The weighted Jacobian with the prior rows (the robust loss's
  // down-weighting not applied).
  auto full_jacobian = [&] {
    Matrix jac(m + static_cast<int>(spec.priors.size()), nx);
    jac.topRows(m) = ev.jacobian();
    for (size_t i = 0; i < spec.priors.size(); ++i) {
      const PriorResidual& p = spec.priors[i];
      jac.row(m + i).setZero();
      jac(m + i, p.a) = ev.scale(p.a) / p.sigma;
      if (p.b >= 0) jac(m + i, p.b) = -ev.scale(p.b) / p.sigma;
    }
    return jac;
  };
  // Pseudo-inverse of J^T J on the directions the records determine
  // (eigenvalues above 1e-12 of the largest, i.e. singular values of J above
  // 1e-6): a parameter with a share of the null space gets an infinite std
  // dev, the others a finite one. `lam` ascending, `v` the eigenvectors.
  auto pseudo_inverse_covariance = [&](const Vector& lam, const Matrix& v) {
    const double s2 = res.residual_sigma * res.residual_sigma * res.correlation_factor;
    const double cutoff = 1e-12 * lam(nx - 1);
    Matrix pinv = Matrix::Zero(nx, nx);
    for (int i = 0; i < nx; ++i)
      if (lam(i) > cutoff) pinv.noalias() += v.col(i) * v.col(i).transpose() / lam(i);
    for (int p = 0; p < nx; ++p) {
      double null_share = 0;
      for (int i = 0; i < nx; ++i)
        if (lam(i) <= cutoff) null_share += v(p, i) * v(p, i);
      const double sd = null_share > 1e-6 ? INFINITY : std::sqrt(pinv(p, p) * s2) * ev.scale(p);
      if (p < np) res.std_dev_noise[p] = sd;
      else res.time_shift_std_dev = sd;
    }
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < nx; ++j)
        res.correlation(i, j) = pinv(i, j) / std::sqrt(pinv(i, i) * pinv(j, j));
    return lam(0) > cutoff;
  };
  const auto covariance_start = std::chrono::steady_clock::now();
  std::unique_ptr<Eigen::SelfAdjointEigenSolver<Matrix>> normal_eigen;  // large problems
  if (nx > kLargeProblem) {
    // Many unknowns (a roughness profile): ceres::Covariance's dense SVD of
    // the m x n Jacobian took 13 s for 485 unknowns on Ma Tau Wai; the
    // eigen decomposition of J^T J (formed once) gives the same
    // pseudo-inverse in about a second, and serves the discretisation check.
    const Matrix jac = full_jacobian();
    Matrix normal = Matrix::Zero(nx, nx);
    normal.selfadjointView<Eigen::Lower>().rankUpdate(jac.transpose());
    normal = normal.selfadjointView<Eigen::Lower>();
    normal_eigen = std::make_unique<Eigen::SelfAdjointEigenSolver<Matrix>>(normal);
    res.covariance_ok = pseudo_inverse_covariance(normal_eigen->eigenvalues().cwiseMax(0.0),
                                                  normal_eigen->eigenvectors());
  } else {
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.null_space_rank = 0;
    copt.min_reciprocal_condition_number = 1e-12;
    ceres::Covariance covariance(copt);
    std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
    Matrix cov(nx, nx);
    res.covariance_ok = covariance.Compute(blocks, &problem) &&
                        covariance.GetCovarianceBlock(x.data(), x.data(), cov.data());
    if (res.covariance_ok) {
      cov = 0.5 * (cov + cov.transpose()).eval();
      const double s2 = res.residual_sigma * res.residual_sigma * res.correlation_factor;
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < nx; ++j) res.correlation(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
      for (int j = 0; j < np; ++j) res.std_dev_noise[j] = std::sqrt(cov(j, j) * s2) * ev.scale(j);
      if (spec.fit_time_shift) res.time_shift_std_dev = std::sqrt(cov(np, np) * s2) * ev.scale(np);
    } else {
      // Rank deficient: the pseudo-inverse, from the SVD of J itself.
      const Eigen::JacobiSVD<Matrix> svd(full_jacobian(), Eigen::ComputeThinV);
      pseudo_inverse_covariance(svd.singularValues().reverse().cwiseAbs2(), svd.matrixV().rowwise().reverse());
    }
  }
  res.covariance_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - covariance_start).count();

  // Discretisation error by one refinement at the estimate (see header).
  if (spec.discretization_check && res.covariance_ok) {
    Config fine = ev.config_of(x.data());
    constexpr double kRatio = 1.5;
    fine.bridge.mesh_longitudinal = static_cast<int>(std::ceil(kRatio * fine.bridge.mesh_longitudinal));
    fine.bridge.mesh_transverse = static_cast<int>(std::ceil(kRatio * fine.bridge.mesh_transverse));
    fine.analysis.time_step /= 2;
    const SimulationResult run = RunAll({fine}, 1)[0];
    ++res.evaluations;
    const Vector dr = ev.residual_of(run, res.time_shift) - ev.residual();
    Vector delta;
    if (normal_eigen) {
      // Large problems: the Gauss-Newton step with the priors in place,
      // -(J^T J)^+ J^T dr on the determined directions.
      const Vector& lam = normal_eigen->eigenvalues();
      const Matrix& v = normal_eigen->eigenvectors();
      const Vector g = v.transpose() * (ev.jacobian().transpose() * dr);
      Vector c = Vector::Zero(nx);
      for (int i = 0; i < nx; ++i)
        if (lam(i) > 1e-12 * lam(nx - 1)) c(i) = g(i) / lam(i);
      delta = -(v * c);
    } else {
      const Eigen::JacobiSVD<Matrix> svd(Matrix(ev.jacobian()), Eigen::ComputeThinU | Eigen::ComputeThinV);
      delta = -svd.solve(dr);
    }
    const double richardson = kRatio * kRatio / (kRatio * kRatio - 1);
    for (int p = 0; p < np; ++p) res.discretization_error[p] = richardson * std::abs(delta(p)) * ev.scale(p);
  }
  for (int j = 0; j < np; ++j)
    res.std_dev[j] = std::hypot(res.std_dev_noise[j], res.discretization_error[j]);
  for (int j = 0; j < np; ++j) {
    const CalibrationParameter& p = spec.parameters[j];
    const bool poor = p.relative_check ? !(res.std_dev[j] < 0.25 * std::abs(res.estimate[j]))
                                       : !(res.std_dev[j] < 0.7 * p.prior_sigma);
    if (poor) res.poorly_determined.push_back(p.path);
  }

  // Fit quality per channel.
  res.final_run = ev.base_run();
  res.fit_simulated = SampleChannels(res.final_run, record, res.time_shift);
  for (size_t c = 0; c < record.channels.size(); ++c) {
    ChannelFit f;
    f.name = record.channels[c];
    const Vector d = res.fit_simulated.col(c) - record.values.col(c);
    f.rms_error = std::sqrt(d.squaredNorm() / d.size());
    const double meas_rms = std::sqrt(record.values.col(c).squaredNorm() / d.size());
    f.rms_error_percent = meas_rms > 0 ? 100 * f.rms_error / meas_rms : 0.0;
    const double mp = record.values.col(c).maxCoeff(), sp = res.fit_simulated.col(c).maxCoeff();
    f.peak_error_percent = mp != 0 ? 100 * (sp - mp) / std::abs(mp) : 0.0;
    res.channels.push_back(f);
  }
  res.evaluations = ev.evaluations();
  res.tangent_runs = ev.tangent_runs();
  res.jacobian_seconds = ev.jacobian_seconds();
  res.profile_jacobian = ev.profile_jacobian();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace brvean
