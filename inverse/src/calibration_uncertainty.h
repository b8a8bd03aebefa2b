// The calibration's uncertainty and fit quality, at the optimum (see
// CalibrationResult in calibration.h): the residuals' autocorrelation
// inflation, the noise covariance (ceres::Covariance for a few unknowns, an
// eigen decomposition of the normal matrix for many), the discretisation
// error by one refinement, the combined std devs with the poorly determined
// parameters, and each channel's fit. Internal to inverse/.
#pragma once

#include <ceres/problem.h>

#include <Eigen/Eigenvalues>
#include <memory>

#include "calibration_evaluator.h"

namespace brvean::calibration {

// Integrated autocorrelation of the residuals per channel (Geyer's initial
// positive sequence), averaged over channels, at least 1.
double ResidualCorrelationFactor(const Vector& residual, int channels);

// std_dev_noise, the time shift's std dev, the correlation matrix and
// covariance_ok; for large problems also the eigen decomposition of J^T J
// (returned; the discretisation check reuses it), else nullptr.
std::unique_ptr<Eigen::SelfAdjointEigenSolver<Matrix>> NoiseCovariance(const Evaluator& ev,
                                                                        const CalibrationSpec& spec,
                                                                        ceres::Problem& problem, double* x,
                                                                        CalibrationResult* res);

// discretization_error: the estimate's shift under one refinement (mesh x1.5
// both ways, half the time step), linearised, Richardson-scaled.
void DiscretizationError(Evaluator& ev, const double* x, const Eigen::SelfAdjointEigenSolver<Matrix>* normal_eigen,
                         CalibrationResult* res);

// std_dev from its two parts, and the parameters it leaves poorly determined.
void CombineUncertainty(const CalibrationSpec& spec, CalibrationResult* res);

// Per channel RMS and peak errors of the final model (res->fit_simulated).
void ChannelFits(const MeasuredRecord& record, CalibrationResult* res);

}  // namespace brvean::calibration
