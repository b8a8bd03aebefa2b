// The Bayesian Cramer-Rao bound of the dynamic axle loads. See
// identification_score.h (DynamicLoadBound).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/identification_score.h"
#include "brvean/thread_pool.h"
#include "brvean/validation.h"
#include "identification.h"

namespace brvean {

using namespace identification;

namespace {

// TruthBlockMean over the identification samples [first, last].
Vector BlockAveraged(const SimulationResult& truth, int col, const std::vector<double>& time,
                     int first, int last, double dt) {
  Vector f(last - first + 1);
  size_t j = 0;
  for (int k = first; k <= last; ++k) {
    f(k - first) = TruthBlockMean(truth, col, time[k] - dt / 2, time[k] + dt / 2, &j);
    BRVEAN_CHECK(std::isfinite(f(k - first)), "the run covers the record's time");
  }
  return f;
}

// The joint prior's root: the runs' joint force covariance
// (JointForceCovariance, identification.h), symmetrised.
Matrix JointPriorRoot(const std::vector<const SimulationResult*>& runs,
                      const std::vector<AxleWindow>& axles, const ResampledRecord& r,
                      int unknowns) {
  const Matrix cov = JointForceCovariance(runs, axles, r.time, r.dt, unknowns);
  return SymmetricRoot(0.5 * (cov + cov.transpose()), "dynamic load bound");
}

}  // namespace

std::vector<DynamicBound> DynamicLoadBound(const Config& config, const MeasuredRecord& record,
                                           const IdentificationSpec& spec,
                                           const SimulationResult& truth, BoundPrior prior,
                                           const std::vector<SimulationResult>* statistics) {
  ValidateConfig(config);
  if (record.noise.size() != record.channels.size())
    throw InputError(record.file +
                     ": the dynamic load bound needs each channel's noise (MeasuredRecord::noise)");
  const auto prepared = PrepareBridge(config);
  const std::vector<const ResponseFunctional*> rows = ChannelFunctionals(*prepared, record, false);
  const int nc = static_cast<int>(rows.size());
  const ResampledRecord r = Resample(record, spec.rate_hz);
  const std::vector<double> sigma = ChannelNoise(record, r.block);
  int unknowns = 0;
  const std::vector<AxleWindow> axles = AxleWindows(config, r.time, &unknowns);
  // N = A^T W^2 A.
  const MovingForceOperator a_mat =
      BuildMovingForceOperator(*prepared, config, rows, axles, r.time, r.dt, unknowns);
  Vector weight(nc), rhs;
  for (int c = 0; c < nc; ++c) weight(c) = 1.0 / sigma[c];
  const Matrix normal = MovingForceGram(a_mat, weight, r.values, &rhs, HardwareThreads());
  // The prior covariance S^2 (block-diagonal over axles) by its square root
  // S, and the posterior covariance S (I + S N S)^-1 S (no inverse of the
  // prior, which a smooth process makes near-singular).
  Matrix s_half = Matrix::Zero(unknowns, unknowns);
  std::vector<Vector> dynamic(axles.size()), whole(axles.size());
  for (size_t a = 0; a < axles.size(); ++a) {
    const AxleWindow& ax = axles[a];
    const int len = ax.length();
    const Vector f =
        BlockAveraged(truth, RunAxleColumn(truth, ax), r.time, ax.first, ax.last, r.dt);
    whole[a] = f;
    dynamic[a] = f.array() - f.mean();
    if (prior == BoundPrior::kJointAxles) continue;  // the joint root below
    Vector acov(len);  // biased autocovariance: a positive semi-definite Toeplitz matrix
    for (int lag = 0; lag < len; ++lag)
      acov(lag) = dynamic[a].head(len - lag).dot(dynamic[a].tail(len - lag)) / len;
    const double wide = 10 * f.cwiseAbs().maxCoeff();  // the mean's prior std dev (flat in effect)
    Matrix cov(len, len);
    for (int i = 0; i < len; ++i)
      for (int j = 0; j < len; ++j) cov(i, j) = acov(std::abs(i - j)) + wide * wide;
    s_half.block(ax.column, ax.column, len, len) = SymmetricRoot(cov, "dynamic load bound");
  }
  if (prior == BoundPrior::kJointAxles) {
    std::vector<const SimulationResult*> runs;
    if (statistics)
      for (const SimulationResult& run : *statistics) runs.push_back(&run);
    if (runs.empty()) runs.push_back(&truth);
    s_half = JointPriorRoot(runs, axles, r, unknowns);
  }
  // (I + S N S)^-1 by the eigen decomposition of S N S (eigenvalues clipped
  // at 0): its range spans 1 to ~1e20 between no noise and none at all, past
  // what a Cholesky of the sum keeps positive.
  const Matrix sns = s_half * normal * s_half;
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (sns + sns.transpose()));
  if (es.info() != Eigen::Success) throw RunError("dynamic load bound: eigen decomposition failed");
  const Matrix qs = es.eigenvectors().transpose() * s_half;
  const Vector inv = (1.0 + es.eigenvalues().cwiseMax(0.0).array()).inverse().matrix();
  const Matrix posterior = qs.transpose() * inv.asDiagonal() * qs;
  const Vector estimate =
      posterior * rhs;  // the posterior mean (prior mean 0, each axle's mean free)
  std::vector<DynamicBound> out;
  for (size_t a = 0; a < axles.size(); ++a) {
    const AxleWindow& ax = axles[a];
    const int len = ax.length();
    const auto p = posterior.block(ax.column, ax.column, len, len);
    // E || (I - 11^T / L) e ||^2 = tr(P) - 1^T P 1 / L.
    const double e2 = std::max(0.0, p.trace() - p.sum() / len);
    DynamicBound b;
    b.axle = "axle:" + std::to_string(ax.vehicle) + ":" + std::to_string(ax.number);
    b.samples = len;
    const double rms = std::sqrt(dynamic[a].squaredNorm() / len);
    b.relative_error = rms > 0 ? std::sqrt(e2 / len) / rms : NAN;
    const Vector f = estimate.segment(ax.column, len);
    const Vector d = f.array() - f.mean();
    b.estimate_error = rms > 0 ? (d - dynamic[a]).norm() / dynamic[a].norm() : NAN;
    // The whole force's error, its mean's included: E ||e||^2 = tr(P) (the
    // mean's prior is flat in effect).
    b.relative_rpe = std::sqrt(std::max(0.0, p.trace())) / whole[a].norm();
    b.estimate_rpe = (f - whole[a]).norm() / whole[a].norm();
    out.push_back(b);
  }
  return out;
}

Matrix identification::SymmetricRoot(const Matrix& cov, const std::string& who) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es(cov);
  if (es.info() != Eigen::Success)
    throw RunError(who + ": eigen decomposition of a force covariance failed");
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

}  // namespace brvean
