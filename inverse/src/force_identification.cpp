// Time-domain moving force identification: the record resampled, the
// moving-force operator, the weighted normal equations, the prior(s), the
// forces and the checks on them. See force_identification.h; the pieces are
// in identification.h.
#include "brvean/force_identification.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/thread_pool.h"
#include "brvean/validation.h"
#include "identification.h"

namespace brvean {

namespace {

using namespace identification;

// Per-axle scale of the regulariser: the static weights of Moses' fit of the
// same record relative to their mean (floored at 5% of the mean so that an
// axle the static fit sees as empty keeps some freedom).
std::vector<double> RegularizationScale(const IdentificationResult& moses, size_t axles, bool scale_by_weight) {
  std::vector<double> scale(axles, 1.0);
  if (!scale_by_weight || axles <= 1) return scale;
  double mean = 0;
  for (double w : moses.static_weights) mean += std::abs(w) / moses.static_weights.size();
  if (mean > 0)
    for (size_t a = 0; a < axles; ++a) scale[a] = std::max(0.05, std::abs(moses.static_weights[a]) / mean);
  return scale;
}

// N = A^T W^2 A, b = A^T W^2 y over the resampled record.
NormalEquations Normal(const MovingForceOperator& a, const ResampledRecord& r, const std::vector<double>& sigma) {
  const int nt = static_cast<int>(r.time.size()), nc = static_cast<int>(sigma.size());
  Vector weight(nc), wy(nt * nc);
  for (int c = 0; c < nc; ++c) weight(c) = 1.0 / sigma[c];
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) wy(k * nc + c) = weight(c) * r.values(k, c);
  NormalEquations ne;
  ne.normal = MovingForceGram(a, weight, r.values, &ne.rhs, HardwareThreads());
  ne.wy2 = wy.squaredNorm();
  ne.equations = nt * nc;
  ne.dt = r.dt;
  return ne;
}

// The priors to run: the one asked for, or (kAuto) every prior, of which
// the largest criterion (log evidence with the hyperparameters integrated
// out) wins; on ties and where no criterion could be computed, the earlier.
// The vehicle prior joined auto's candidates once its criterion integrated
// hyperparameters at a bound of their range (vehicle_prior.cpp, Laplace):
// before, the point estimate there made the evidence pick it for the
// sinusoidal benchmark's line-spectrum loads at 5% noise. Measured with it:
// that benchmark's front axle 1.84 / 4.63 / 10.09 -> 1.84 / 4.63 / 7.89% at
// 1 / 5 / 10% noise (the vehicle prior chosen in 3 of 4 seeds at 10%); the
// beam benchmark of real trucks (3 seeds), mean dynamic error 0.251 / 0.526
// -> 0.158 / 0.292 (the vehicle prior chosen in 72 of 72); the 7-channel
// record 1.39 -> 1.82 s (bench_identify; three priors on two cores).
// docs/identification.md.
std::vector<std::unique_ptr<Prior>> Candidates(const IdentificationSpec& spec, double max_frequency) {
  std::vector<std::unique_ptr<Prior>> priors;
  const bool all = spec.prior == ForcePrior::kAuto;
  if (all || spec.prior == ForcePrior::kSpectral) priors.push_back(MakeSpectralPrior(max_frequency));
  if (all || spec.prior == ForcePrior::kSmooth) priors.push_back(MakeSmoothPrior(spec));
  if (all || spec.prior == ForcePrior::kVehicle) priors.push_back(MakeVehiclePrior());
  return priors;
}

}  // namespace

void identification::AddWarning(IdentificationResult* res, const std::string& what) {
  res->warning = res->warning.empty() ? what : res->warning + "; " + what;
}

std::string identification::ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

namespace {

// The comparison (kAuto): each prior's evidence with its hyperparameters
// integrated out over log-uniform hyperpriors (the spectral prior's line
// precisions, the smooth prior's weight, the vehicle prior's car, amplitude,
// coherence, pitch and axle scales by Laplace's approximation; the noise
// scale maximised in all three),
// i.e. Bayesian model comparison. The maximised evidences are optimistic in
// proportion to the hyperparameters: with them the spectral prior won on
// broadband loads where its error was 1.3-1.6 x the smooth prior's. A prior
// whose evidence could not be computed loses.
//
// Solves every candidate prior on the cores (independent, each
// deterministic). A candidate whose numerics fail (a RunError: a system
// that is not positive definite, an evidence without maximum) is dropped
// with a warning naming why, so that `auto` still answers with the others;
// a requested prior that fails, or every candidate failing, is the run's
// failure, with what to change. Returns the index of the chosen one.
size_t SolveCandidates(const std::vector<std::unique_ptr<Prior>>& priors, const NormalEquations& ne, bool automatic,
                       std::vector<IdentificationResult>* results, std::vector<Vector>* forces) {
  std::vector<std::string> failure(priors.size());
  ParallelFor(priors.size(), HardwareThreads(), [&](size_t p) {
    try {
      (*forces)[p] = priors[p]->solve(ne, &(*results)[p]);
    } catch (const RunError& e) {
      failure[p] = e.what();
    }
  });
  std::vector<size_t> index;
  std::string dropped;
  for (size_t p = 0; p < priors.size(); ++p) {
    if (failure[p].empty()) {
      index.push_back(p);
      continue;
    }
    dropped += std::string(dropped.empty() ? "" : "; ") + ForcePriorName(priors[p]->kind()) + " (" + failure[p] + ")";
  }
  if (index.empty())
    throw RunError(dropped + (automatic ? ": no candidate prior could be solved" : "") +
                   ": check the record against the model (units, channels, vehicle timing) or try another "
                   "identification.regularization.prior");
  size_t chosen = index.front();
  for (size_t p : index) {
    const double c = priors[p]->criterion((*results)[p]), b = priors[chosen]->criterion((*results)[chosen]);
    if (!std::isnan(c) && (std::isnan(b) || c > b)) chosen = p;
  }
  if (!dropped.empty()) AddWarning(&(*results)[chosen], "left out of the comparison: " + dropped);
  return chosen;
}

// How much of the solution the records determine, and whether its gross
// weight agrees with the static fit's: warnings.
void CheckForces(const IdentificationResult& moses, int unknowns, IdentificationResult* res) {
  // The effective number of parameters trace(H) = sum lam_i / (lam_i + l) of
  // the generalised problem (measured: Ma Tau Wai 49% of the unknowns;
  // benchmark 28 / 14 / 9% at 1 / 5 / 10% noise). Below 2% the forces are
  // essentially the regulariser's. (Smooth prior only: the spectral prior's
  // forces are few lines by design, its sum gamma counts line coefficients.)
  if (res->prior == ForcePrior::kSmooth && res->effective_parameters < 0.02 * unknowns) {
    const std::string what = "ill-conditioned or over-regularised: the records determine about " +
                             std::to_string(static_cast<int>(std::lround(res->effective_parameters))) + " of " +
                             std::to_string(unknowns) + " force values; the rest come from the regularisation";
    AddWarning(res, what);
  }
  // The gross weight of a time-domain identification should agree with the
  // static fit's (which has two orders fewer unknowns): far apart, the weight
  // chosen is too small and the forces follow model error or noise (seen with
  // GCV on a noise-free record from another mesh, where the misfit is
  // correlated model error, not white noise).
  if (std::abs(moses.gross_weight) > 0 &&
      std::abs(res->gross_weight - moses.gross_weight) > 0.1 * std::abs(moses.gross_weight)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the gross weight (%.6g N) differs from the static influence-line fit's (%.6g N) by %.0f%%: the "
                  "regularisation weight is probably too small (state measured.noise and use weight: discrepancy, "
                  "or give a larger weight)",
                  res->gross_weight, moses.gross_weight,
                  100 * std::abs(res->gross_weight - moses.gross_weight) / std::abs(moses.gross_weight));
    AddWarning(res, buf);
  }
}

// The force samples into the result's table (NaN off the bridge), each
// axle's mean and the gross weight.
void StoreForces(const std::vector<AxleWindow>& axles, const Vector& f, int nt, IdentificationResult* res) {
  res->forces = Matrix::Constant(nt, static_cast<int>(axles.size()), NAN);
  for (size_t a = 0; a < axles.size(); ++a) {
    const AxleWindow& ax = axles[a];
    double sum = 0;
    for (int k = ax.first; k <= ax.last; ++k) {
      res->forces(k, static_cast<int>(a)) = f(ax.column + k - ax.first);
      sum += f(ax.column + k - ax.first);
    }
    res->static_weights.push_back(sum / (ax.last - ax.first + 1));
    res->gross_weight += res->static_weights.back();
  }
}

// The dense matrices in memory: the normal matrix and the priors' factors
// and inverses, unknowns^2 each (three priors on the threads: the maximum
// resident set on the Ma Tau Wai record is 231 MB = 14.7 x 8 B x 1400^2),
// the Gram's powers of the modal step (9 modes a step) and the operator's
// state-space form ((3 modes + channels) a column), 8 bytes each. Refused
// above 8 GB with the estimate (a 1000 s record at 1 kHz reached 15.7 GB and
// was killed by the system).
// The known-vehicle prior's road classes add one stored covariance each
// beyond the first (`extra` of them; their solves take the threads in turn,
// as the three priors do).
void CheckSystemSize(const MeasuredRecord& record, const ResampledRecord& r, int channels, int modes, int unknowns,
                     double rate_hz, int extra) {
  constexpr double kMaxSystemBytes = 8e9;
  const double n = unknowns, steps = static_cast<double>(r.time.size());
  const double bytes = 8 * ((15.0 + extra) * n * n + 9.0 * modes * steps + (3.0 * modes + channels) * n);
  if (bytes > kMaxSystemBytes) {
    char what[320];
    std::snprintf(what, sizeof what,
                  ": identification at %.4g Hz would hold dense matrices of %d x %d unknowns, about %.1f GB (limit "
                  "%.0f GB): cut the record to the crossing (the axles on the bridge and a few seconds after) or "
                  "lower rate_hz",
                  rate_hz, unknowns, unknowns, bytes / 1e9, kMaxSystemBytes / 1e9);
    throw InputError(record.file + what);
  }
}

}  // namespace

double RelativePercentageError(const Vector& identified, const Vector& truth) {
  return 100.0 * (identified - truth).norm() / truth.norm();
}

namespace {
// The fit's residual against the noise (model_adequacy.h), its warning, and
// what it means for the known-vehicle prior's expected errors: they count
// the noise and the prior's forces, not the model's error, so a misfit of
// several times the noise is model error they cannot see, and scaling them
// by the misfit does not cover it (docs/identification.md, the known-vehicle
// prior under model error): they are marked not valid instead.
void CheckAdequacy(const std::vector<double>& sigma, IdentificationResult* res) {
  res->adequacy = AssessAdequacy(res->channels, res->measured, res->fit, sigma, "identification");
  if (res->adequacy.adequate) return;
  AddWarning(res, res->adequacy.warning);
  if (res->static_weight_std.empty()) return;
  res->expected_errors_valid = false;
  AddWarning(res, "the known-vehicle prior's expected errors assume the model explains the record and do not hold "
                  "here (expected_errors_valid: false): calibrate the model on a known truck first");
}
}  // namespace

IdentificationResult IdentifyForces(const Config& config, const MeasuredRecord& given,
                                    const IdentificationSpec& spec) {
  const auto start = std::chrono::steady_clock::now();
  IdentificationResult res;
  if (config.vehicles.empty()) throw InputError(config.source_file + ": vehicles: identify needs the axle positions");
  if (spec.rule == WeightRule::kDiscrepancy && given.noise.empty())
    throw InputError(given.file + ": the discrepancy principle (IdentificationSpec::rule) needs the records' noise "
                     "(MeasuredRecord::noise)");
  ValidateConfig(config);
  // The record without unusable channels and with its drift removed (a
  // copy only where either applies).
  MeasuredRecord corrected;
  const bool changed = HasUnusableChannels(given) || spec.baseline != Baseline::kNone;
  if (changed) {
    corrected = given;
    for (const std::string& w : ScreenChannels(&corrected)) AddWarning(&res, w);
    if (spec.baseline != Baseline::kNone) res.baseline = RemoveBaseline(config, spec.baseline, &corrected);
  }
  const MeasuredRecord& record = changed ? corrected : given;
  res.channels = record.channels;
  if (spec.baseline == Baseline::kAuto && res.baseline.method == "none")
    AddWarning(&res, "baseline: auto found no samples with the bridge unloaded before or after the crossing: "
                     "no drift removed");
  if (spec.prior == ForcePrior::kKnownVehicle)
    CheckKnownVehicle(config, spec.known_vehicle_roads, spec.known_vehicle_classes);
  else if (!spec.known_vehicle_classes.empty())
    throw InputError("IdentificationSpec::known_vehicle_classes applies to the known-vehicle prior");
  const auto prepared = PrepareBridge(config);
  const std::vector<const ResponseFunctional*> rows = ChannelFunctionals(*prepared, record, false);
  const int nc = static_cast<int>(rows.size());
  // The channels with a static response (accelerometers have none), for
  // Moses' fit below.
  MeasuredRecord static_record = record;
  {
    std::vector<int> keep;
    for (int c = 0; c < nc; ++c)
      if (!rows[c]->row.index.empty()) keep.push_back(c);
    if (keep.empty())
      throw InputError(record.file + ": identify needs at least one channel with a static response (a moment, "
                       "strain, deflection or reaction) beside accelerometers: it weighs the axles with it");
    static_record.channels.clear();
    static_record.values.resize(record.values.rows(), static_cast<int>(keep.size()));
    static_record.noise.clear();
    for (size_t k = 0; k < keep.size(); ++k) {
      static_record.channels.push_back(record.channels[keep[k]]);
      static_record.values.col(static_cast<int>(k)) = record.values.col(keep[k]);
      if (!record.noise.empty()) static_record.noise.push_back(record.noise[keep[k]]);
    }
  }
  const ResampledRecord r = Resample(record, spec.rate_hz);
  const int nt = static_cast<int>(r.time.size());
  res.time = r.time;
  res.measured = r.values;
  const std::vector<double> sigma = ChannelNoise(record, r.block);
  int unknowns = 0;
  const std::vector<AxleWindow> axles = AxleWindows(config, r.time, &unknowns);
  for (const AxleWindow& a : axles)
    res.axle_columns.push_back("axle:" + std::to_string(a.vehicle) + ":" + std::to_string(a.number));
  if (nc < static_cast<int>(axles.size()))
    AddWarning(&res, "fewer channels (" + std::to_string(nc) + ") than axles (" + std::to_string(axles.size()) +
                         "): the problem is ill-posed and the forces rest on the regularisation");
  CheckSystemSize(record, r, nc, config.analysis.modes, unknowns, spec.rate_hz,
                  std::max(0, static_cast<int>(spec.known_vehicle_classes.size()) - 1));
  const MovingForceOperator a_mat = BuildMovingForceOperator(*prepared, config, rows, axles, r.time, r.dt, unknowns);
  // Moses' fit of the same record (the channels with a static response): the
  // axles' prior scales, and the check on the gross weight.
  const IdentificationResult moses = StaticWeights(config, static_record, nullptr, prepared.get());
  res.static_check_gross = moses.gross_weight;
  res.regularization_scale = RegularizationScale(moses, axles.size(), spec.scale_by_weight);

  NormalEquations ne = Normal(a_mat, r, sigma);
  for (size_t a = 0; a < axles.size(); ++a) {
    const AxleWindow& ax = axles[a];
    // The axle's delay behind its vehicle's first axle over a road point
    // (the vehicle prior's rigid body): its offset over the mean speed over
    // its window.
    const double x0 = ax.trajectory.axle(r.time[ax.first], ax.offset), x1 = ax.trajectory.axle(r.time[ax.last], ax.offset);
    const double speed = ax.last > ax.first ? (x1 - x0) / (r.time[ax.last] - r.time[ax.first]) : 0.0;
    const double delay = speed != 0 ? std::abs(ax.offset) / std::abs(speed) : 0.0;
    ne.blocks.push_back({ax.column, ax.length(), res.regularization_scale[a], ax.vehicle, r.time[ax.first], delay});
  }
  double weight_mean = 0;
  for (double w : moses.static_weights) weight_mean += std::abs(w) / moses.static_weights.size();
  ne.weight_mean = weight_mean > 0 ? weight_mean : 1e4;
  const double fmax = spec.max_frequency > 0 ? spec.max_frequency : std::min(40.0, spec.rate_hz / 4);
  if ((spec.prior == ForcePrior::kAuto || spec.prior == ForcePrior::kSpectral) && fmax >= 0.5 / r.dt)
    throw InputError("IdentificationSpec::max_frequency (" + std::to_string(fmax) +
                     " Hz) is not below the Nyquist frequency of the identification rate (" +
                     std::to_string(0.5 / r.dt) + " Hz)");
  // Every candidate prior, on the cores (independent, each deterministic).
  std::vector<std::unique_ptr<Prior>> priors = Candidates(spec, fmax);
  if (spec.prior == ForcePrior::kKnownVehicle)
    for (auto& p : KnownVehiclePriors(config, *prepared, axles, r.time, r.dt, unknowns, spec.known_vehicle_roads,
                                      spec.known_vehicle_classes))
      priors.push_back(std::move(p));
  std::vector<IdentificationResult> results(priors.size(), res);
  std::vector<Vector> forces(priors.size());
  const size_t chosen = SolveCandidates(priors, ne, spec.prior == ForcePrior::kAuto, &results, &forces);
  res = std::move(results[chosen]);
  const Vector f = std::move(forces[chosen]);
  for (size_t p = 0; p < priors.size(); ++p)
    if (p != chosen) priors[p]->copy_evidence(results[p], &res);
  res.unknowns = unknowns;
  res.equations = ne.equations;
  StoreForces(axles, f, nt, &res);
  CheckForces(moses, unknowns, &res);
  const Vector fit = a_mat.apply(f);
  res.fit.resize(nt, nc);
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) res.fit(k, c) = fit(k * nc + c);
  CheckAdequacy(record.noise.empty() ? std::vector<double>{} : sigma, &res);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

DiscretizationCheck CheckDiscretization(const Config& config, const MeasuredRecord& record,
                                        const IdentificationSpec& spec,
                                        const IdentificationResult& result) {
  constexpr double kRatio = 1.5;
  const double richardson = kRatio * kRatio / (kRatio * kRatio - 1);
  Config fine = config;
  fine.bridge.mesh_longitudinal =
      static_cast<int>(std::ceil(kRatio * fine.bridge.mesh_longitudinal));
  if (fine.bridge.type == BridgeType::kSlabOnGirder)
    fine.bridge.mesh_transverse = static_cast<int>(std::ceil(kRatio * fine.bridge.mesh_transverse));
  fine.analysis.time_step /= 2;
  IdentificationSpec same = spec;
  if (same.prior == ForcePrior::kAuto)
    same.prior = result.prior;  // the prior the evidence chose, kept
  const IdentificationResult refined = IdentifyForces(fine, record, same);
  DiscretizationCheck c;
  const bool deck = fine.bridge.type == BridgeType::kSlabOnGirder;
  c.mesh_longitudinal = fine.bridge.mesh_longitudinal;
  c.mesh_transverse = deck ? fine.bridge.mesh_transverse : 0;
  c.time_step = fine.analysis.time_step;
  const size_t n = result.static_weights.size();
  if (refined.static_weights.size() != n)
    throw RunError("the refined identification has another axle count");
  double worst = 0;
  size_t worst_axle = 0;
  for (size_t a = 0; a < n; ++a) {
    c.static_weight_error.push_back(richardson *
                                    std::abs(refined.static_weights[a] - result.static_weights[a]));
    if (c.static_weight_error[a] > worst) worst = c.static_weight_error[a], worst_axle = a;
  }
  c.gross_weight_error = richardson * std::abs(refined.gross_weight - result.gross_weight);
  const double gross = std::abs(result.gross_weight), per_axle = n > 0 ? gross / n : 0.0;
  if (c.gross_weight_error > 0.01 * gross || worst > 0.03 * per_axle) {
    const std::string mesh =
        std::to_string(c.mesh_longitudinal) +
        (deck ? " x " + std::to_string(c.mesh_transverse) : std::string(" elements"));
    const std::string axle = result.axle_columns.size() > worst_axle
                                 ? result.axle_columns[worst_axle]
                                 : std::string("an axle");
    char what[400];
    std::snprintf(
        what, sizeof what,
        "the model's mesh is not converged for this identification: refined 1.5x (%s, time step "
        "%g s) the gross weight moves by %.1f%% and %s by %.1f%% of a mean axle "
        "(Richardson-scaled); identify with a finer mesh",
        mesh.c_str(), c.time_step, 100 * c.gross_weight_error / gross, axle.c_str(),
        per_axle > 0 ? 100 * worst / per_axle : 0.0);
    c.warning = what;
  }
  return c;
}

}  // namespace brvean
