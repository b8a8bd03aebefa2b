// Moving force identification on the benchmark of Law, Chan & Zeng (1997) /
// Pan et al. (2018): simply supported beam, L = 40 m,
// EI = 1.274916e11 N m^2, rho A = 12000 kg/m (f1 = 3.2 Hz), 2% damping, two
// axles 4 m apart at 40 m/s, moments at L/4, L/2, 3L/4 sampled at 200 Hz,
//   f1(t) = 5 kN  [1 + 0.1 sin(10 pi t) + 0.05 sin(40 pi t)],
//   f2(t) = 20 kN [1 - 0.1 sin(10 pi t) + 0.05 sin(50 pi t)],
// noise E_p mean|y| N(0,1). The records come from an independent full-FE
// Newmark integration written here (80 elements, 1 ms steps, Eigen's own
// sparse LDL^T), not from the identification's modal model (40 elements,
// 20 modes + static correction, 5 ms steps).
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "brvean/beam_model.h"
#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/influence.h"
#include "brvean/natural_modes.h"
#include "brvean/synthetic_record.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"
#include "io/csv_table.h"

namespace brvean {
namespace {

constexpr double kL = 40, kEI = 1.274916e11, kRhoA = 12000, kSpeed = 40, kSpacing = 4;
double F1(double t) { return 5e3 * (1 + 0.1 * std::sin(10 * M_PI * t) + 0.05 * std::sin(40 * M_PI * t)); }
double F2(double t) { return 20e3 * (1 - 0.1 * std::sin(10 * M_PI * t) + 0.05 * std::sin(50 * M_PI * t)); }

// Moments at L/4, L/2, 3L/4 under the two moving forces (f1, f2 of the
// benchmark unless given), full FE, average acceleration Newmark, Rayleigh 2%
// on modes 1-2; sampled every 5 ms.
MeasuredRecord BenchmarkRecord(const std::function<double(double)>& front = F1,
                               const std::function<double(double)>& rear = F2, int middle = 0) {
  BeamSpec spec;
  spec.span = kL;
  spec.flexural_rigidity = kEI;
  spec.mass_per_length = kRhoA;
  spec.bottom_fibre = 0.5;
  spec.x_lines = MeshLines(0, kL, 80, {10, 20, 30});
  const BeamModel beam(spec);
  const NaturalModes modes = SolveNaturalModes(beam, 2);
  const RayleighCoefficients ray = RayleighDamping(0.02, modes.omega(0), modes.omega(1));
  const SparseMatrix& k = beam.stiffness();
  const SparseMatrix& m = beam.mass();
  const SparseMatrix c = ray.alpha * m + ray.beta * k;
  const double dt = 0.001, b = 0.25, g = 0.5;
  const SparseMatrix k_eff = k + (1 / (b * dt * dt)) * m + (g / (b * dt)) * c;
  Eigen::SimplicialLDLT<SparseMatrix> solver(k_eff);
  const int n = beam.dof_count();
  Vector d = Vector::Zero(n), v = Vector::Zero(n), a = Vector::Zero(n);
  // `middle` 1: the midspan moment's place taken by the midspan vertical
  // acceleration (Newmark's a, m/s^2); 2: by the dynamic reaction of the
  // support at x = 0 (N).
  const std::vector<ResponseFunctional> outs = {
      beam.section_moment(10),
      middle == 1 ? beam.acceleration(20, 0) : middle == 2 ? beam.support_reaction(0, ray.alpha, ray.beta) : beam.section_moment(20),
      beam.section_moment(30)};
  MeasuredRecord rec;
  rec.file = "(benchmark)";
  rec.channels = {"q1", middle == 1 ? "a_mid" : middle == 2 ? "r0" : "mid", "q3"};
  const int steps = static_cast<int>(std::round((kL + kSpacing) / kSpeed / dt)) + 200;  // + 0.2 s free
  std::vector<std::vector<double>> rows;
  for (int s = 0; s <= steps; ++s) {
    const double t = s * dt;
    Vector f = Vector::Zero(n);
    std::vector<std::pair<LoadSite, double>> loads;
    for (const auto& [x, p] : {std::pair{kSpeed * t, front(t)}, {kSpeed * t - kSpacing, rear(t)}}) {
      if (x <= 0 || x >= kL) continue;
      LoadSite site = beam.vertical_load(x, 0);
      f += p * site.load.dense(n);
      loads.emplace_back(site, p);
    }
    if (s > 0) {
      const Vector rhs = f + m * ((1 / (b * dt * dt)) * d + (1 / (b * dt)) * v + (1 / (2 * b) - 1) * a) +
                         c * ((g / (b * dt)) * d + (g / b - 1) * v + dt / 2 * (g / b - 2) * a);
      const Vector dn = solver.solve(rhs);
      const Vector an = (1 / (b * dt * dt)) * (dn - d) - (1 / (b * dt)) * v - (1 / (2 * b) - 1) * a;
      v += dt * ((1 - g) * a + g * an);
      a = an;
      d = dn;
    }
    if (s % 5 == 0) {
      rec.time.push_back(t);
      std::vector<double> row;
      for (const auto& o : outs) {
        double y = o.evaluate(d) + o.row_velocity.dot(v) + o.row_acceleration.dot(a);
        for (const auto& [site, p] : loads) y += o.load_term(site, p);
        row.push_back(y);
      }
      rows.push_back(row);
    }
  }
  rec.values.resize(static_cast<int>(rows.size()), 3);
  for (size_t r = 0; r < rows.size(); ++r)
    for (int c = 0; c < 3; ++c) rec.values(r, c) = rows[r][c];
  return rec;
}

Config BenchmarkConfig() {
  Config c;
  c.bridge.type = BridgeType::kBeam;
  c.bridge.span = kL;
  c.bridge.flexural_rigidity = kEI;
  c.bridge.mass_per_length = kRhoA;
  c.bridge.mesh_longitudinal = 40;
  c.bridge.damping.ratio = 0.02;
  VehicleConfig v;
  v.model = "moving_force";
  v.speed = kSpeed;
  v.parameters = MovingForceParameters{{0, kSpacing}, {5e3, 20e3}};  // nominal loads; identify does not use them
  c.vehicles = {v};
  c.road.approach = 0;
  c.analysis.method = SolverMethod::kModal;
  c.analysis.modes = 20;
  c.outputs.sections = {{"q1", 10}, {"mid", 20}, {"q3", 30}};
  return c;
}

// RPE of each axle over its samples on the span (or, with `between_gauges`,
// only while the axle is between the L/4 and 3L/4 gauges), against the true
// forces (the benchmark's unless given).
std::pair<double, double> Rpe(const IdentificationResult& r, bool between_gauges = false,
                              const std::function<double(double)>& front = F1,
                              const std::function<double(double)>& rear = F2) {
  double out[2];
  for (int a = 0; a < 2; ++a) {
    std::vector<double> id, truth;
    for (size_t k = 0; k < r.time.size(); ++k) {
      if (std::isnan(r.forces(k, a))) continue;
      const double x = kSpeed * r.time[k] - a * kSpacing;
      if (between_gauges && (x < 10 || x > 30)) continue;
      id.push_back(r.forces(k, a));
      truth.push_back(a == 0 ? front(r.time[k]) : rear(r.time[k]));
    }
    out[a] = RelativePercentageError(Eigen::Map<Vector>(id.data(), id.size()),
                                     Eigen::Map<Vector>(truth.data(), truth.size()));
  }
  return {out[0], out[1]};
}

IdentificationSpec SmoothPrior(double correlation_time = 0.03) {
  IdentificationSpec spec;
  spec.prior = ForcePrior::kSmooth;
  spec.correlation_time = correlation_time;
  return spec;
}

// The target is an RPE of each force <= 3% / 8% / 15% at 1% / 5% /
// 10% noise. The default prior (IdentificationSpec::prior = kAuto) computes
// the smooth prior (difference penalty, GCV), the spectral prior (sparse
// Bayesian learning of a line spectrum shared by the axles, amplitudes in
// proportion to Moses' static weights) and the vehicle prior (a rigid-body
// vehicle on a random road) and keeps the one with the largest evidence
// (hyperparameters integrated out). Measured, mean (max) of four noise seeds:
//   default     front 1.84 (2.56) / 4.63 (5.43) / 7.89 (9.55)%
//               rear  0.54 (0.77) / 2.15 (3.06) / 4.71 (5.67)%
//               (spectral chosen at 1% and 5%, by 83-98 and 5.7-17 nats
//               over the next; at 10% the vehicle prior in 3 seeds of 4 by
//               0.1-6.0 nats, the smooth prior in one by 0.15: the records
//               no longer pay for the lines searched; spectral forced there:
//               front 7.49 (8.38)%, rear 4.07 (5.08)%. Without the vehicle
//               prior among the candidates 10.09 (15.28)% / 5.61 (6.29)% at
//               10%)
//   smooth      front 6.03 (6.32) / 8.42 (10.89) / 10.09 (15.28)%
//   (GCV)       rear  2.86 (2.91) / 4.34 (4.51) / 5.61 (6.29)%
//   tau = 0     front 6.43 / 9.53 / 11.70%
// Why the smooth prior alone cannot: the front axle's dynamic part is 7.9%
// RMS of its static weight (10% at 5 Hz, 5% at 20 Hz); at 1% noise the
// smoothing the noise calls for removes the 20 Hz part (3.5% RMS), and even
// the best weight in hindsight gives 5.1-5.8%; the posterior mean under
// Matern / squared-exponential / Ornstein-Uhlenbeck priors with amplitudes
// and length scales chosen in hindsight per axle is no better (5.2-5.9%,
// computed offline from this A). The spectral prior learns from the records
// that these loads are narrow-band. Asserted: the targets on the mean of
// the seeds for both axles, every seed within 1.25 x the target (measured:
// every seed within the target), the gross
// weight within 2%, the spectral prior chosen at 1% and 5%, the default
// better than the smooth prior for the front axle at every noise level; for
// the smooth prior (offered with GCV / L-curve /
// discrepancy) its regression bounds (front below 7 / 10 / 15%) and that
// mean reversion beats the random walk. Whether the spectral prior only
// suits sinusoidal loads: see BroadbandLoadsEvidencePicksTheSmoothPrior.
TEST(ForceIdentification, BenchmarkRpeAtOneFiveTenPercentNoise) {
  const MeasuredRecord clean = BenchmarkRecord();
  const Config config = BenchmarkConfig();
  for (const auto& [noise, bound] : {std::pair{0.01, 3.0}, {0.05, 8.0}, {0.10, 15.0}}) {
    double mean1 = 0, mean2 = 0, max1 = 0, max2 = 0, smooth1 = 0, smooth2 = 0, walk1 = 0;
    const std::vector<unsigned> seeds = {42, 7, 1, 2};
    for (unsigned seed : seeds) {
      MeasuredRecord rec = clean;
      AddRecordNoise(&rec, noise, seed);
      // Noise level per channel as the user would state it: E_p mean|y|.
      for (int c = 0; c < 3; ++c) rec.noise.push_back(noise * clean.values.col(c).cwiseAbs().mean());
      const IdentificationResult r = IdentifyForces(config, rec, IdentificationSpec{});
      if (noise < 0.07) {
        EXPECT_EQ(r.prior, ForcePrior::kSpectral) << noise << " " << seed;
      }
      const auto [e1, e2] = Rpe(r);
      const auto [g1, g2] = Rpe(r, true);
      std::string lines;
      for (int k = 0; k < r.line_amplitude.rows(); ++k)
        if (r.line_amplitude.row(k).maxCoeff() > 200) lines += " " + std::to_string(r.line_frequency[k]).substr(0, 5);
      std::printf("benchmark noise %2.0f%% seed %2u: RPE axle 1 %.2f%%, axle 2 %.2f%% (between gauges %.2f%%, "
                  "%.2f%%), prior %s (log evidence, hyperparameters integrated: smooth %.2f, spectral %.2f, "
                  "vehicle %.2f); %zu of %d lines kept, > 200 N at%s Hz; noise x %.3f; gross %.1f N\n",
                  100 * noise, seed, e1, e2, g1, g2, ForcePriorName(r.prior), r.criterion_smooth,
                  r.criterion_spectral, r.criterion_vehicle, r.line_frequency.size(), r.lines_searched,
                  lines.c_str(), r.noise_scale, r.gross_weight);
      EXPECT_NEAR(r.gross_weight / 25000, 1.0, 0.02) << noise;
      EXPECT_LT(std::max(e1, e2), 1.25 * bound) << noise << " " << seed;
      mean1 += e1 / seeds.size();
      mean2 += e2 / seeds.size();
      max1 = std::max(max1, e1);
      max2 = std::max(max2, e2);
      const IdentificationResult sm = IdentifyForces(config, rec, SmoothPrior());
      EXPECT_NEAR(sm.gross_weight / 25000, 1.0, 0.02) << noise;
      smooth1 += Rpe(sm).first / seeds.size();
      smooth2 += Rpe(sm).second / seeds.size();
      walk1 += Rpe(IdentifyForces(config, rec, SmoothPrior(0))).first / seeds.size();
    }
    std::printf("benchmark noise %2.0f%%: RPE mean (max) of %zu seeds, default (auto) prior: axle 1 %.2f%% (%.2f%%), axle 2 "
                "%.2f%% (%.2f%%); target %.0f%%; smooth prior: axle 1 %.2f%%, axle 2 %.2f%%, axle 1 with tau = 0 "
                "%.2f%%\n", 100 * noise, seeds.size(), mean1, max1, mean2, max2, bound, smooth1, smooth2, walk1);
    EXPECT_LT(mean1, bound) << noise;
    EXPECT_LT(mean2, bound) << noise;
    EXPECT_LT(mean1, smooth1) << noise;
    EXPECT_LT(smooth1, noise < 0.02 ? 7.0 : noise < 0.07 ? 10.0 : bound) << noise;
    EXPECT_LT(smooth1, walk1) << noise;
  }
}

// Does the spectral prior only suit the benchmark's sinusoids? The same
// bridge, axles and gauges, but dynamic loads that are random processes with
// the spectrum of a two-axle truck: a body-bounce resonance at 3 Hz (20%
// damping) and an axle-hop resonance at 12 Hz (10%), as the response of a
// damped oscillator to white noise, 500 components 0.05-25 Hz with random
// phases (fixed seed), scaled to 8% RMS of the static weight (front 5 kN and
// rear 20 kN; a different phase draw per axle). Not periodic in the window
// and not on the identification's line grid. Measured (mean of 2 noise
// seeds, 1% / 5% noise): spectral prior forced front 6.14 / 8.24%, rear
// 2.80 / 4.34% (with MacKay's updates alone 6.46 / 7.51%, 2.92 / 4.52%);
// smooth prior (GCV) front 4.65 / 6.60%, rear 2.06 / 3.02%; vehicle prior
// forced front 4.86 / 7.13%, rear 2.03 / 3.24%. The maximised evidence
// prefers the spectral prior (by 14-47 nats); with the hyperparameters
// integrated out the line spectrum loses by 24-42 nats in all four cases
// (chosen: the vehicle prior at 1%, by 3.0 nats over the smooth; the smooth
// prior at 5%, by 0.7-2.9 over the vehicle). Asserted:
// the spectral prior never chosen, and the default's RPE of each axle within
// 1.1 x the best of the three priors.
TEST(ForceIdentification, BroadbandLoadsEvidenceLeavesTheLineSpectrum) {
  std::vector<double> nu, amp, phase_front, phase_rear;
  std::mt19937_64 gen(20261215);
  std::uniform_real_distribution<double> uniform(0.0, 2 * M_PI);
  auto oscillator = [](double f, double f0, double zeta) {
    return 1.0 / (std::pow(f0 * f0 - f * f, 2) + std::pow(2 * zeta * f0 * f, 2));
  };
  double var = 0;
  for (int k = 1; k <= 500; ++k) {
    const double f = 0.05 * k;
    nu.push_back(f);
    // the axle-hop peak carries a third of the body-bounce peak's variance
    amp.push_back(std::sqrt(oscillator(f, 3, 0.2) / oscillator(3, 3, 0.2) +
                            0.3 * oscillator(f, 12, 0.1) / oscillator(12, 12, 0.1)));
    phase_front.push_back(uniform(gen));
    phase_rear.push_back(uniform(gen));
    var += 0.5 * amp.back() * amp.back();
  }
  const double norm = 0.08 / std::sqrt(var);
  auto process = [&](const std::vector<double>& phase, double t) {
    double r = 0;
    for (size_t k = 0; k < nu.size(); ++k) r += amp[k] * std::cos(2 * M_PI * nu[k] * t + phase[k]);
    return norm * r;
  };
  const std::function<double(double)> front = [&](double t) { return 5e3 * (1 + process(phase_front, t)); };
  const std::function<double(double)> rear = [&](double t) { return 20e3 * (1 + process(phase_rear, t)); };
  const MeasuredRecord clean = BenchmarkRecord(front, rear);
  const Config config = BenchmarkConfig();
  IdentificationSpec spectral_only;
  spectral_only.prior = ForcePrior::kSpectral;
  for (double noise : {0.01, 0.05}) {
    double au1 = 0, au2 = 0, sp1 = 0, sp2 = 0, sm1 = 0, sm2 = 0, ve1 = 0, ve2 = 0;
    for (unsigned seed : {3u, 4u}) {
      MeasuredRecord rec = clean;
      AddRecordNoise(&rec, noise, seed);
      for (int c = 0; c < 3; ++c) rec.noise.push_back(noise * clean.values.col(c).cwiseAbs().mean());
      const IdentificationResult automatic = IdentifyForces(config, rec, IdentificationSpec{});
      const auto [c1, c2] = Rpe(automatic, false, front, rear);
      const auto [a1, a2] = Rpe(IdentifyForces(config, rec, spectral_only), false, front, rear);
      const auto [b1, b2] = Rpe(IdentifyForces(config, rec, SmoothPrior()), false, front, rear);
      IdentificationSpec vehicle_only;
      vehicle_only.prior = ForcePrior::kVehicle;
      const auto [v1, v2] = Rpe(IdentifyForces(config, rec, vehicle_only), false, front, rear);
      std::printf("broadband loads, noise %2.0f%% seed %u: log evidence smooth %.2f, spectral %.2f; criterion smooth "
                  "%.2f, spectral %.2f, vehicle %.2f -> %s\n", 100 * noise, seed, automatic.evidence_smooth,
                  automatic.evidence_spectral, automatic.criterion_smooth, automatic.criterion_spectral,
                  automatic.criterion_vehicle, ForcePriorName(automatic.prior));
      EXPECT_NE(automatic.prior, ForcePrior::kSpectral) << noise << " " << seed;
      au1 += c1 / 2, au2 += c2 / 2, sp1 += a1 / 2, sp2 += a2 / 2, sm1 += b1 / 2, sm2 += b2 / 2, ve1 += v1 / 2,
          ve2 += v2 / 2;
    }
    std::printf("broadband loads, noise %2.0f%%: RPE auto front %.2f%%, rear %.2f%%; spectral prior front %.2f%%, "
                "rear %.2f%%; smooth prior front %.2f%%, rear %.2f%%; vehicle prior front %.2f%%, rear %.2f%%\n",
                100 * noise, au1, au2, sp1, sp2, sm1, sm2, ve1, ve2);
    EXPECT_LT(au1, 1.1 * std::min({sm1, sp1, ve1})) << noise;
    EXPECT_LT(au2, 1.1 * std::min({sm2, sp2, ve2})) << noise;
  }
}

// The force error of the whole identification, both axles stacked (the
// 20 kN axle dominates it, as it dominates the records).
double TotalRpe(const IdentificationResult& r) {
  std::vector<double> id, truth;
  for (size_t k = 0; k < r.time.size(); ++k)
    for (int a = 0; a < 2; ++a)
      if (!std::isnan(r.forces(k, a))) {
        id.push_back(r.forces(k, a));
        truth.push_back(a == 0 ? F1(r.time[k]) : F2(r.time[k]));
      }
  return RelativePercentageError(Eigen::Map<Vector>(id.data(), id.size()),
                                 Eigen::Map<Vector>(truth.data(), truth.size()));
}

// GCV and the discrepancy principle pick weights within a decade of the
// weight that minimises the true force error (scanned every half decade
// from 0.1 to 3e3; a quarter-decade scan measured the optimum at 0..1.75,
// the same to within the half-decade step), at 1, 5 and 10% noise and two
// noise seeds; measured (log10 of the weights): GCV within 0.35 decades,
// discrepancy within 0.9 (it errs high). The error is flat near its minimum
// (within 10% of it over 1-2 decades), so "within a decade" is what the data
// can tell. The L-curve corner (maximum curvature, Hansen) is printed and
// asserted only at 1% and 5% noise, within two decades (measured 0.4-1.3):
// on this problem the curve is nearly vertical (the residual grows by a
// factor 1.6 while the seminorm falls six decades) and has no horizontal
// branch (the seminorm falls towards zero as the forces become constant); at
// 10% noise its largest curvature sits where the residual leaves its floor
// (~4e-5 for seed 2, useless). Users are pointed to GCV (the default) or the
// discrepancy principle in the docs.
// An accelerometer and a bearing load cell as channels of identify (issue
// 16): the benchmark with the midspan moment replaced by a midspan
// accelerometer, or by the dynamic reaction of the support at x = 0, records
// from the independent full-FE integration (80 elements, 1 ms),
// identification on the modal model (40 elements, 20 modes, 5 ms). The
// operator reads the modal velocities and accelerations of the same
// oscillators (the truncated modes' quasi-static part has none) and, for the
// reaction, the load's direct share at the support. Measured at 1% noise
// (seed 42): accelerometer: its fit 1.7% RPE of its record, forces front
// 2.8%, rear 1.35%, gross -0.02%; reaction: fit 0.8%, front 1.4%, rear
// 0.33%, gross -0.004%. Asserted: the channel's fit within 4% (the
// operator must predict it, not just tolerate it), the forces within 5% /
// 3%, the gross weight within 2%; and a record of accelerometers alone is
// refused with a clear message (nothing to weigh the axles with).
TEST(ForceIdentification, AccelerometerAndReactionChannels) {
  for (int middle : {1, 2}) {
    const MeasuredRecord clean = BenchmarkRecord(F1, F2, middle);
    Config config = BenchmarkConfig();
    config.outputs.sections = {{"q1", 10}, {"q3", 30}};
    if (middle == 1) config.outputs.accelerations = {{"a_mid", 20, 0}};
    else config.outputs.reactions = {{"r0", 0}};
    MeasuredRecord rec = clean;
    AddRecordNoise(&rec, 0.01, 42);
    for (int c = 0; c < 3; ++c) rec.noise.push_back(0.01 * clean.values.col(c).cwiseAbs().mean());
    const IdentificationResult r = IdentifyForces(config, rec, IdentificationSpec{});
    const Vector fit = r.fit.col(1), measured = r.measured.col(1);
    const double fit_rpe = 100 * (fit - measured).norm() / measured.norm();
    const auto [e1, e2] = Rpe(r);
    std::printf("%s channel: fit RPE %.2f%%, forces RPE front %.2f%%, rear %.2f%%, gross %.1f N, prior %s\n",
                middle == 1 ? "accelerometer" : "reaction", fit_rpe, e1, e2, r.gross_weight,
                r.prior == ForcePrior::kSpectral ? "spectral" : "smooth");
    EXPECT_LT(fit_rpe, 4.0) << middle;
    EXPECT_LT(e1, 5.0) << middle;
    EXPECT_LT(e2, 3.0) << middle;
    EXPECT_NEAR(r.gross_weight / 25000, 1.0, 0.02) << middle;
    if (middle != 1) continue;
    MeasuredRecord only = rec;
    only.channels = {"a_mid"};
    only.values = rec.values.col(1);
    only.noise = {rec.noise[1]};
    try {
      IdentifyForces(config, only, IdentificationSpec{});
      ADD_FAILURE() << "accelerometers alone must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("static response"), std::string::npos) << e.what();
    }
  }
}

TEST(ForceIdentification, GcvDiscrepancyAndLcurveNearErrorOptimalWeight) {
  const MeasuredRecord clean = BenchmarkRecord();
  const Config config = BenchmarkConfig();
  for (unsigned seed : {7u, 2u})
    for (double noise : {0.01, 0.05, 0.10}) {
      MeasuredRecord rec = clean;
      AddRecordNoise(&rec, noise, seed);
      for (int c = 0; c < 3; ++c) rec.noise.push_back(noise * clean.values.col(c).cwiseAbs().mean());
      IdentificationSpec spec = SmoothPrior();
      const double gcv = IdentifyForces(config, rec, spec).lambda;
      spec.rule = WeightRule::kDiscrepancy;
      const double discrepancy = IdentifyForces(config, rec, spec).lambda;
      spec.rule = WeightRule::kLcurve;
      const double lcurve = IdentifyForces(config, rec, spec).lambda;
      double best = 0, best_error = 1e30;
      spec.rule = WeightRule::kGiven;
      for (double e = -1; e <= 3.51; e += 0.5) {  // half-decade grid (the assertions allow a decade)
        spec.weight = std::pow(10.0, e);
        const double err = TotalRpe(IdentifyForces(config, rec, spec));
        if (err < best_error) best_error = err, best = spec.weight;
      }
      std::printf("noise %2.0f%% seed %u: weights error-optimal %.3g (RPE %.2f%%), GCV %.3g, discrepancy %.3g, "
                  "L-curve %.3g\n", 100 * noise, seed, best, best_error, gcv, discrepancy, lcurve);
      EXPECT_LT(std::abs(std::log10(gcv / best)), 1.0) << noise << " " << seed;
      EXPECT_LT(std::abs(std::log10(discrepancy / best)), 1.0) << noise << " " << seed;
      if (noise < 0.07) {
        EXPECT_LT(std::abs(std::log10(lcurve / best)), 2.0) << noise << " " << seed;
      }
    }
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// Ma Tau Wai, the 7-channel Test 3 record (2% noise, made on an 84 x 30 mesh
// by the full-FE coupled model with the hysteretic truck), identified with
// the calibrated bridge on 56 x 20 modal: static axle weights within 3% of the
// weighbridge values 6520 / 8860 kg (truth.yaml), and the identified dynamic
// forces follow the generating run's axle forces (RPE, correlation).
TEST(ForceIdentification, MaTauWaiTest3AxleWeightsAndDynamicForces) {
  const ConfigDocument doc =
      LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_identify.yaml");
  const IdentificationSetup s = LoadIdentification(doc);
  const IdentificationResult r = IdentifyForces(s.config, s.record, s.spec);
  ASSERT_EQ(r.static_weights.size(), 2u);
  EXPECT_NEAR(r.static_weights[0] / (6520 * kGravity), 1.0, 0.03);
  EXPECT_NEAR(r.static_weights[1] / (8860 * kGravity), 1.0, 0.03);
  const CsvTable truth = ReadCsv(std::string(BRVEAN_SOURCE_DIR) + "/datasets/ma_tau_wai/test3_true_wheel_forces.csv");
  const int ct = truth.require_column("time");
  for (int a = 0; a < 2; ++a) {
    const int col = truth.require_column("axle:0:" + std::to_string(a + 1));
    std::vector<double> id, tr;
    for (size_t k = 0; k < r.time.size(); ++k) {
      if (std::isnan(r.forces(k, a))) continue;
      double sum = 0;
      int n = 0;  // the truth averaged over the identification sample (5 ms)
      for (Eigen::Index i = 0; i < truth.values.rows(); ++i)
        if (std::abs(truth.values(i, ct) - r.time[k]) <= 0.0025 + 1e-9) {
          sum += truth.values(i, col);
          ++n;
        }
      id.push_back(r.forces(k, a));
      tr.push_back(sum / n);
    }
    const Eigen::Map<Vector> vi(id.data(), id.size()), vt(tr.data(), tr.size());
    const double rpe = RelativePercentageError(vi, vt);
    const Vector di = vi.array() - vi.mean(), dtr = vt.array() - vt.mean();
    const double corr = di.dot(dtr) / (di.norm() * dtr.norm());
    std::printf("Ma Tau Wai axle %d: static %.1f kg (true %.0f), RPE %.2f%%, correlation of dynamic parts %.3f\n",
                a + 1, r.static_weights[a] / kGravity, a == 0 ? 6520.0 : 8860.0, rpe, corr);
    EXPECT_LT(rpe, 5.0);
    EXPECT_GT(corr, 0.8);
  }
  std::printf("Ma Tau Wai identification: %d unknowns, %d equations, %.2f s\n", r.unknowns, r.equations, r.seconds);
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// Speed and spacing from the record (identification.estimate) on the Test 3
// record (finer mesh, full method, 0.5 ms step, 2% noise; truth 8.0 m/s and
// 4.6 m): the config starts 15% fast and 13% short. With the time the front
// axle reaches the span known (an axle detector at the joint: here implied by
// entry_time 0.3261 s at the wrong speed 9.2 m/s, i.e. 2.5 s as in the
// record), speed and spacing are well determined: measured 7.996 m/s and
// 4.66 m; we require 0.5% and 3%, and Moses' weights within 3% then. With the
// arrival time free too, the seven gauges of one cross-section confound speed,
// spacing and timing: measured 8.10 m/s and 5.0 m; we require only 3% on the
// speed, and that the fit improved.
TEST(ForceIdentification, EstimatesSpeedAndSpacingFromTheRecord) {
  ConfigDocument doc = LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_identify.yaml");
  for (const char* set : {"vehicles[0].speed=9.2", "vehicles[0].axle_spacing=4.0", "vehicles[0].entry_time=0.3261"})
    ApplyOverride(&doc, set);
  const IdentificationSetup s = LoadIdentification(doc);
  Config updated;
  KinematicsEstimate what;
  what.speed = what.spacing = true;
  const KinematicsResult k = EstimateAxleKinematics(s.config, s.record, what, &updated);
  EXPECT_NEAR(k.speed / 8.0, 1.0, 0.005);
  ASSERT_EQ(k.axle_offsets.size(), 2u);
  EXPECT_NEAR(k.axle_offsets[1] / 4.6, 1.0, 0.03);
  EXPECT_LT(k.residual_final, 0.6 * k.residual_initial);
  EXPECT_DOUBLE_EQ(updated.vehicles[0].speed, k.speed);
  EXPECT_DOUBLE_EQ(updated.vehicles[0].get<RigidTruckParameters>()->axle_offsets[1], k.axle_offsets[1]);
  const IdentificationResult w = IdentifyStaticWeights(updated, s.record);
  EXPECT_NEAR(w.static_weights[0] / (6520 * kGravity), 1.0, 0.03);
  EXPECT_NEAR(w.static_weights[1] / (8860 * kGravity), 1.0, 0.03);
  std::printf("estimate (arrival known): speed %.4f m/s, spacing %.3f m, weights %.1f / %.1f kg\n", k.speed,
              k.axle_offsets[1], w.static_weights[0] / kGravity, w.static_weights[1] / kGravity);

  what.entry_time = true;
  const KinematicsResult all = EstimateAxleKinematics(s.config, s.record, what);
  EXPECT_NEAR(all.speed / 8.0, 1.0, 0.03);
  EXPECT_LT(all.residual_final, 0.6 * all.residual_initial);
  std::printf("estimate (all free): speed %.4f m/s, spacing %.3f m, entry %.4f s\n", all.speed, all.axle_offsets[1],
              all.entry_time);
}

// Moses with influence lines calibrated from a record of a known truck
// (bridge WIM practice) instead of the model's. Calibration record: Test 3
// (the control vehicle 6520 / 8860 kg at 8 m/s, dynamic axle forces on a
// rough road, 84 x 30 full FE, 2% noise). The identification model is made
// 10.6% too flexible (girder E 3.8e10 instead of the true 4.25e10), as an
// uncalibrated model would be. Application record: another truck, 5000 /
// 11000 kg at 10 m/s on a smooth deck, simulated on a 42 x 15 full-FE mesh
// with the true bridge. Expected: the model's influence lines give weights
// ~10% low (strain ~ 1/E: measured -9.9% / -9.0%); the calibrated lines do
// not depend on E at all and recover the weights (measured +0.35% / -0.17%,
// gross -0.00%); we require 3% per axle and 1% gross, and that the model's
// lines are off by more than 5% (so the test can tell the two apart).
TEST(ForceIdentification, MosesWithInfluenceLinesCalibratedFromAKnownTruck) {
  ConfigDocument doc = LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_identify.yaml");
  for (const char* set : {"identification.method=moses", "identification.influence_lines=calibrate",
                          "bridge.girders.youngs_modulus=3.8e10"})
    ApplyOverride(&doc, set);
  const IdentificationSetup s = LoadIdentification(doc);
  EXPECT_EQ(s.influence_line_intervals, 14);  // ~2 m on the 28 m span
  const InfluenceLineTable table = CalibrateInfluenceLines(s.config, s.record, s.influence_line_intervals);
  ASSERT_EQ(table.x.size(), 15u);
  // The other truck, on the true bridge and a finer mesh.
  const Config truth = LoadConfig(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml",
                                  {"vehicles[0].axle_mass=[5000,11000]", "vehicles[0].unsprung_mass=500",
                                   "vehicles[0].speed=10", "road.roughness.model=none", "bridge.mesh.longitudinal=42",
                                   "bridge.mesh.transverse=15", "bridge.girders.youngs_modulus=4.25e10",
                                   "bridge.girders.torsion_ratio=0.14", "analysis.method=full"});
  const SimulationResult run = Simulate(truth);
  MeasuredRecord rec;
  rec.file = "(truck B)";
  rec.channels = s.record.channels;
  rec.time = run.time;
  rec.values.resize(static_cast<int>(run.time.size()), static_cast<int>(rec.channels.size()));
  for (size_t c = 0; c < rec.channels.size(); ++c) {
    int col = -1;
    for (size_t o = 0; o < run.output_columns.size(); ++o)
      if (run.output_columns[o] == "strain:" + rec.channels[c]) col = static_cast<int>(o);
    ASSERT_GE(col, 0) << rec.channels[c];
    rec.values.col(c) = run.outputs.col(col);
  }
  Config id_config = s.config;
  id_config.vehicles[0].speed = 10;
  const IdentificationResult model = IdentifyStaticWeights(id_config, rec);
  const IdentificationResult calibrated = IdentifyStaticWeights(id_config, rec, &table);
  const double w1 = 5000 * kGravity, w2 = 11000 * kGravity;
  std::printf("truck B with model lines (E 10.6%% low): %+.2f%% / %+.2f%%; calibrated lines: %+.2f%% / %+.2f%%, "
              "gross %+.2f%%\n",
              100 * (model.static_weights[0] / w1 - 1), 100 * (model.static_weights[1] / w2 - 1),
              100 * (calibrated.static_weights[0] / w1 - 1), 100 * (calibrated.static_weights[1] / w2 - 1),
              100 * (calibrated.gross_weight / (w1 + w2) - 1));
  EXPECT_NEAR(calibrated.static_weights[0] / w1, 1.0, 0.03);
  EXPECT_NEAR(calibrated.static_weights[1] / w2, 1.0, 0.03);
  EXPECT_NEAR(calibrated.gross_weight / (w1 + w2), 1.0, 0.01);
  EXPECT_LT(model.gross_weight / (w1 + w2), 0.95);
}

// Bridge weigh-in-motion (Moses 1979) on Ma Tau Wai: records of 2-, 3- and
// 5-axle trucks (constant axle loads at 15 m/s, smooth deck) made by the
// coupled full-FE model on a 42 x 15 mesh at 1 ms; weights from static
// influence lines of the default 28 x 10 model. Noise-free: gross within 2%,
// each axle within 5%. Then a COST 323 style table over 20 noisy records (2%).
TEST(ForceIdentification, MosesTwoThreeFiveAxleTrucks) {
  const std::string file = std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai.yaml";
  struct Truck {
    std::vector<double> offsets, loads;
  };
  const std::vector<Truck> trucks = {{{0, 4.6}, {64e3, 87e3}},
                                     {{0, 4.0, 5.3}, {60e3, 80e3, 80e3}},
                                     {{0, 3.2, 4.5, 11.0, 12.3}, {55e3, 85e3, 85e3, 70e3, 70e3}}};
  const std::vector<std::string> channels = {"ch1", "ch2", "ch3", "ch4", "ch5", "ch6", "ch7"};
  for (const Truck& t : trucks) {
    Config c = LoadConfig(file, {"road.roughness.model=none", "vehicles[0].speed=15"});
    VehicleConfig v;
    v.model = "moving_force";
    v.speed = 15;
    v.centreline_y = 2.648;
    v.parameters = MovingForceParameters{t.offsets, t.loads, 2.0};
    c.vehicles = {v};
    c.analysis.free_vibration = 0.3;
    Config fine = c;
    fine.bridge.mesh_longitudinal = 42;
    fine.bridge.mesh_transverse = 15;
    const MeasuredRecord clean = MakeSyntheticRecord(Simulate(fine), channels, 500, 0.0, 1);
    const IdentificationResult r = IdentifyStaticWeights(c, clean);
    double gross = 0;
    for (double l : t.loads) gross += l;
    std::printf("Moses %zu axles noise-free: gross error %+.2f%%, axles", t.loads.size(), 100 * (r.gross_weight / gross - 1));
    for (size_t a = 0; a < t.loads.size(); ++a) {
      std::printf(" %+.2f%%", 100 * (r.static_weights[a] / t.loads[a] - 1));
      EXPECT_NEAR(r.static_weights[a] / t.loads[a], 1.0, 0.05) << t.loads.size() << " axles, axle " << a + 1;
    }
    std::printf("\n");
    EXPECT_NEAR(r.gross_weight / gross, 1.0, 0.02) << t.loads.size() << " axles";
    if (t.loads.size() != 3) continue;
    // COST 323 table: 20 records with 2% noise (different seeds).
    std::vector<std::vector<double>> errors(t.loads.size() + 1);
    for (int seed = 1; seed <= 20; ++seed) {
      MeasuredRecord rec = clean;
      AddRecordNoise(&rec, 0.02, 1000 + seed);
      const IdentificationResult n = IdentifyStaticWeights(c, rec);
      for (size_t a = 0; a < t.loads.size(); ++a) errors[a].push_back(100 * (n.static_weights[a] / t.loads[a] - 1));
      errors.back().push_back(100 * (n.gross_weight / gross - 1));
    }
    for (size_t a = 0; a <= t.loads.size(); ++a) {
      double mean = 0, sd = 0;
      for (double e : errors[a]) mean += e / 20;
      for (double e : errors[a]) sd += (e - mean) * (e - mean) / 19;
      sd = std::sqrt(sd);
      const bool gross_row = a == t.loads.size();
      const double limit = gross_row ? 5.0 : 8.0;  // COST 323 class A(5): gross 5%, single axle 8%
      std::printf("COST 323 (3 axles, 2%% noise, 20 records) %-7s mean %+.2f%% sd %.2f%%  |mean|+2sd %.2f%% (A(5) limit %.0f%%)\n",
                  gross_row ? "gross" : ("axle " + std::to_string(a + 1)).c_str(), mean, sd, std::abs(mean) + 2 * sd, limit);
      EXPECT_LT(std::abs(mean) + 2 * sd, limit);
    }
  }
}

}  // namespace
}  // namespace brvean
