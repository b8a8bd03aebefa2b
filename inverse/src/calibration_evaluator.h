// The forward model behind the calibration's residuals, as Ceres'
// EvaluationCallback: before Ceres evaluates the residual blocks at a point,
// PrepareForEvaluation runs the forward model there once (and, when Ceres
// asks for the Jacobian, its columns: finite differences over the
// parameters on the worker threads, the road knots' columns from the
// tangent-linear model, the time shift's from the simulated signal's slope);
// the residual blocks only read from it. A point is evaluated once however
// often Ceres asks (the covariance asks again at the optimum).
// Internal to inverse/.
#pragma once

#include <ceres/evaluation_callback.h>

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "brvean/calibration.h"

namespace brvean::calibration {

// Above this many unknowns (parameters + time shift) the normal equations
// serve the step and the covariance (see Calibrate).
constexpr int kLargeProblem = 50;

class Evaluator : public ceres::EvaluationCallback {
 public:
  // `x`: the parameter block Ceres works on (scaled unknowns, parameters then
  // the time shift).
  Evaluator(const ConfigFactory& factory, const MeasuredRecord& record, const CalibrationSpec& spec, const double* x);

  // ceres::EvaluationCallback: the point is the one in `x`.
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;
  // Residuals (and the Jacobian if asked) at x; false if the forward model
  // failed there (RunError: Ceres shrinks the step). Cheap when x is the
  // point already evaluated.
  bool ensure(const double* x, bool jacobian);

  int unknowns() const { return nx_; }
  // The parameter block Ceres works on (when not given to the constructor).
  void set_block(const double* x) { block_ = x; }
  int residuals() const { return static_cast<int>(record_.values.size()); }
  double weight(int channel) const { return weight_[channel]; }
  double scale(int j) const { return scale_[j]; }
  int evaluations() const { return evaluations_; }
  int tangent_runs() const { return tangent_runs_; }
  double jacobian_seconds() const { return jacobian_seconds_; }
  // How the knot columns are formed (empty: no knot parameters).
  std::string profile_jacobian() const;

  // Where the channel gains and offsets sit among the unknowns (after the
  // parameters and the time shift), -1 when not fitted.
  int gain_index() const { return gain_at_; }
  int offset_index() const { return offset_at_; }
  // The model's channels at the current point as compared with the record:
  // gain_c * response_c + offset_c (record samples x channels, SI).
  Matrix fitted(const SimulationResult& run, double shift) const;

  std::vector<double> parameters_of(const double* x) const;
  double shift_of(const double* x) const;
  Config config_of(const double* x) const;

  const Vector& residual() const { return residual_; }
  // Row-major: Ceres takes it one residual (row) at a time.
  using JacobianMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const JacobianMatrix& jacobian() const { return jacobian_; }
  const SimulationResult& base_run() const { return base_; }
  // Weighted residuals of a run at a time shift (the refinement check).
  Vector residual_of(const SimulationResult& run, double shift) const;
  // The Jacobian with the prior rows (the robust loss's down-weighting not applied).
  Matrix full_jacobian() const;

 private:
  static constexpr double kShiftScale = 0.01;  // s
  bool use_tangent() const;
  void evaluate(const double* x);
  void compute_jacobian();
  std::vector<std::vector<int>> tangent_chunks() const;
  void tangent_columns(const Config& config, const std::vector<int>& param);

  const ConfigFactory& factory_;
  const MeasuredRecord& record_;
  const CalibrationSpec& spec_;
  const double* block_;  // Ceres' parameter block
  int np_ = 0, nx_ = 0, threads_ = 1, evaluations_ = 0, tangent_runs_ = 0;
  int gain_at_ = -1, offset_at_ = -1;
  std::vector<int> knot_;  // per parameter: its road knot index, or -1
  double jacobian_seconds_ = 0.0;
  std::vector<double> scale_, weight_, x_;
  SimulationResult base_;
  Matrix sampled_;  // the base run's channels at the record's times (before gains and offsets)
  std::shared_ptr<const PreparedBridge> prepared_;
  Vector residual_;
  JacobianMatrix jacobian_;
  bool have_ = false, have_jacobian_ = false, failed_ = false;
  std::mutex mutex_;
};

}  // namespace brvean::calibration
