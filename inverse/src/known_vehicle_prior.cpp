// The known-vehicle prior (ForcePrior::kKnownVehicle, force_identification.h):
// the vehicle is known, the road is not. The config's vehicle crosses the
// config's bridge on `roads` other roads of the config's roughness (seeds
// road.roughness.seed + 1 ..., the identification's own model), and its axle
// forces, block-averaged to the identification grid, give the dynamic
// loads' joint auto- and cross-covariances at every lag (biased estimates,
// each run's means removed, averaged over the runs), each axle's mean free:
//   f ~ N(0, s^2 C / beta),  W (y - A f) ~ N(0, I / beta),
// s the dynamic loads' scale relative to the simulated roads' (the road's
// roughness is unknown) and beta the noise precision scale. beta at its
// maximum for each s (closed form), s at the maximum of the profile
//   log p(s) = -(m / 2) log E(s) - sum_i log(1 + s^2 lam_i) / 2,
//   E(s) = ||W y||^2 - sum_i s^2 c_i^2 / (1 + s^2 lam_i),
// lam_i, c_i the spectrum of L^T N L and the coordinates of L^T b in its
// eigenvectors (C = L L^T), over s in [0.01, 100]; the forces the posterior
// mean s^2 L (I + s^2 L^T N L)^-1 L^T b. The prior is what the bound of
// identification_bound.cpp (kJointAxles) uses with the truth's own
// statistics; from other roads it is an estimator one can run (measured in
// docs/identification.md).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/thread_pool.h"
#include "brvean/validation.h"
#include "identification.h"

namespace brvean::identification {

namespace {

class KnownVehiclePrior : public Prior {
 public:
  KnownVehiclePrior(Matrix covariance, int roads, std::string road_class)
      : c_(std::move(covariance)), roads_(roads), class_(std::move(road_class)) {}
  ForcePrior kind() const override { return ForcePrior::kKnownVehicle; }
  double criterion(const IdentificationResult& res) const override {
    return res.evidence_known_vehicle;
  }
  // Another class's candidate: its evidence joins the list (class order).
  void copy_evidence(const IdentificationResult& from, IdentificationResult* to) const override {
    auto& list = to->known_vehicle_class_evidence;
    list.insert(list.end(), from.known_vehicle_class_evidence.begin(),
                from.known_vehicle_class_evidence.end());
    std::sort(list.begin(), list.end());
  }
  Vector solve(const NormalEquations& ne, IdentificationResult* res) const override;

 private:
  Matrix c_;
  int roads_;
  std::string class_;
};

// The posterior covariance P = (s^2 / beta) L H^-1 L^T, H = I + s^2 L^T N L
// = R R^T, per axle block by X = R^-1 L^T (P_aa = (s^2 / beta) X_a^T X_a):
// each axle's static weight (its window's mean) std dev sqrt(1^T P_aa 1) / len
// and its dynamic part's expected error as a fraction of the dynamic part's
// expected RMS, sqrt(e2 / (rms(d_hat)^2 + e2)), e2 = (tr P_aa - 1^T P_aa 1 /
// len) / len (E ||d||^2 = ||d_hat||^2 + E ||d - d_hat||^2 under the
// posterior) - under the prior's assumptions (Gaussian forces with the
// simulated roads' covariances at the fitted scale).
void ExpectedErrors(const Matrix& l, const Eigen::LLT<Matrix>& hl, double scale,
                    const std::vector<AxleBlock>& blocks, const Vector& f,
                    IdentificationResult* res) {
  const Matrix x = hl.matrixL().solve(l.transpose());
  res->static_weight_std.clear();
  res->dynamic_error_expected.clear();
  for (const AxleBlock& b : blocks) {
    const Matrix p =
        scale * (x.middleCols(b.column, b.length).transpose() * x.middleCols(b.column, b.length));
    const double len = b.length, ones = p.sum();
    res->static_weight_std.push_back(std::sqrt(std::max(0.0, ones)) / len);
    const double e2 = std::max(0.0, p.trace() - ones / len) / len;
    const Vector fa = f.segment(b.column, b.length);
    const double rms2 = (fa.array() - fa.mean()).square().sum() / len;
    res->dynamic_error_expected.push_back(rms2 + e2 > 0 ? std::sqrt(e2 / (rms2 + e2)) : NAN);
  }
}

Vector KnownVehiclePrior::solve(const NormalEquations& ne, IdentificationResult* res) const {
  const int n = static_cast<int>(ne.rhs.size());
  // C = L L^T; a simulated covariance can be singular to round-off (a
  // smooth process on a fine grid): then the least jitter of its diagonal
  // that lets the Cholesky through.
  Eigen::LLT<Matrix> llt(c_);
  for (double jitter : {1e-12, 1e-10, 1e-8, 1e-6}) {
    if (llt.info() == Eigen::Success) break;
    Matrix c = c_;
    c.diagonal().array() += jitter * c_.diagonal().maxCoeff();
    llt.compute(c);
  }
  if (llt.info() != Eigen::Success)
    throw RunError("known-vehicle prior: the simulated covariance is not positive definite");
  const Matrix l = llt.matrixL();
  const Matrix m = l.transpose() * ne.normal.selfadjointView<Eigen::Lower>() * l;  // L^T N L
  const Vector u = l.transpose() * ne.rhs;
  Vector lam, coord;
  BlockDiagonal identity{{0}, {Matrix::Identity(n, n)}};
  GeneralisedSpectrum(0.5 * (m + m.transpose()), identity, u, &lam, &coord);
  const double neq = ne.equations;
  auto profile = [&](double log_s, double* e_out) {
    const double s2 = std::exp(2 * log_s);
    double e = ne.wy2, logdet = 0;
    for (int i = 0; i < n; ++i) {
      const double l_i = std::max(0.0, lam(i));
      e -= s2 * coord(i) * coord(i) / (1 + s2 * l_i);
      logdet += std::log1p(s2 * l_i);
    }
    if (e_out) *e_out = e;
    return e > 0 ? -0.5 * neq * std::log(e) - 0.5 * logdet : -INFINITY;
  };
  // The scale: a grid in log s, then golden sections about its best point.
  constexpr double kLo = -4.605170185988091, kHi = 4.605170185988091;  // log 0.01, log 100
  constexpr int kGrid = 41;
  int best = 0;
  double best_grid = -INFINITY;
  for (int g = 0; g < kGrid; ++g) {
    const double v = profile(kLo + (kHi - kLo) * g / (kGrid - 1), nullptr);
    if (v > best_grid) best = g, best_grid = v;
  }
  double a = kLo + (kHi - kLo) * std::max(0, best - 1) / (kGrid - 1);
  double b = kLo + (kHi - kLo) * std::min(kGrid - 1, best + 1) / (kGrid - 1);
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 60 && b - a > 1e-8; ++it) {
    const double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
    if (profile(x1, nullptr) >= profile(x2, nullptr))
      b = x2;
    else
      a = x1;
  }
  const double log_s = 0.5 * (a + b);
  double e = 0;
  const double best_value = profile(log_s, &e);
  if (!std::isfinite(best_value))
    throw RunError("known-vehicle prior: the evidence has no maximum in the scale");
  const double s2 = std::exp(2 * log_s),
               beta = neq / e;  // the means are in the prior, not integrated out
  // The posterior mean s^2 L (I + s^2 M)^-1 u.
  Matrix h = s2 * m;
  h.diagonal().array() += 1.0;
  const Eigen::LLT<Matrix> hl(h.selfadjointView<Eigen::Lower>());
  if (hl.info() != Eigen::Success)
    throw RunError("known-vehicle prior: the posterior precision is not positive definite");
  const Vector f = s2 * (l * hl.solve(u));
  res->prior = ForcePrior::kKnownVehicle;
  res->known_vehicle_roads = roads_;
  res->known_vehicle_scale = std::sqrt(s2);
  res->noise_scale = 1 / std::sqrt(beta);
  res->evidence_known_vehicle = best_value;
  res->known_vehicle_class = class_;
  if (log_s < kLo + 1e-3 || log_s > kHi - 1e-3) {
    const std::string what =
        std::string("known-vehicle prior: the dynamic scale is at ") +
        (log_s < 0 ? "the lower" : "the upper") +
        " end of its range (0.01 - 100 x the simulated roads'): the vehicle or the road class "
        "is not the record's, or its noise is far from the stated";
    AddWarning(res, what);
  }
  res->known_vehicle_class_evidence = {{class_, best_value}};
  ExpectedErrors(l, hl, s2 / beta, ne.blocks, f, res);
  const Vector r = ne.normal.selfadjointView<Eigen::Lower>() * f;
  res->residual_norm = std::sqrt(std::max(0.0, ne.wy2 - 2 * f.dot(ne.rhs) + f.dot(r)));
  res->solution_norm = f.norm();
  return f;
}

}  // namespace

int RunAxleColumn(const SimulationResult& run, const AxleWindow& ax) {
  const std::string name = "axle:" + std::to_string(ax.vehicle) + ":" + std::to_string(ax.number);
  for (size_t c = 0; c < run.axle_columns.size(); ++c)
    if (run.axle_columns[c] == name) return static_cast<int>(c);
  throw InternalError("the run has no axle column " + name);
}

Matrix JointForceCovariance(const std::vector<const SimulationResult*>& runs,
                            const std::vector<AxleWindow>& axles, const std::vector<double>& time,
                            double dt, int unknowns) {
  const int nt = static_cast<int>(time.size()), na = static_cast<int>(axles.size());
  // Each run's block-averaged forces on the grid (where the run has them),
  // their means removed; c_ab(tau) for tau = -(nt-1) .. nt-1 at index tau +
  // nt - 1, averaged over the runs.
  std::vector<Vector> lagged(na * na, Vector::Zero(2 * nt - 1));
  std::vector<double> wide(na, 0.0);
  for (const SimulationResult* run_ptr : runs) {
    const SimulationResult& run = *run_ptr;
    std::vector<Vector> g(na, Vector::Zero(nt));
    int covered = nt;
    for (int a = 0; a < na; ++a) {
      const int col = RunAxleColumn(run, axles[a]);
      size_t from = 0;
      int count = 0;
      for (int k = 0; k < nt; ++k) {
        const double v = TruthBlockMean(run, col, time[k] - dt / 2, time[k] + dt / 2, &from);
        if (!std::isfinite(v)) break;
        g[a](k) = v;
        ++count;
        wide[a] = std::max(wide[a], 10 * std::abs(v));
      }
      covered = std::min(covered, count);
    }
    if (covered < 2)
      throw RunError("joint force covariance: a run does not cover the record's first samples");
    for (int a = 0; a < na; ++a) {
      g[a].tail(nt - covered).setZero();
      g[a].head(covered).array() -= g[a].head(covered).mean();
    }
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < na; ++b)
        for (int tau = -(covered - 1); tau < covered; ++tau) {
          const int k0 = std::max(0, -tau), k1 = std::min(covered, covered - tau);
          lagged[a * na + b](tau + nt - 1) +=
              g[a].segment(k0 + tau, k1 - k0).dot(g[b].segment(k0, k1 - k0)) / covered /
              runs.size();
        }
  }
  Matrix cov(unknowns, unknowns);
  for (int a = 0; a < na; ++a)
    for (int b = 0; b < na; ++b) {
      const AxleWindow &wa = axles[a], &wb = axles[b];
      for (int j = 0; j < wb.length(); ++j)
        for (int i = 0; i < wa.length(); ++i)
          cov(wa.column + i, wb.column + j) =
              lagged[a * na + b]((wa.first + i) - (wb.first + j) + nt - 1) +
              (a == b ? wide[a] * wide[a] : 0.0);
    }
  return cov;
}

void CheckKnownVehicle(const Config& config, int roads, const std::vector<std::string>& classes,
                       const std::string& who) {
  if (roads < 1 || roads > 64)
    throw InputError("IdentificationSpec::known_vehicle_roads (" + std::to_string(roads) +
                     ") must be 1 - 64");
  const RoughnessModel model = config.road.roughness.model;
  for (size_t k = 0; k < classes.size(); ++k) {
    const std::string& c = classes[k];
    if (c.size() != 1 || c[0] < 'A' || c[0] > 'H')
      throw InputError("IdentificationSpec::known_vehicle_classes: '" + c +
                       "' is not an ISO 8608 class (A - H)");
    if (std::find(classes.begin(), classes.begin() + k, c) != classes.begin() + k)
      throw InputError("IdentificationSpec::known_vehicle_classes: class " + c + " is given twice");
  }
  if (!classes.empty() && model != RoughnessModel::kIso8608)
    throw InputError(
        config.source_file +
        ": road.roughness: the known-vehicle prior's road classes are ISO 8608's: give model "
        "iso8608 (the classes' roads share its seed, tyre patch and random_level)");
  if (model != RoughnessModel::kIso8608 && model != RoughnessModel::kPsd)
    throw InputError(config.source_file +
                     ": road.roughness: " + who + " simulates the vehicle on other "
                     "roads of this roughness: give model iso8608 or psd (the class or PSD the "
                     "road is thought to have)");
  for (const VehicleConfig& v : config.vehicles)
    if (v.model == "moving_force")
      throw InputError(config.source_file +
                       ": vehicles: " + who + " needs the vehicle's dynamics (a "
                       "moving_force vehicle has none): give its masses, springs and tyres");
}

Matrix KnownVehicleCovariance(const Config& config, const PreparedBridge& prepared,
                              const std::vector<AxleWindow>& axles, const std::vector<double>& time,
                              double dt, int unknowns, int roads) {
  CheckKnownVehicle(config, roads);
  // The runs, on the threads (each its own seed: the same numbers for any
  // thread count).
  std::vector<SimulationResult> runs(roads);
  ParallelFor(roads, HardwareThreads(), [&](size_t k) {
    Config c = config;
    c.road.roughness.seed = config.road.roughness.seed + 1 + static_cast<long>(k);
    runs[k] = Simulate(c, &prepared);
  });
  std::vector<const SimulationResult*> pointers;
  for (const SimulationResult& run : runs) pointers.push_back(&run);
  return JointForceCovariance(pointers, axles, time, dt, unknowns);
}

std::unique_ptr<Prior> MakeKnownVehiclePrior(Matrix covariance, int roads, std::string road_class) {
  return std::make_unique<KnownVehiclePrior>(std::move(covariance), roads, std::move(road_class));
}

std::vector<std::unique_ptr<Prior>> KnownVehiclePriors(const Config& config,
                                                       const PreparedBridge& prepared,
                                                       const std::vector<AxleWindow>& axles,
                                                       const std::vector<double>& time, double dt,
                                                       int unknowns, int roads,
                                                       const std::vector<std::string>& classes) {
  std::vector<std::unique_ptr<Prior>>
      priors;  // the classes checked by IdentifyForces, before any work
  const bool iso = config.road.roughness.model == RoughnessModel::kIso8608;
  if (classes.empty()) {
    const std::string stated =
        iso && !config.road.roughness.gd0 ? config.road.roughness.iso_class : "";
    priors.push_back(MakeKnownVehiclePrior(
        KnownVehicleCovariance(config, prepared, axles, time, dt, unknowns, roads), roads, stated));
    return priors;
  }
  for (const std::string& c : classes) {
    Config at = config;
    at.road.roughness.iso_class = c;
    at.road.roughness.gd0.reset();  // the class's level, not a given one
    priors.push_back(MakeKnownVehiclePrior(
        KnownVehicleCovariance(at, prepared, axles, time, dt, unknowns, roads), roads, c));
  }
  return priors;
}

}  // namespace brvean::identification
