// How well an identification recovered the axle forces of a run whose truth
// is known (benchmarks and tests): per axle, on the samples
// where the identification has the axle on the bridge,
//  - static_error: identified static weight / stated static load - 1;
//  - rpe: ||f_id - f|| / ||f|| (relative percentage error of the whole
//    force, Law, Chan & Zeng 1997, as a fraction);
//  - dynamic_error: ||d_id - d|| / ||d||, d = f - mean(f) (the dynamic part:
//    each force minus its own mean over those samples);
//  - dynamic_correlation: corr(d_id, d).
// The truth f is the run's axle force averaged over each identification
// sample's block (the record is block-averaged the same way), so a perfect
// identification scores 0 / 0 / 0 / 1.
#pragma once

#include <string>
#include <vector>

#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"

namespace brvean {

struct AxleScore {
  std::string axle;  // axle:<v>:<axle>
  double static_error = 0, rpe = 0, dynamic_error = 0, dynamic_correlation = 0;
  double dynamic_rms = 0;  // RMS of the true dynamic part (N)
  int samples = 0;
};

// `truth` the run that made the record (its axle_forces), `static_loads` the
// stated axle loads (N) in the identification's axle order.
std::vector<AxleScore> ScoreIdentification(const SimulationResult& truth, const IdentificationResult& id,
                                           const std::vector<double>& static_loads);

// How well any identification could recover the dynamic part with this
// sensor layout and noise: the Bayesian Cramer-Rao bound (van
// Trees) of the linear-Gaussian problem y = A f + e that identify solves
// (its moving-force operator A on the config's model, its rate, the record's
// channel noise), with each axle's dynamic part a stationary Gaussian
// process whose autocovariance is the truth's own (the biased estimate from
// `truth`'s block-averaged axle force, axles independent) and its mean free
// (a prior 10 x the largest force wide). The expected error of the best
// estimator under that prior, sqrt(E ||d_hat - d||^2 / L), as a fraction of
// the true dynamic part's RMS, per axle: an identification that scores
// above it has room to improve, one near it does not (with this layout and
// noise; the bound ignores model error, which the benchmark's records from a
// finer mesh add). Assumptions, labelled: Gaussian, stationary, the truth's
// covariance known exactly (a best case for every prior).
//
// kJointAxles: the axles' dynamic parts jointly Gaussian with the truth's own
// auto- and cross-covariances (biased estimates over the whole record's
// block-averaged forces, each mean removed: a positive semi-definite
// multichannel Toeplitz form), each axle's mean free. The second-order
// statistics of a known vehicle on a Gaussian road (a linear vehicle's forces
// are exactly that; an ASSUMPTION for the hysteretic trucks) - of this very
// road's realisation, its sample spectrum over the crossing known: better
// than an estimator that does not know the road can expect (measured: the
// three-axle truck on the deck 0.128 against 0.180 with 32 other roads'
// statistics, docs/identification.md).
//
// estimate_error: what that best estimator (the posterior mean under the
// same prior, the linear MMSE estimate) scores on this record: the error of
// its dynamic part against the truth's, a fraction of the truth's RMS. The
// bound is its expectation over Gaussian loads with the truth's statistics;
// on the benchmark's non-Gaussian loads of hysteretic suspensions the
// estimate's own error says whether a linear-Gaussian estimator that knew
// those statistics would do better on these very records.
struct DynamicBound {
  std::string axle;
  double relative_error = 0;  // of the dynamic part, fraction of its RMS
  double estimate_error = 0;  // the posterior mean's on this record, same units
  // The same for the whole force (mean included): the expected RPE,
  // sqrt(E ||f_hat - f||^2 / sum f^2), and the posterior mean's on this record.
  double relative_rpe = 0, estimate_rpe = 0;
  int samples = 0;
};
//
// `statistics` (kJointAxles only; empty or null: the truth itself): the runs
// whose forces give the joint prior's covariances, averaged, while the
// error is still scored against `truth`: a known vehicle's statistics from
// simulations on other roads of the class (other seeds), the posterior mean
// then an estimator one could run, and estimate_error its score. Then
// relative_error (and relative_rpe) is the Bayesian bound of "known vehicle,
// unknown road": the expected error of the best estimator when the record's
// road is one more road of the class (Gaussian, as above).
enum class BoundPrior { kIndependentAxles, kJointAxles };
std::vector<DynamicBound> DynamicLoadBound(const Config& config, const MeasuredRecord& record,
                                           const IdentificationSpec& spec, const SimulationResult& truth,
                                           BoundPrior prior = BoundPrior::kIndependentAxles,
                                           const std::vector<SimulationResult>* statistics = nullptr);

}  // namespace brvean
