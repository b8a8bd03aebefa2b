// The forward model behind the calibration's residuals. See calibration_evaluator.h.
#include "calibration_evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/thread_pool.h"

namespace brvean::calibration {

Evaluator::Evaluator(const ConfigFactory& factory, const MeasuredRecord& record, const CalibrationSpec& spec,
                     const double* x)
    : factory_(factory), record_(record), spec_(spec), block_(x) {
  np_ = static_cast<int>(spec.parameters.size());
  nx_ = np_ + (spec.fit_time_shift ? 1 : 0);
  for (const auto& p : spec.parameters) scale_.push_back(p.initial != 0.0 ? std::abs(p.initial) : p.upper - p.lower);
  if (spec.fit_time_shift) scale_.push_back(kShiftScale);
  for (double sigma : ChannelNoise(record)) weight_.push_back(1.0 / sigma);
  // Gains in units of 1 (initial 1), offsets in units of the channel's noise.
  const int nc = static_cast<int>(record.channels.size());
  if (spec.channel_gains) {
    gain_at_ = nx_;
    nx_ += nc;
    scale_.insert(scale_.end(), nc, 1.0);
  }
  if (spec.channel_offsets) {
    offset_at_ = nx_;
    nx_ += nc;
    for (double w : weight_) scale_.push_back(1.0 / w);
  }
  threads_ = spec.threads > 0 ? spec.threads : HardwareThreads();
  for (const auto& p : spec.parameters) knot_.push_back(p.road_knot);
}

std::string Evaluator::profile_jacobian() const {
  if (std::all_of(knot_.begin(), knot_.end(), [](int k) { return k < 0; })) return "";
  return use_tangent() ? "tangent-linear" : "finite differences";
}

std::vector<double> Evaluator::parameters_of(const double* x) const {
  std::vector<double> p(np_);
  for (int j = 0; j < np_; ++j) p[j] = x[j] * scale_[j];
  return p;
}

double Evaluator::shift_of(const double* x) const {
  return spec_.fit_time_shift ? x[np_] * kShiftScale : spec_.time_shift_initial;
}

Config Evaluator::config_of(const double* x) const {
  Config c = factory_(parameters_of(x));
  // Finite differences need the coupling converged far below their step.
  c.analysis.coupling_tolerance = std::min(c.analysis.coupling_tolerance, 1e-10);
  c.analysis.coupling_max_iterations = std::max(c.analysis.coupling_max_iterations, 200);
  return c;
}

void Evaluator::PrepareForEvaluation(bool evaluate_jacobians, bool /*new_evaluation_point*/) {
  try {
    ensure(block_, evaluate_jacobians);
  } catch (const RunError&) {
    // Recorded (failed_): the residual blocks report it to Ceres.
  }
}

bool Evaluator::ensure(const double* x, bool jacobian) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool same = (have_ || failed_) && std::equal(x, x + nx_, x_.begin());
  if (same && failed_) throw RunError("the forward model failed at this point");
  if (!same) evaluate(x);
  if (jacobian && !have_jacobian_) compute_jacobian();
  return true;
}

void Evaluator::evaluate(const double* x) {
  x_.assign(x, x + nx_);
  have_ = have_jacobian_ = false;
  failed_ = true;  // until the run below succeeds
  const Config c = config_of(x);
  // The bridge preparation (modes, factorisation) is kept while only values
  // outside it change (vehicles, road: a roughness profile fit).
  if (!prepared_ || prepared_->key != PreparationKey(c)) prepared_ = PrepareBridge(c);
  base_ = Simulate(c, prepared_.get());
  ++evaluations_;
  if (gain_at_ >= 0) sampled_ = SampleChannels(base_, record_, shift_of(x));
  residual_ = residual_of(base_, shift_of(x));
  failed_ = false;
  have_ = true;
}

Matrix Evaluator::fitted(const SimulationResult& run, double shift) const {
  Matrix sim = SampleChannels(run, record_, shift);
  for (Eigen::Index c = 0; c < sim.cols(); ++c) {
    if (gain_at_ >= 0) sim.col(c) *= x_[gain_at_ + c] * scale_[gain_at_ + c];
    if (offset_at_ >= 0) sim.col(c).array() += x_[offset_at_ + c] * scale_[offset_at_ + c];
  }
  return sim;
}

Vector Evaluator::residual_of(const SimulationResult& run, double shift) const {
  const Matrix sim = fitted(run, shift);
  const int ns = static_cast<int>(record_.values.rows()), nc = static_cast<int>(record_.values.cols());
  Vector r(ns * nc);
  for (int k = 0; k < ns; ++k)
    for (int c = 0; c < nc; ++c) r(k * nc + c) = weight_[c] * (sim(k, c) - record_.values(k, c));
  return r;
}

Matrix Evaluator::full_jacobian() const {
  const int m = residuals();
  Matrix jac(m + static_cast<int>(spec_.priors.size()), nx_);
  jac.topRows(m) = jacobian_;
  for (size_t i = 0; i < spec_.priors.size(); ++i) {
    const PriorResidual& p = spec_.priors[i];
    jac.row(m + i).setZero();
    jac(m + i, p.a) = scale_[p.a] / p.sigma;
    if (p.b >= 0) jac(m + i, p.b) = -scale_[p.b] / p.sigma;
  }
  return jac;
}

bool Evaluator::use_tangent() const {
  return spec_.profile_tangent && std::any_of(knot_.begin(), knot_.end(), [](int k) { return k >= 0; }) &&
         RoadSensitivitySupported(config_of(x_.data()));
}

// The columns of knot parameters `param` from one tangent-linear run:
// d r / d x_j = w_c s_j d y_c / d z_knot, sampled like SampleChannels.
void Evaluator::tangent_columns(const Config& config, const std::vector<int>& param) {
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
            weight_[c] * scale_[param[q]] *
            ((1 - f) * sens(static_cast<int>(q), i) + f * sens(static_cast<int>(q), i + 1));
    }
  }
}

// Knot columns by the tangent-linear model, in contiguous chunks of knots
// (one run each, on the worker threads beside the finite differences): a
// knot's work is the rest of the run after the wheels reach it, so the
// chunks are cut at equal sums of (knots after it + a quarter of all, for the
// run-out and free vibration).
std::vector<std::vector<int>> Evaluator::tangent_chunks() const {
  std::vector<std::vector<int>> chunks;
  if (!use_tangent()) return chunks;
  std::vector<int> knots;
  for (int j = 0; j < np_; ++j)
    if (knot_[j] >= 0) knots.push_back(j);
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
  return chunks;
}

void Evaluator::compute_jacobian() {
  const int m = residuals();
  jacobian_.resize(m, nx_);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::vector<int>> chunks = tangent_chunks();
  std::vector<bool> done(np_, false);
  for (const auto& chunk : chunks)
    for (int j : chunk) done[j] = true;
  const Config tangent_config = chunks.empty() ? Config{} : config_of(x_.data());
  // The other parameters by forward differences, each run on the bridge
  // preparation it shares with the base point where it can.
  std::vector<Config> configs;
  std::vector<const PreparedBridge*> prepared;
  std::vector<double> steps;
  std::vector<int> column;
  for (int j = 0; j < np_; ++j) {
    if (done[j]) continue;
    column.push_back(j);
    std::vector<double> xp = x_;
    double h = spec_.relative_step * std::max(1.0, std::abs(x_[j]));
    const double hi = spec_.parameters[j].upper / scale_[j];
    if (xp[j] + h > hi) h = -h;  // stay inside the bounds
    xp[j] += h;
    steps.push_back(h);
    configs.push_back(config_of(xp.data()));
    prepared.push_back(PreparationKey(configs.back()) == prepared_->key ? prepared_.get() : nullptr);
  }
  const double shift = shift_of(x_.data());
  // Each column is formed on the thread that ran it (distinct columns: no race).
  ParallelFor(chunks.size() + configs.size(), threads_, [&](size_t i) {
    if (i < chunks.size()) {
      tangent_columns(tangent_config, chunks[i]);
      return;
    }
    const size_t j = i - chunks.size();
    // A bridge value's step: on the base preparation perturbed to first order.
    std::shared_ptr<const PreparedBridge> perturbed;
    if (!prepared[j] && spec_.bridge_perturbation) perturbed = PerturbPreparation(prepared_, configs[j]);
    const SimulationResult run = Simulate(configs[j], prepared[j] ? prepared[j] : perturbed.get());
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
  // Gains and offsets enter linearly: d r / d x_gain_c = w_c response_c
  // (scale 1), d r / d x_offset_c = w_c sigma_c = 1, on channel c's rows.
  const int nc = static_cast<int>(record_.values.cols());
  for (int g : {gain_at_, offset_at_}) {
    if (g < 0) continue;
    jacobian_.middleCols(g, nc).setZero();
    for (Eigen::Index k = 0; k < record_.values.rows(); ++k)
      for (int c = 0; c < nc; ++c)
        jacobian_(static_cast<int>(k) * nc + c, g + c) =
            g == gain_at_ ? weight_[c] * sampled_(k, c) * scale_[g + c] : weight_[c] * scale_[g + c];
  }
  have_jacobian_ = true;
  jacobian_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace brvean::calibration
