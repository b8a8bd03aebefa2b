// Planning an instrumentation: the accuracy a sensor layout will give
// before the field test (`brvean plan`).
//
// For the config's bridge and each scenario (a vehicle at a speed: the
// config's, or PlanSpec::vehicles x speeds), on roads of the config's
// roughness (ISO 8608 class or PSD), a layout of channels (the
// config's outputs, each with a noise std dev per sample at the logger's
// rate) is scored by the expected errors per axle of
//  - the static weight and the gross weight from Moses' influence-line fit
//    (the estimator of `identify`'s static weights and of `wim`), with the
//    lines exact (the model's, or lines calibrated from a known truck);
//    the expectation is over the noise (closed form: the least-squares
//    covariance) and over the vehicle's dynamic loads and the bridge's
//    dynamic response (the mean over `roads` simulated crossings of the
//    fit's error, which is linear in the record);
//  - the dynamic part of the axle force (force minus its mean over the
//    window the axle is on the span), as a fraction of its RMS: the
//    posterior error of the best linear estimator (the Bayesian Cramer-Rao
//    bound) when the vehicle is known and the road is one more road of the
//    class: the prior is the joint force covariance of the vehicle on
//    `roads` simulated roads (what `identify`'s known-vehicle prior uses);
//  - the realised error of `identify`'s default prior (which knows neither
//    the vehicle nor the road) on `simulated_tests` crossings of the model,
//    for the proposed and the chosen layouts (a small sample: its spread
//    is ~1 / sqrt(2 tests x axles));
//  - for WIM, each axle detector's smallest detectable axle: `threshold`
//    x the noise through the detector's smoothed derivative (sigma ||h||)
//    over the detector's peak for a unit axle at the scenario's speed;
//  - the gross weight's COST 323 accuracy class implied by its expected
//    error (normal errors, mean 0, many vehicles: share within +-delta =
//    erf(delta / (sqrt 2 s)) against the confidence pi0).
// ASSUMPTIONS, labelled in plan.yaml: the model is the bridge (no model
// error; calibrate it first), the noise is white and Gaussian, the axle
// positions and speed are known (as from a known truck or axle detectors),
// the dynamic parts are Gaussian with the simulated roads' covariances.
//
// Search: given candidate channels and a budget, a greedy forward
// selection (the candidate that lowers the criterion most, one at a time)
// followed by exchanges (a chosen channel swapped for an unchosen one while
// that lowers the criterion), the criterion the mean over axles of the
// known-vehicle dynamic error or of the static error.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "brvean/calibration.h"
#include "brvean/config.h"
#include "brvean/errors.h"

namespace brvean {

enum class PlanCriterion { kDynamic, kStatic };

struct PlanSpec {
  std::vector<std::string>
      channels;  // the proposed layout (output names or columns); may be empty with a search
  std::vector<std::string> candidates;  // the search's positions (empty: no search)
  int budget = 0;                       // channels the search chooses (1 .. candidates)
  PlanCriterion criterion = PlanCriterion::kDynamic;
  // Each channel's noise std dev per sample at record_rate_hz: the SI value
  // for its kind (noise_si: "strain", "moment", "deflection", ...), else
  // noise_fraction x the channel's mean |response| over the nominal crossing.
  double noise_fraction = 0.02;
  std::map<std::string, double> noise_si;
  double record_rate_hz = 1000;  // the logger's sampling rate
  double rate_hz = 200;          // the identification's rate (the record block-averaged to it)
  int roads = 8;                 // simulated roads of the class (seeds road.roughness.seed + 1 ..)
  std::vector<double> noise_factors = {0.25, 0.5, 1.0, 2.0, 4.0};  // the noise curve's multiples
  double confidence = 0.95;  // COST 323 pi0 of the gross-weight class
  // `identify` (default spec, at rate_hz) on this many simulated crossings
  // of the model (roads seed + 101 ..) for the proposed and the chosen
  // layouts: the default prior's realised dynamic error (0: none).
  int simulated_tests = 4;
  // WIM axle detectors (channels near the supports; empty: none) and the
  // detector's settings (those of the wim section): each one's smallest axle.
  std::vector<std::string> wim_detectors;
  double wim_smoothing = 0.004, wim_threshold = 8.0;
  int threads = 0;  // 0: all cores
  // Scenarios: each of `vehicles` (empty: the config's vehicles, together)
  // at each of `speeds` (m/s; empty: the vehicle's own), alone on the
  // bridge; layouts are scored by the mean over the scenarios. The noise of
  // a channel given as a fraction is that of the first scenario's response.
  std::vector<VehicleConfig> vehicles;
  std::vector<std::string> vehicle_names;  // labels of `vehicles` (empty: vehicle 1, 2, ..)
  std::vector<double> speeds;
};

struct PlanAxle {
  std::string axle;         // axle:<v>:<a>
  double static_load = 0;   // N
  double static_error = 0;  // expected RMS error of Moses' weight, fraction of the static load
  double dynamic_rms = 0;   // expected RMS of the dynamic part over the crossing (N)
  double dynamic_known_vehicle =
      0;  // expected RMS error of the dynamic part, fraction of dynamic_rms
  // identify's default prior on simulated_tests crossings: its realised RMS
  // error of the dynamic part, the same fraction (NaN: not simulated).
  double dynamic_default_prior = NAN;
};

// One vehicle at one speed.
struct PlanScenario {
  std::string vehicle;  // its label ("config": the config's vehicles)
  double speed = 0;     // m/s (the first vehicle's)
  std::vector<PlanAxle> axles;
  double gross_error = 0;   // expected RMS error of the gross weight, fraction
  std::string gross_class;  // COST 323 class of the gross weight ("E": none met)
  double static_mean = 0,
         dynamic_mean = 0;  // means over axles (static_error, dynamic_known_vehicle)
};

struct PlanLayout {
  std::vector<std::string> channels;
  std::vector<double> noise;  // per channel, SI per sample at record_rate_hz
  double noise_factor = 1.0;
  std::vector<PlanScenario> scenarios;
  // Over the scenarios: the gross error's RMS and its class, the means of
  // static_mean and dynamic_mean, and the search's criterion (one of them).
  double gross_error = 0;
  std::string gross_class;
  double static_mean = 0, dynamic_mean = 0;
  double criterion = 0;
};

struct PlanDetector {
  std::string channel;
  std::string vehicle;  // the scenario's
  double speed = 0;
  double noise = 0;          // SI per sample
  double smallest_axle = 0;  // N: the lightest axle the detector finds at the vehicle's speed
};

struct PlanResult {
  PlanLayout proposed;                  // spec.channels (empty channels when none were given)
  std::vector<PlanLayout> noise_curve;  // the proposed (or chosen) layout at each noise factor
  std::vector<PlanLayout> greedy;       // the search's best layout of 1, 2, .. budget channels
  PlanLayout chosen;                    // after exchanges (empty when no search)
  int exchanges = 0;
  int evaluations = 0;
  std::vector<PlanDetector> detectors;  // spec.wim_detectors, in order
  std::vector<std::string> warnings;
  double seconds = 0;
};

// InputError for a spec that cannot be planned (unknown or duplicated
// channels, accelerations (no static response), rates, a budget beyond the
// candidates, a road that is not a class or PSD, ...); RunError if a
// simulation fails.
void ValidatePlanSpec(const Config& config, const PlanSpec& spec);
PlanResult PlanInstrumentation(const Config& config, const PlanSpec& spec);

// The calibration a layout supports: `calibrate` (spec, factory as for
// Calibrate) on one simulated crossing of the model at the parameters'
// initial values, the layout's channels and noise (seeded draw): each
// parameter's std dev from the noise (the Fisher information at the
// optimum, the residuals' correlation included) and with the
// discretisation error. One crossing: a draw, its spread that of the
// residual's estimated scale (small for long records).
struct PlanCalibrationParameter {
  std::string path;
  double value = 0, std_dev_noise = 0, std_dev = 0;
  bool poorly_determined = false;
};
struct PlanCalibration {
  std::vector<PlanCalibrationParameter> parameters;
  bool converged = false;
  double seconds = 0;
};
PlanCalibration PlanCalibrationCrossing(const ConfigFactory& factory, const CalibrationSpec& spec,
                                        const PlanLayout& layout, double record_rate_hz,
                                        unsigned long long seed = 1);

// The COST 323 gross-weight class whose tolerance an error of RMS
// `relative_error` (fraction) meets with confidence pi0 (normal, mean 0).
std::string ExpectedGrossClass(double relative_error, double confidence);

}  // namespace brvean
