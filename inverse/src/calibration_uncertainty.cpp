// The calibration's uncertainty and fit quality. See calibration_uncertainty.h.
#include "calibration_uncertainty.h"

#include <ceres/covariance.h>

#include <Eigen/Dense>
#include <cmath>

namespace brvean::calibration {

double ResidualCorrelationFactor(const Vector& r, int nc) {
  const int ns = static_cast<int>(r.size()) / nc;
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
  return std::max(1.0, tau_sum / nc);
}

namespace {

// Pseudo-inverse of J^T J on the directions the records determine
// (eigenvalues above 1e-12 of the largest, i.e. singular values of J above
// 1e-6): a parameter with a share of the null space gets an infinite std dev,
// the others a finite one. `lam` ascending, `v` the eigenvectors.
bool PseudoInverseCovariance(const Evaluator& ev, const Vector& lam, const Matrix& v, int np, CalibrationResult* res) {
  const int nx = static_cast<int>(lam.size());
  const double s2 = res->residual_sigma * res->residual_sigma * res->correlation_factor;
  const double cutoff = 1e-12 * lam(nx - 1);
  Matrix pinv = Matrix::Zero(nx, nx);
  for (int i = 0; i < nx; ++i)
    if (lam(i) > cutoff) pinv.noalias() += v.col(i) * v.col(i).transpose() / lam(i);
  for (int p = 0; p < nx; ++p) {
    double null_share = 0;
    for (int i = 0; i < nx; ++i)
      if (lam(i) <= cutoff) null_share += v(p, i) * v(p, i);
    const double sd = null_share > 1e-6 ? INFINITY : std::sqrt(pinv(p, p) * s2) * ev.scale(p);
    const int shift = static_cast<int>(res->extra_std_dev.size()) < nx - np ? 1 : 0;  // a time shift before the extras
    if (p < np)
      res->std_dev_noise[p] = sd;
    else if (p == np && shift)
      res->time_shift_std_dev = sd;
    else
      res->extra_std_dev[p - np - shift] = sd;
  }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) res->correlation(i, j) = pinv(i, j) / std::sqrt(pinv(i, i) * pinv(j, j));
  return lam(0) > cutoff;
}

}  // namespace

std::unique_ptr<Eigen::SelfAdjointEigenSolver<Matrix>> NoiseCovariance(const Evaluator& ev,
                                                                        const CalibrationSpec& spec,
                                                                        ceres::Problem& problem, double* x,
                                                                        CalibrationResult* res) {
  const int nx = ev.unknowns(), np = static_cast<int>(spec.parameters.size());
  std::unique_ptr<Eigen::SelfAdjointEigenSolver<Matrix>> normal_eigen;
  if (nx > kLargeProblem) {
    // Many unknowns (a roughness profile): ceres::Covariance's dense SVD of
    // the m x n Jacobian took 13 s for 485 unknowns on Ma Tau Wai; the eigen
    // decomposition of J^T J (formed once) gives the same pseudo-inverse in
    // about a second, and serves the discretisation check.
    const Matrix jac = ev.full_jacobian();
    Matrix normal = Matrix::Zero(nx, nx);
    normal.selfadjointView<Eigen::Lower>().rankUpdate(jac.transpose());
    normal = normal.selfadjointView<Eigen::Lower>();
    normal_eigen = std::make_unique<Eigen::SelfAdjointEigenSolver<Matrix>>(normal);
    res->covariance_ok =
        PseudoInverseCovariance(ev, normal_eigen->eigenvalues().cwiseMax(0.0), normal_eigen->eigenvectors(), np, res);
    return normal_eigen;
  }
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  copt.null_space_rank = 0;
  copt.min_reciprocal_condition_number = 1e-12;
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> blocks = {{x, x}};
  Matrix cov(nx, nx);
  res->covariance_ok = covariance.Compute(blocks, &problem) && covariance.GetCovarianceBlock(x, x, cov.data());
  if (res->covariance_ok) {
    cov = 0.5 * (cov + cov.transpose()).eval();
    const double s2 = res->residual_sigma * res->residual_sigma * res->correlation_factor;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < nx; ++j) res->correlation(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
    for (int j = 0; j < np; ++j) res->std_dev_noise[j] = std::sqrt(cov(j, j) * s2) * ev.scale(j);
    if (spec.fit_time_shift) res->time_shift_std_dev = std::sqrt(cov(np, np) * s2) * ev.scale(np);
    const int first = np + (spec.fit_time_shift ? 1 : 0);
    for (size_t e = 0; e < res->extra_std_dev.size(); ++e)
      res->extra_std_dev[e] = std::sqrt(cov(first + e, first + e) * s2) * ev.scale(first + static_cast<int>(e));
  } else {
    // Rank deficient: the pseudo-inverse, from the SVD of J itself.
    const Eigen::JacobiSVD<Matrix> svd(ev.full_jacobian(), Eigen::ComputeThinV);
    PseudoInverseCovariance(ev, svd.singularValues().reverse().cwiseAbs2(), svd.matrixV().rowwise().reverse(), np, res);
  }
  return nullptr;
}

void DiscretizationError(Evaluator& ev, const double* x, const Eigen::SelfAdjointEigenSolver<Matrix>* normal_eigen,
                         CalibrationResult* res) {
  const int nx = ev.unknowns(), np = static_cast<int>(res->estimate.size());
  Config fine = ev.config_of(x);
  constexpr double kRatio = 1.5;
  fine.bridge.mesh_longitudinal = static_cast<int>(std::ceil(kRatio * fine.bridge.mesh_longitudinal));
  fine.bridge.mesh_transverse = static_cast<int>(std::ceil(kRatio * fine.bridge.mesh_transverse));
  fine.analysis.time_step /= 2;
  const SimulationResult run = Simulate(fine);
  ++res->evaluations;
  const Vector dr = ev.residual_of(run, res->time_shift) - ev.residual();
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
  for (int p = 0; p < np; ++p) res->discretization_error[p] = richardson * std::abs(delta(p)) * ev.scale(p);
  // The time shift and the channels' gains and offsets shift with the mesh
  // too (a gain takes up a girder strain the coarse mesh gets wrong).
  const int shift = nx - np - static_cast<int>(res->extra_std_dev.size());  // 1 with a time shift
  if (shift == 1) res->time_shift_discretization_error = richardson * std::abs(delta(np)) * ev.scale(np);
  res->extra_discretization_error.assign(res->extra_std_dev.size(), 0.0);
  for (size_t e = 0; e < res->extra_std_dev.size(); ++e) {
    const int i = np + shift + static_cast<int>(e);
    res->extra_discretization_error[e] = richardson * std::abs(delta(i)) * ev.scale(i);
  }
}

void CombineUncertainty(const CalibrationSpec& spec, CalibrationResult* res) {
  const int np = static_cast<int>(spec.parameters.size());
  for (int j = 0; j < np; ++j) res->std_dev[j] = std::hypot(res->std_dev_noise[j], res->discretization_error[j]);
  res->time_shift_std_dev = std::hypot(res->time_shift_std_dev, res->time_shift_discretization_error);
  for (size_t e = 0; e < res->extra_discretization_error.size(); ++e)
    res->extra_std_dev[e] = std::hypot(res->extra_std_dev[e], res->extra_discretization_error[e]);
  for (int j = 0; j < np; ++j) {
    const CalibrationParameter& p = spec.parameters[j];
    const bool poor = p.relative_check ? !(res->std_dev[j] < 0.25 * std::abs(res->estimate[j]))
                                       : !(res->std_dev[j] < 0.7 * p.prior_sigma);
    if (poor) res->poorly_determined.push_back(p.path);
  }
}

void ChannelFits(const MeasuredRecord& record, CalibrationResult* res) {
  for (size_t c = 0; c < record.channels.size(); ++c) {
    ChannelFit f;
    f.name = record.channels[c];
    const Vector d = res->fit_simulated.col(c) - record.values.col(c);
    f.rms_error = std::sqrt(d.squaredNorm() / d.size());
    const double meas_rms = std::sqrt(record.values.col(c).squaredNorm() / d.size());
    f.rms_error_percent = meas_rms > 0 ? 100 * f.rms_error / meas_rms : 0.0;
    const double mp = record.values.col(c).maxCoeff(), sp = res->fit_simulated.col(c).maxCoeff();
    f.peak_error_percent = mp != 0 ? 100 * (sp - mp) / std::abs(mp) : 0.0;
    res->channels.push_back(f);
  }
}

}  // namespace brvean::calibration
