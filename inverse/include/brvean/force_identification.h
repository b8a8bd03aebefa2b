// Moving axle force identification from measured responses (docs/identification.md
// `identification`, method tikhonov): the time-domain method of Law, Chan &
// Zeng (1997). The bridge is linear, so the responses are a linear map of the
// axle force histories, y = A f: A is built from the bridge's modal model
// (the same modes, damping and static correction `simulate` uses), one
// column per axle and force sample (a unit pulse at the axle's position at
// that sample, propagated by the modal Newmark recursion). The forces solve
//   min || W (A f - y) ||^2 + lambda sum_i || L f_i ||^2 / s_i^2
// with L the zeroth, first or second difference of axle i's history and s_i
// the axle's static weight relative to the mean (from Moses' fit; 1 with
// `scale_by_weight` off), for all axles at once. lambda is given, or chosen
// by generalised cross
// validation (GCV), the L-curve corner or Morozov's discrepancy principle
// (the residual equals the stated noise), from one generalised eigen
// decomposition of (A^T W^2 A, L^T L) that gives every lambda in closed form.
// Records are resampled (block means) to the identification rate, so records
// of tens of thousands of samples give systems of a few thousand unknowns.
// The code: force_identification.cpp (the method), moving_force_operator.cpp
// (A, on the forward model's modal impulse responses), smooth_prior.cpp and
// spectral_prior.cpp (the priors behind one interface, src/identification.h),
// static_weighing.cpp (Moses, calibrated influence lines), kinematics.cpp.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "brvean/errors.h"
#include "brvean/model_adequacy.h"
#include "brvean/record.h"
#include "brvean/config.h"
#include "brvean/linear_algebra.h"

namespace brvean {

enum class WeightRule { kGiven, kGcv, kLcurve, kDiscrepancy };

// The prior on the axle force histories.
//  kSmooth:   the difference penalty above (order, weight rule, correlation
//             time): a smooth random walk / Ornstein-Uhlenbeck history.
//  kSpectral: sparse Bayesian learning of a line spectrum shared by the axles
//             (Tipping 2001; MacKay's evidence updates): each axle's force is
//               f_i(t) = m_i + s_i sum_b [a_ib cos(2 pi b dnu t') + c_ib sin(2 pi b dnu t')],
//             t' the time since the axle entered, dnu = 1 / (2 T) for the
//             longest time T an axle is on the span, b dnu up to
//             max_frequency; the means m_i are free and the line coefficients
//             a_ib, c_ib of frequency b are N(0, 1 / alpha_b) for every axle
//             (s_i as in kSmooth). The precisions alpha_b and the scale of
//             the stated noise are those that maximise the evidence
//             (marginal likelihood) of the records; lines the records do not
//             support are pruned (alpha_b -> infinity). The prior this
//             encodes: the dynamic axle loads of one vehicle are narrow-band
//             (body bounce, pitch, axle hop) at frequencies the axles share,
//             with amplitudes in proportion to the static weights. No weight
//             to choose: the evidence sets every line's.
//  kVehicle:  each axle's force its free mean plus a stationary Gaussian
//             process, the tyre force of a linear vehicle driven by a road
//             whose elevation PSD falls as n^-2 (ISO 8608, w = 2: the
//             road's vertical velocity at a tyre is white): for a vehicle of
//             several axles a rigid body with bounce and pitch on a
//             suspension spring and damper, an unsprung mass and a tyre
//             spring per axle, every axle on the same road delayed by its
//             spacing over the speed, the axles' shares of the body their
//             static weights (s_i as in kSmooth); a single axle a quarter
//             car. A fraction 1 - kappa (kappa the coherence) of each
//             axle's dynamic load is its own; each axle after a vehicle's
//             first has a dynamic scale of its own. Its hyperparameters (body
//             and axle-hop frequencies, suspension damping, unsprung mass
//             ratio, the pitch over the bounce frequency, the dynamic
//             amplitude, the coherence, the axle scales) and the noise
//             scale maximise the evidence of
//             the records: the physics of a vehicle on a random road, not a
//             generic smoothness or line spectrum. See
//             QuarterCarForceAutocorrelation below, vehicle_prior.cpp and
//             rigid_vehicle.h. The prior for a real truck's broadband
//             dynamic loads.
//  kAuto:     kSmooth, kSpectral and kVehicle; the one with the largest
//             evidence (Bayesian model comparison, each prior's
//             hyperparameters integrated out over log-uniform hyperpriors)
//             gives the forces.
// kKnownVehicle: the config's vehicle is known (its masses, springs and
// friction), the road is not: the dynamic loads' joint covariances from the
// vehicle simulated on other roads of the config's roughness
// (IdentificationSpec::known_vehicle_roads of them), scaled by the evidence.
// Not among kAuto's candidates (it needs a known vehicle).
enum class ForcePrior { kAuto, kSmooth, kSpectral, kVehicle, kKnownVehicle };

// A slow drift of the channels (temperature, the amplifier's zero) removed
// before identifying, fitted where no axle is on the bridge (the config's
// vehicles give when): kNone leaves the record as it is; kLinear fits
// offset + slope t per channel (unloaded samples needed before and after
// the crossing); kAuto a line where there are unloaded samples on both
// sides, an offset where on one side only, nothing (with a warning) where
// on neither.
enum class Baseline { kNone, kLinear, kAuto };
struct BaselineReport {
  std::string method = "none";  // none | offset | linear
  int unloaded_samples = 0;
  std::vector<double> offset, slope;  // per channel, SI and SI/s at t = 0 (empty: none removed)
};
// Removes the baseline from `record` in place. InputError for kLinear
// without unloaded samples on both sides of the crossing.
BaselineReport RemoveBaseline(const Config& config, Baseline kind, MeasuredRecord* record);
// The config's names of the priors ("auto", "smooth", "spectral",
// "vehicle", "known_vehicle"), both ways; ParseForcePrior returns false for
// another name.
// (Inline: the config reader uses them without linking the inverse library.)
inline const char* ForcePriorName(ForcePrior prior) {
  switch (prior) {
    case ForcePrior::kAuto:
      return "auto";
    case ForcePrior::kSmooth:
      return "smooth";
    case ForcePrior::kSpectral:
      return "spectral";
    case ForcePrior::kVehicle:
      return "vehicle";
    case ForcePrior::kKnownVehicle:
      return "known_vehicle";
  }
  return "auto";
}
inline bool ParseForcePrior(const std::string& name, ForcePrior* prior) {
  for (ForcePrior p :
       {ForcePrior::kAuto, ForcePrior::kSmooth, ForcePrior::kSpectral, ForcePrior::kVehicle, ForcePrior::kKnownVehicle})
    if (name == ForcePriorName(p)) {
      *prior = p;
      return true;
    }
  return false;
}

// The linear quarter car of the vehicle prior: body (sprung) mass 1, unsprung
// mass `mass_ratio`, suspension stiffness (2 pi body_hz)^2, tyre stiffness
// such that the uncoupled axle-hop frequency sqrt((k_s + k_t) / m_u) / 2 pi
// is hop_hz, suspension damping ratio `damping` (of the body on the
// suspension spring); the road's vertical velocity under the tyre white
// (above a corner at 0.05 Hz that keeps the road's displacements
// stationary, inverse/src/rigid_vehicle.h). For a vehicle of several axles
// the same per axle, its share of a rigid body with bounce and pitch as the
// body mass (inverse/src/rigid_vehicle.h).
struct QuarterCarSpectrum {
  double body_hz = 2.0, hop_hz = 12.0, damping = 0.2, mass_ratio = 0.12;
};
// The autocorrelation (1 at lag 0) of the quarter car's tyre force at lags
// k dt, k = 0 .. lags - 1 (the one-axle rigid-body vehicle's: from the
// stationary covariance, a Lyapunov equation, propagated by the exact
// transition exp(F dt)); empty if the car is not a stable one with a
// positive tyre stiffness.
std::vector<double> QuarterCarForceAutocorrelation(const QuarterCarSpectrum& car, double dt, int lags);

struct IdentificationSpec {
  ForcePrior prior = ForcePrior::kAuto;
  // kSpectral: highest line frequency (Hz); 0 = min(40 Hz, rate_hz / 4).
  double max_frequency = 0.0;
  int order = 1;  // 0, 1, 2
  WeightRule rule = WeightRule::kGcv;
  double weight = 0.0;    // lambda when rule == kGiven (relative to trace(A^T W^2 A)/n)
  double rate_hz = 200;   // identification rate; the record is block-averaged to it
  // Scale each axle's regularisation by its static weight: penalise
  // || L f_i ||^2 / (W_i / W_mean)^2, W_i from Moses' influence-line fit of
  // the same record. The prior this encodes: an axle's dynamic force is in
  // proportion to its static weight (a dynamic load coefficient shared by
  // the axles), instead of the same absolute roughness for a 5 kN and a
  // 20 kN axle.
  bool scale_by_weight = true;
  // Orders 1 and 2: also penalise (dt / tau)^(2 order) ||f_i - mean(f_i)||^2,
  // tau = correlation_time (s), 0 = off. With order 1, the prior of an
  // Ornstein-Uhlenbeck process about each axle's unpenalised mean (spectrum
  // flat below 1 / (2 pi tau), falling as f^-2 above: 5.3 Hz for 0.03 s,
  // between body bounce and axle hop) instead of a random walk. Measured on
  // the benchmark (docs/identification.md): front-axle RPE 6.4 -> 6.0% at 1%
  // noise; where the records hardly see an axle it returns to its mean.
  double correlation_time = 0.03;
  // kKnownVehicle: the simulated roads (seeds road.roughness.seed + 1 ..),
  // 1 - 64.
  int known_vehicle_roads = 8;
  // The record's slow drift removed first (RemoveBaseline).
  Baseline baseline = Baseline::kNone;
  // kKnownVehicle with an ISO 8608 road: the classes (A - H, each once)
  // whose roads are simulated, the one of largest evidence chosen (the same
  // seeds for each: the same road shapes at each class's level); empty: the
  // config's road.roughness alone.
  std::vector<std::string> known_vehicle_classes;
};

struct IdentificationResult {
  std::vector<double> time;           // identification grid (record time base)
  std::vector<std::string> axle_columns;  // axle:<v>:<axle>
  Matrix forces;                       // time x axles (N); NaN while the axle is off the span
  std::vector<double> static_weights;  // mean force while on the span, per axle (N)
  double gross_weight = 0.0;
  double lambda = 0.0;                 // relative weight used (lambda / (trace(N)/n))
  double residual_norm = 0.0;          // ||W (A f - y)|| (noise units)
  double solution_norm = 0.0;          // ||L f|| (N)
  std::vector<double> lambdas, gcv, lcurve_residual, lcurve_solution;
  Matrix fit;                          // time x channels (SI), A f
  Matrix measured;                     // time x channels (SI), resampled record
  std::vector<std::string> channels;
  int unknowns = 0, equations = 0;
  double effective_parameters = 0.0;  // trace of the influence matrix (tikhonov)
  double condition_number = 0.0;      // of the weighted influence-line matrix (moses)
  std::vector<double> regularization_scale;  // per axle, W_i / W_mean (1 when not scaled)
  double static_check_gross = 0.0;     // tikhonov: Moses' gross weight of the same record (N); a
                                       // warning when the identified gross differs by > 10%
  double seconds = 0.0;
  std::string warning;                 // e.g. fewer channels than axles
  // tikhonov: the fit's residual against the record's own noise, whether the
  // model explains the record (model_adequacy.h); its warning in `warning`.
  ModelAdequacy adequacy;
  BaselineReport baseline;  // what IdentificationSpec::baseline removed
  // kSpectral: the kept lines (ascending frequency, Hz) and each axle's line
  // amplitude s_i sqrt(a_ib^2 + c_ib^2) (N; lines x axles); the line spacing
  // and count searched; the evidence iterations; the estimated noise as a
  // multiple of the stated (or default) noise (the log evidence: below).
  ForcePrior prior = ForcePrior::kSmooth;
  std::vector<double> line_frequency;
  Matrix line_amplitude;
  double frequency_step = 0.0, max_frequency = 0.0;
  int lines_searched = 0, iterations = 0;
  double noise_scale = 1.0;
  // The log evidence of each prior computed (NaN if not): the spectral at its
  // estimate, the smooth maximised over weight and noise scale (orders 1, 2);
  // both with each axle's mean free (flat) and the same constants, so that
  // kAuto can compare them.
  double evidence_smooth = NAN, evidence_spectral = NAN;
  // kAuto's criterion: the log evidence with the prior's hyperparameters
  // integrated out (log-uniform hyperpriors; the noise scale maximised). The
  // larger wins.
  double criterion_smooth = NAN, criterion_spectral = NAN;
  // kVehicle: the evidence (maximised) and criterion (hyperparameters
  // integrated out by Laplace's approximation), the fitted vehicle (each
  // axle's quarter car; for vehicles of two or more axles the rigid body's
  // pitch ratio and the road coherence) and its dynamic load coefficient
  // (RMS dynamic force / static weight, at the estimated noise scale), the
  // evidence evaluations.
  double evidence_vehicle = NAN, criterion_vehicle = NAN;
  QuarterCarSpectrum vehicle_spectrum;
  double road_coherence = 0.0;  // the share of a vehicle's axles' dynamic load the rigid body on its common road holds
  double vehicle_pitch_ratio = 1.0;  // the rigid body's pitch over its bounce frequency (vehicles of 2+ axles)
  // Per axle: its dynamic load's scale relative to its static share's (1 for each vehicle's first axle).
  std::vector<double> vehicle_axle_scales;
  double dynamic_load_coefficient = 0.0;
  // kKnownVehicle: the roads simulated, the dynamic loads' scale the
  // evidence chose (relative to the simulated roads': their roughness
  // amplitude if the vehicle were linear) and the log evidence there.
  int known_vehicle_roads = 0;
  double known_vehicle_scale = 0.0, evidence_known_vehicle = NAN;
  // The road class simulated (the config's, or the one of known_vehicle_
  // classes the evidence chose; empty for a PSD road or a given G_d(n0))
  // and each candidate class's log evidence (class order; one entry
  // without candidates).
  std::string known_vehicle_class;
  std::vector<std::pair<std::string, double>> known_vehicle_class_evidence;
  // kKnownVehicle, per axle: the posterior's std dev of its static weight
  // (N) and its dynamic part's expected error (a fraction of the dynamic
  // part's expected RMS), under the prior's assumptions (Gaussian, the
  // simulated roads' covariances at the fitted scale); empty otherwise.
  // They hold where the model explains the record; where the model-adequacy
  // check fails they understate the errors many times over
  // (docs/identification.md), and expected_errors_valid is false (with a
  // warning).
  std::vector<double> static_weight_std, dynamic_error_expected;
  bool expected_errors_valid = true;
  int evidence_evaluations = 0;  // the vehicle prior's evidence evaluations (those of the search and of Laplace's Hessian with the gradient)
};

IdentificationResult IdentifyForces(const Config& config, const MeasuredRecord& record,
                                    const IdentificationSpec& spec);

// The identification's sensitivity to the model's discretisation: the same
// record identified again with the mesh refined 1.5 times both ways and half
// the time step, each static weight's and the gross weight's shift scaled
// by Richardson's q^2 / (q^2 - 1) = 1.8 (second order, q = 1.5): an estimate
// of the error the model's mesh leaves in them. On decks with gauges on
// single girders under the wheel paths the time-domain forces converge
// slowly with the mesh (docs/calibration.md, mesh convergence on decks); a
// model that is not converged for them shows here. `result`: the
// identification on `config` (its prior is kept for the refined one).
// Warns when the gross weight moves by more than 1% or an axle by more than
// 3% of the gross weight's share per axle (ASSUMPTION: the levels the
// calibrated field benchmark reaches, docs/calibration.md).
struct DiscretizationCheck {
  std::vector<double> static_weight_error;  // N, per axle (Richardson-scaled shift)
  double gross_weight_error = 0.0;          // N
  int mesh_longitudinal = 0, mesh_transverse = 0;  // the refined mesh
  double time_step = 0.0;                          // the refined step
  std::string warning;                             // empty when within the levels
};
DiscretizationCheck CheckDiscretization(const Config& config, const MeasuredRecord& record,
                                        const IdentificationSpec& spec, const IdentificationResult& result);

// Axle groups and vehicles from per-axle static weights (in the order of
// IdentificationResult::axle_columns: vehicle by vehicle, front axle
// first): consecutive axles of a vehicle less than `group_spacing` apart
// form a group (tandem, tridem: 2.0 m, the spacing under which EU Directive
// 96/53/EC counts axles as a tandem or tridem; an assumption for other
// rules); single axles are groups of one. Names "group:<v>:<first>-<last>"
// and "vehicle:<v>", weights the sums (N). Groups are what Moses' method
// weighs reliably: the axles of a tandem 1.3 m apart are nearly collinear in
// the influence-line fit, their sum is not.
struct GroupWeight {
  std::string name;
  int vehicle = 0, first_axle = 0, last_axle = 0;  // axles 1-based
  double weight = 0.0;
};
std::vector<GroupWeight> AxleGroupWeights(const Config& config, const std::vector<double>& static_weights,
                                          double group_spacing = 2.0);
std::vector<GroupWeight> VehicleWeights(const Config& config, const std::vector<double>& static_weights);

// Static axle weights by influence-line least squares (Moses 1979; bridge
// weigh-in-motion): the weights A_i minimise
//   sum_c sum_k w_c^2 (y_c(t_k) - sum_i A_i IL_c(x_i(t_k)))^2,
// IL_c the static influence line of channel c for a unit axle load on the
// axle's wheel lines, from the bridge model (one solve per channel, by
// reciprocity). Every record sample is used (no resampling). The result's
// `forces` are the constant weights while each axle is on the span.
// With `table`, the influence lines are the table's (calibrated from a record
// of a known truck, below) instead of the model's.
struct InfluenceLineTable;
IdentificationResult IdentifyStaticWeights(const Config& config, const MeasuredRecord& record,
                                           const InfluenceLineTable* table = nullptr);

// Influence lines calibrated from a record of a known truck (bridge WIM
// practice, after OBrien et al.'s matrix method): the ordinates IL_c(x_j) at
// `intervals` + 1 equally spaced points of the span (IL = 0 at the supports,
// linear in between) minimise
//   sum_k (y_c(t_k) - sum_i W_i IL_c(x_i(t_k)))^2 + mu ||D2 IL_c||^2,
// W_i the configured static axle loads of vehicles[0] and x_i(t) its axle
// positions; mu by generalised cross validation over all channels
// (smoothing against the record's dynamic part and noise). The lines are for
// a unit axle of this vehicle's track on its lateral path: reuse them for
// trucks in the same lane.
struct InfluenceLineTable {
  std::vector<double> x;               // m, 0 .. span
  std::vector<std::string> channels;   // record channel names
  Matrix values;                       // x.size() x channels, response per N of axle load
  double smoothing = 0.0;              // mu / (trace(A^T A) / trace(D2^T D2)), chosen by GCV
};
// `intervals` of about 2 m suit highway trucks: finer lines take up the
// record's dynamic part (axle-force oscillation, bridge vibration) and the
// weights split wrongly; measured on Ma Tau Wai below.
InfluenceLineTable CalibrateInfluenceLines(const Config& config, const MeasuredRecord& record, int intervals);

// Axle kinematics from the record (identification.estimate): the speed, the
// axle spacings and/or the entry time of the (single) vehicle that make the
// static influence-line model fit the record best, in the least-squares
// sense of Moses' method with the axle weights solved for at every trial
// (variable projection). A coarse grid over speed and arrival time, then a
// Nelder-Mead refinement over everything asked for. When the entry time is
// not estimated, the time the front axle reaches the span (x = 0, where an
// axle detector at the joint would see it) is held at its configured value.
// `lateral` (slab-on-girder decks): the vehicle's centre line y from the
// girders' share of the response (the B-WIM lateral position), by a grid and
// golden-section search over the positions that keep its wheels on the deck,
// between two rounds of the kinematics fit; its std dev from the residual's
// profile (the interval where the squared residual stays within one
// residual variance of its minimum, that variance taken from the residual
// itself and widened for its correlation in time, so that model error and
// dynamics widen it as noise would); `warning` when the interval reaches a
// deck edge or other positions fit as well.
struct KinematicsEstimate {
  bool speed = false, spacing = false, entry_time = false;  // what to estimate
  bool lateral = false;
};
struct KinematicsResult {
  double speed = 0.0, entry_time = 0.0;
  std::vector<double> axle_offsets;  // behind the front axle, first 0
  double centreline_y = NAN, centreline_y_std = NAN;  // m, with `lateral`
  std::string warning;  // `lateral` not determined by the record's channels
  double residual_initial = 0.0, residual_final = 0.0;  // weighted residual norms
  int evaluations = 0;
  double seconds = 0.0;
};
// Returns the estimate; `updated` (if given) receives `config` with the
// estimated values substituted (vehicles[0].speed, entry_time, axle_spacing
// or axle_offsets, centreline_y). InputError for more than one vehicle, and
// for `lateral` on a beam.
KinematicsResult EstimateAxleKinematics(const Config& config, const MeasuredRecord& record,
                                        const KinematicsEstimate& what, Config* updated = nullptr);

// Relative percentage error || f_id - f_true || / || f_true || * 100 (RPE).
double RelativePercentageError(const Vector& identified, const Vector& truth);

}  // namespace brvean
