// Planning an instrumentation. See instrumentation_plan.h.
#include "brvean/instrumentation_plan.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <set>

#include "brvean/force_identification.h"
#include "brvean/identification_score.h"
#include "brvean/synthetic_record.h"
#include "brvean/thread_pool.h"
#include "brvean/validation.h"
#include "brvean/wim.h"
#include "identification.h"

namespace brvean {

using namespace identification;

namespace {

std::string OutputKind(const std::string& column) { return column.substr(0, column.find(':')); }

// The output column of the run that a channel name means, or "".
std::string ColumnOf(const std::vector<std::string>& columns, const std::string& channel) {
  for (const std::string& c : columns)
    if (OutputColumnMatches(c, channel)) return c;
  return "";
}

Matrix Symmetric(const Matrix& m) { return 0.5 * (m + m.transpose()); }

// Everything a layout's score is assembled from, per channel of the union
// of the proposed layout and the candidates, computed once.
struct Pieces {
  std::string vehicle;  // the scenario's label and speed
  double speed = 0;
  std::vector<std::string> channels;  // output columns
  std::vector<double> sigma;          // noise per sample at the record rate (SI)
  std::vector<AxleLine> lines;        // every vehicle's axles, in AxleWindows' order
  std::vector<std::string> axle_names;
  int runs = 0;
  // Moses at the record rate: per channel B_c^T B_c (axles x axles) and
  // B_c^T y_ck (axles x runs), B_c the channel's static lines along the
  // axles' paths, y_ck its clean record on road k.
  std::vector<Matrix> static_gram, static_rhs;
  // The dynamic part at the identification rate: per channel X_c = S G_c S,
  // G_c = A_c^T A_c (A_c its rows of the moving-force operator at unit
  // weight), S the joint prior's root.
  std::vector<AxleWindow> axles;
  int unknowns = 0, block = 1;
  std::vector<Matrix> joint_sns;
  Matrix joint_root;
  std::vector<double> dynamic_power;  // per axle, mean square of the dynamic part per sample
};

// The static lines of every channel along the axles' paths at the record's
// times (Moses' design matrix, StaticWeights' layout: rows time-major).
void AddStaticPieces(const Config& config, const PreparedBridge& prepared,
                     const MeasuredRecord& nominal, const std::vector<MeasuredRecord>& clean,
                     Pieces* p) {
  const StaticAxleResponse lines(prepared, nominal);
  const int nc = static_cast<int>(nominal.channels.size()),
            nt = static_cast<int>(nominal.time.size());
  struct Path {
    Trajectory trajectory;
    AxleLine line;
  };
  std::vector<Path> paths;
  for (size_t v = 0; v < config.vehicles.size(); ++v)
    for (const AxleLine& a : AxleLayoutOf(config.vehicles[v], config.bridge).axles)
      paths.push_back({Trajectory(config.vehicles[v], config.road.approach,
                                  config.bridge.extent().far_end(), config.bridge.extent().start()),
                       a});
  const int na = static_cast<int>(paths.size());
  const BridgeExtent extent = config.bridge.extent();
  std::vector<Matrix> b(nc, Matrix::Zero(nt, na));
  Vector out(nc);
  for (int k = 0; k < nt; ++k)
    for (int i = 0; i < na; ++i) {
      const double x = paths[i].trajectory.axle(nominal.time[k], paths[i].line.offset);
      if (!extent.on_deck(x)) continue;
      out.setZero();
      lines.add(paths[i].line, x, out);
      for (int c = 0; c < nc; ++c) b[c](k, i) = out(c);
    }
  for (int c = 0; c < nc; ++c) {
    p->static_gram.push_back(b[c].transpose() * b[c]);
    Matrix rhs(na, p->runs);
    for (int r = 0; r < p->runs; ++r) rhs.col(r) = b[c].transpose() * clean[r].values.col(c);
    p->static_rhs.push_back(rhs);
  }
}

// The joint prior and S G S of each channel at the identification rate.
void AddDynamicPieces(const Config& config, const PreparedBridge& prepared,
                      const MeasuredRecord& nominal, const std::vector<SimulationResult>& runs,
                      const PlanSpec& spec, int threads, Pieces* p) {
  const ResampledRecord r = Resample(nominal, spec.rate_hz);
  p->block = r.block;
  p->axles = AxleWindows(config, r.time, &p->unknowns);
  std::vector<const SimulationResult*> pointers;
  for (const SimulationResult& run : runs) pointers.push_back(&run);
  p->joint_root = SymmetricRoot(
      Symmetric(JointForceCovariance(pointers, p->axles, r.time, r.dt, p->unknowns)), "plan");
  const Matrix c = p->joint_root * p->joint_root;
  for (const AxleWindow& ax : p->axles) {
    const int len = ax.length();
    const auto block = c.block(ax.column, ax.column, len, len);
    p->dynamic_power.push_back(std::max(0.0, block.trace() - block.sum() / len) / len);
  }
  const std::vector<const ResponseFunctional*> rows = ChannelFunctionals(prepared, nominal, false);
  const int nc = static_cast<int>(rows.size());
  p->joint_sns.assign(nc, Matrix());
  ParallelFor(nc, threads, [&](size_t ch) {
    const MovingForceOperator a =
        BuildMovingForceOperator(prepared, config, {rows[ch]}, p->axles, r.time, r.dt, p->unknowns);
    Vector rhs;
    const Matrix zero = Matrix::Zero(a.steps, 1);
    const Matrix gram = MovingForceGram(a, Vector::Ones(1), zero, &rhs, 1);
    p->joint_sns[ch] = p->joint_root * gram * p->joint_root;
  });
}

// The posterior error of each axle's dynamic part under the prior with root
// s, given S N S: P = S (I + S N S)^-1 S and E||(I - 11^T/L) e||^2 =
// tr(P_a) - 1^T P_a 1 / L, by the Cholesky factor L of I + S N S (its
// eigenvalues are >= 1): tr(P_a) = ||L^-1 S_a||_F^2, 1^T P_a 1 = ||L^-1 S_a 1||^2.
std::vector<double> PosteriorDynamic(const Matrix& sns, const Matrix& s, const Pieces& p) {
  Matrix m = 0.5 * (sns + sns.transpose());
  m.diagonal().array() += 1.0;
  const Eigen::LLT<Matrix> llt(m);
  if (llt.info() != Eigen::Success)
    throw RunError("plan: the posterior's system is not positive definite");
  std::vector<double> out;
  for (size_t a = 0; a < p.axles.size(); ++a) {
    const AxleWindow& ax = p.axles[a];
    const int len = ax.length();
    Matrix y = s.middleCols(ax.column, len);
    llt.matrixL().solveInPlace(y);
    const double tr = y.squaredNorm(), ones = y.rowwise().sum().squaredNorm();
    const double e2 = std::max(0.0, tr - ones / len) / len;
    out.push_back(p.dynamic_power[a] > 0 ? std::sqrt(e2 / p.dynamic_power[a]) : NAN);
  }
  return out;
}

}  // namespace

std::string ExpectedGrossClass(double relative_error, double confidence) {
  const std::vector<double>& delta = Cost323Tolerances("gross_weight");
  if (!(relative_error >= 0)) return "E";
  for (size_t k = 0; k < delta.size(); ++k) {
    const double share =
        relative_error > 0 ? std::erf(delta[k] / 100 / (std::sqrt(2.0) * relative_error)) : 1.0;
    if (share >= confidence) return Cost323Classes()[k];
  }
  return "E";
}

namespace {

class Planner {
 public:
  Planner(const PlanSpec& spec, std::vector<Pieces> scenarios)
      : spec_(spec), scenarios_(std::move(scenarios)) {}

  // One scenario's errors for the channels `chosen` (indices into the
  // pieces' channels) at noise x factor.
  PlanScenario ScoreScenario(const Pieces& p, const std::vector<int>& chosen, double factor) const {
    PlanScenario out;
    out.vehicle = p.vehicle;
    out.speed = p.speed;
    const int na = static_cast<int>(p.lines.size());
    // Moses: w_k = N^-1 sum_c B_c^T y_ck / s_c^2, N = sum_c B_c^T B_c / s_c^2.
    Matrix n = Matrix::Zero(na, na), rhs = Matrix::Zero(na, p.runs);
    for (int c : chosen) {
      const double w = 1.0 / std::pow(factor * p.sigma[c], 2);
      n += w * p.static_gram[c];
      rhs += w * p.static_rhs[c];
    }
    const Eigen::LDLT<Matrix> ldlt(n);
    const bool separable = ldlt.info() == Eigen::Success && ldlt.isPositive() &&
                           ldlt.vectorD().minCoeff() > 1e-12 * ldlt.vectorD().maxCoeff();
    const Matrix cov =
        separable ? Matrix(ldlt.solve(Matrix::Identity(na, na))) : Matrix::Constant(na, na, NAN);
    const Matrix w = separable ? Matrix(ldlt.solve(rhs)) : Matrix::Constant(na, p.runs, NAN);
    double gross_load = 0, gross_bias = 0;
    for (int a = 0; a < na; ++a) gross_load += p.lines[a].load;
    for (int r = 0; r < p.runs; ++r) {
      double e = 0;
      for (int a = 0; a < na; ++a) e += w(a, r) - p.lines[a].load;
      gross_bias += e * e / p.runs;
    }
    out.gross_error = std::sqrt(gross_bias + cov.sum()) / gross_load;
    out.gross_class = ExpectedGrossClass(out.gross_error, spec_.confidence);
    // The dynamic parts.
    Matrix sns = Matrix::Zero(p.unknowns, p.unknowns);
    for (int c : chosen) sns += p.joint_sns[c] * (p.block / std::pow(factor * p.sigma[c], 2));
    const std::vector<double> known = PosteriorDynamic(sns, p.joint_root, p);
    for (int a = 0; a < na; ++a) {
      PlanAxle ax;
      ax.axle = p.axle_names[a];
      ax.static_load = p.lines[a].load;
      double bias = 0;
      for (int r = 0; r < p.runs; ++r) bias += std::pow(w(a, r) - ax.static_load, 2) / p.runs;
      ax.static_error = std::sqrt(bias + cov(a, a)) / ax.static_load;
      ax.dynamic_rms = std::sqrt(p.dynamic_power[a]);
      ax.dynamic_known_vehicle = known[a];
      out.static_mean += ax.static_error / na;
      out.dynamic_mean += ax.dynamic_known_vehicle / na;
      out.axles.push_back(ax);
    }
    return out;
  }

  // The layout over every scenario.
  PlanLayout Score(const std::vector<int>& chosen, double factor) {
    ++evaluations_;
    PlanLayout out;
    out.noise_factor = factor;
    const Pieces& first = scenarios_.front();
    for (int c : chosen)
      out.channels.push_back(first.channels[c]), out.noise.push_back(factor * first.sigma[c]);
    double gross2 = 0;
    const double n = static_cast<double>(scenarios_.size());
    for (const Pieces& p : scenarios_) {
      out.scenarios.push_back(ScoreScenario(p, chosen, factor));
      const PlanScenario& sc = out.scenarios.back();
      gross2 += sc.gross_error * sc.gross_error / n;
      out.static_mean += sc.static_mean / n;
      out.dynamic_mean += sc.dynamic_mean / n;
    }
    out.gross_error = std::sqrt(gross2);
    out.gross_class = ExpectedGrossClass(out.gross_error, spec_.confidence);
    out.criterion = spec_.criterion == PlanCriterion::kStatic ? out.static_mean : out.dynamic_mean;
    if (!std::isfinite(out.criterion)) out.criterion = INFINITY;
    return out;
  }

  int Index(const std::string& column) const {
    const std::vector<std::string>& c = scenarios_.front().channels;
    return static_cast<int>(std::find(c.begin(), c.end(), column) - c.begin());
  }
  size_t most_axles() const {
    size_t n = 0;
    for (const Pieces& p : scenarios_) n = std::max(n, p.lines.size());
    return n;
  }
  int evaluations() const { return evaluations_; }

  // The criterion of each trial layout, on the threads (each evaluation
  // alone: the same numbers for any thread count).
  std::vector<double> Criteria(const std::vector<std::vector<int>>& trials, int threads) {
    std::vector<double> v(trials.size());
    ParallelFor(trials.size(), threads, [&](size_t k) { v[k] = Score(trials[k], 1.0).criterion; });
    return v;
  }

  // Greedy forward selection, then exchanges (the first improving swap in
  // candidate order, position by position); fills res's greedy and chosen.
  void Search(const std::vector<int>& candidates, int threads, PlanResult* res) {
    std::vector<int> chosen;
    auto unchosen = [&] {
      std::vector<int> out;
      for (int c : candidates)
        if (std::find(chosen.begin(), chosen.end(), c) == chosen.end()) out.push_back(c);
      return out;
    };
    for (int step = 0; step < spec_.budget; ++step) {
      const std::vector<int> free = unchosen();
      std::vector<std::vector<int>> trials;
      for (int c : free) trials.push_back(chosen), trials.back().push_back(c);
      const std::vector<double> v = Criteria(trials, threads);
      const size_t best = static_cast<size_t>(std::min_element(v.begin(), v.end()) - v.begin());
      chosen.push_back(free[best]);
      res->greedy.push_back(Score(chosen, 1.0));
    }
    double value = res->greedy.back().criterion;
    for (bool improved = true; improved && res->exchanges < 4 * spec_.budget;) {
      improved = false;
      for (size_t i = 0; i < chosen.size() && !improved; ++i) {
        const std::vector<int> free = unchosen();
        std::vector<std::vector<int>> trials;
        for (int c : free) trials.push_back(chosen), trials.back()[i] = c;
        const std::vector<double> v = Criteria(trials, threads);
        for (size_t k = 0; k < v.size() && !improved; ++k)
          if (v[k] < value * (1 - 1e-9)) {  // a swap must gain more than rounding (no cycling)
            chosen = trials[k], value = v[k], improved = true, ++res->exchanges;
          }
      }
    }
    std::vector<int> sorted = chosen;
    std::sort(sorted.begin(), sorted.end());
    res->chosen = Score(sorted, 1.0);
  }

 private:
  const PlanSpec& spec_;
  std::vector<Pieces> scenarios_;
  std::atomic<int> evaluations_{0};
};

// The channels of `lists` as output columns (each once), their clean
// record of the nominal crossing at the record rate and their noise (SI per
// sample: the kind's stated value, else the fraction of the mean |response|).
MeasuredRecord PlanChannels(const Config& config, const PlanSpec& spec, const SimulationResult& run,
                            const std::vector<const std::vector<std::string>*>& lists) {
  std::vector<std::string> columns;
  for (const auto* list : lists)
    for (const std::string& name : *list) {
      const std::string column = ColumnOf(run.output_columns, name);
      if (column.empty())
        throw InputError(config.source_file + ": plan: channel '" + name +
                         "' is not an output of the config");
      if (OutputKind(column) == "acceleration")
        throw InputError(
            config.source_file + ": plan: channel '" + name +
            "' is an acceleration, which has no static response for the weights: plan strains, "
            "moments, deflections, reactions, shears or rotations");
      if (std::find(columns.begin(), columns.end(), column) == columns.end())
        columns.push_back(column);
    }
  MeasuredRecord rec = MakeSyntheticRecord(run, columns, spec.record_rate_hz, 0.0, 1);
  const std::vector<double> levels = RecordNoiseLevels(rec, spec.noise_fraction);
  for (size_t c = 0; c < columns.size(); ++c) {
    const auto it = spec.noise_si.find(OutputKind(columns[c]));
    rec.noise.push_back(it != spec.noise_si.end() ? it->second : levels[c]);
    if (!(rec.noise.back() > 0))
      throw InputError(config.source_file + ": plan: channel '" + columns[c] +
                       "' does not respond to the vehicle (its noise as a fraction of nothing): "
                       "state its noise in SI");
  }
  return rec;
}

// `identify` with its default spec (prior auto, at the plan's rate) on
// `tests` simulated crossings of the model (roads seed + 101 ..), the
// layout's noise drawn (seeded): the realised RMS error of each axle's
// dynamic part, sqrt(sum ||d_hat - d||^2 / sum ||d||^2), into the layout.
void SimulateDefaultPrior(const Config& config, const PreparedBridge& prepared,
                          const PlanSpec& spec, const PlanLayout& layout, PlanScenario* scenario) {
  std::vector<double> err(scenario->axles.size(), 0.0), norm(scenario->axles.size(), 0.0);
  std::vector<double> loads;
  for (const PlanAxle& a : scenario->axles) loads.push_back(a.static_load);
  IdentificationSpec id_spec;
  id_spec.rate_hz = spec.rate_hz;
  for (int t = 0; t < spec.simulated_tests; ++t) {
    Config c = config;
    c.road.roughness.seed = config.road.roughness.seed + 101 + t;
    const SimulationResult run = Simulate(c, &prepared);
    MeasuredRecord rec = MakeSyntheticRecord(run, layout.channels, spec.record_rate_hz, 0.0, 1);
    AddNoiseLevels(&rec, layout.noise, 1000 + static_cast<unsigned long long>(t));
    rec.noise = layout.noise;
    const std::vector<AxleScore> scores =
        ScoreIdentification(run, IdentifyForces(config, rec, id_spec), loads);
    for (size_t a = 0; a < scores.size() && a < err.size(); ++a) {
      const double d2 = scores[a].dynamic_rms * scores[a].dynamic_rms * scores[a].samples;
      err[a] += scores[a].dynamic_error * scores[a].dynamic_error * d2;
      norm[a] += d2;
    }
  }
  for (size_t a = 0; a < err.size(); ++a)
    scenario->axles[a].dynamic_default_prior = norm[a] > 0 ? std::sqrt(err[a] / norm[a]) : NAN;
}

// The smallest axle each WIM detector finds: the detector is the smoothed
// derivative of its channel (SmoothedDerivative), an axle one where it
// exceeds `threshold` robust std devs of the detector; on the unloaded
// record the detector is the noise through the same linear filter, std dev
// sigma ||h|| (h the filter's response to a unit sample), and a unit axle
// load (the first axle's wheel lines, the vehicle's speed) raises it to a
// peak |D1|: P_min = threshold sigma ||h|| / |D1|.
void DetectorLimits(const Config& config, const std::string& label, const PreparedBridge& prepared,
                    const PlanSpec& spec, int n, const std::vector<double>& sigma,
                    const std::vector<std::string>& columns, PlanResult* res) {
  MeasuredRecord probe;
  probe.file = "(plan)";
  probe.channels = columns;
  const StaticAxleResponse lines(prepared, probe);
  const double dt = 1.0 / spec.record_rate_hz;
  AxleLine unit = AxleLayoutOf(config.vehicles[0], config.bridge).axles[0];
  unit.load = 1.0;
  unit.offset = 0.0;
  const Trajectory path(config.vehicles[0], config.road.approach, config.bridge.extent().far_end(),
                        config.bridge.extent().start());
  const BridgeExtent extent = config.bridge.extent();
  Matrix y = Matrix::Zero(n, static_cast<Eigen::Index>(columns.size()));
  Vector out(static_cast<Eigen::Index>(columns.size()));
  for (int k = 0; k < n; ++k) {
    const double x = path.axle(k * dt, 0.0);
    if (!extent.on_deck(x)) continue;
    out.setZero();
    lines.add(unit, x, out);
    y.row(k) = out.transpose();
  }
  Vector impulse = Vector::Zero(std::max(n, 2001));
  impulse(impulse.size() / 2) = 1.0;
  const double gain = SmoothedDerivative(impulse, dt, spec.wim_smoothing).norm();
  for (size_t c = 0; c < columns.size(); ++c) {
    const double peak =
        SmoothedDerivative(y.col(static_cast<Eigen::Index>(c)), dt, spec.wim_smoothing)
            .cwiseAbs()
            .maxCoeff();
    PlanDetector d;
    d.channel = columns[c];
    d.vehicle = label;
    d.speed = config.vehicles[0].speed;
    d.noise = sigma[c];
    d.smallest_axle = peak > 0 ? spec.wim_threshold * sigma[c] * gain / peak : INFINITY;
    res->detectors.push_back(d);
  }
}

}  // namespace

void ValidatePlanSpec(const Config& config, const PlanSpec& spec) {
  ValidateConfig(config);
  const std::string where = config.source_file + ": plan: ";
  if (config.vehicles.empty()) throw InputError(where + "the config has no vehicle to plan for");
  if (spec.speeds.size() > 16 || spec.vehicles.size() > 16)
    throw InputError(where + "at most 16 speeds and 16 vehicles (each pair is a scenario)");
  for (double v : spec.speeds)
    if (!(v > 0 && v <= 150)) throw InputError(where + "speeds must be in (0, 150] m/s");
  for (const VehicleConfig& v : spec.vehicles.empty() ? config.vehicles : spec.vehicles)
    if (!spec.speeds.empty() && v.has_speed_profile())
      throw InputError(
          where +
          "speeds: a vehicle with a speed_profile keeps its own speeds; drop one of the two");
  if (spec.channels.empty() && spec.candidates.empty())
    throw InputError(where + "give channels (the proposed layout) or search.candidates");
  if (!(spec.record_rate_hz > 0 && spec.record_rate_hz <= 1e6))
    throw InputError(where + "record_rate must be a rate in Hz in (0, 1e6]");
  if (!(spec.rate_hz > 0 && spec.rate_hz <= spec.record_rate_hz))
    throw InputError(
        where +
        "rate must be positive and at most record_rate (the record is block-averaged to it)");
  if (!(spec.noise_fraction > 0 && spec.noise_fraction < 10))
    throw InputError(where + "noise must be a fraction of the response in (0, 10), e.g. 0.02");
  for (const auto& [kind, v] : spec.noise_si)
    if (!(v > 0 && std::isfinite(v)))
      throw InputError(where + "noise." + kind + " must be a positive number (SI)");
  if (spec.roads < 2 || spec.roads > 64)
    throw InputError(
        where + "roads must be 2 - 64 (simulated roads of the class for the force statistics)");
  if (spec.noise_factors.empty() || spec.noise_factors.size() > 100)
    throw InputError(where + "noise_factors: 1 to 100 positive multiples of the noise");
  for (double f : spec.noise_factors)
    if (!(f > 0 && f < 1e6))
      throw InputError(where + "noise_factors must be positive multiples of the noise");
  if (!(spec.confidence > 0.5 && spec.confidence < 1))
    throw InputError(where + "confidence must be in (0.5, 1), e.g. 0.95");
  if (!spec.candidates.empty() &&
      (spec.budget < 1 || spec.budget > static_cast<int>(spec.candidates.size())))
    throw InputError(where + "search.budget must be 1 to the number of candidates (" +
                     std::to_string(spec.candidates.size()) + ")");
  if (spec.candidates.empty() && spec.budget != 0)
    throw InputError(where + "search.budget needs search.candidates");
  if (spec.simulated_tests < 0 || spec.simulated_tests > 64)
    throw InputError(
        where + "simulated_tests must be 0 - 64 (crossings identified with the default prior)");
  if (!(spec.wim_smoothing > 0 && spec.wim_smoothing <= 1))
    throw InputError(
        where + "wim.smoothing must be in (0, 1] s (the detector's Gaussian scale, e.g. 0.004)");
  if (!(spec.wim_threshold > 0 && spec.wim_threshold <= 1000))
    throw InputError(where + "wim.threshold must be in (0, 1000] robust std devs (e.g. 8)");
  for (const auto* list : {&spec.channels, &spec.candidates, &spec.wim_detectors}) {
    std::set<std::string> seen;
    for (const std::string& c : *list)
      if (!seen.insert(c).second) throw InputError(where + "channel '" + c + "' is listed twice");
  }
  CheckKnownVehicle(config, spec.roads, {}, "brvean plan");
}

namespace {

struct Scenario {
  std::string label;
  Config config;
};

// Each vehicle (the spec's, or the config's together) at each speed.
std::vector<Scenario> Scenarios(const Config& config, const PlanSpec& spec) {
  std::vector<Scenario> out;
  const std::vector<double> speeds = spec.speeds.empty() ? std::vector<double>{NAN} : spec.speeds;
  const size_t vehicles = spec.vehicles.empty() ? 1 : spec.vehicles.size();
  for (size_t v = 0; v < vehicles; ++v)
    for (double speed : speeds) {
      Scenario s{spec.vehicles.empty()           ? "config"
                 : v < spec.vehicle_names.size() ? spec.vehicle_names[v]
                                                 : "vehicle " + std::to_string(v + 1),
                 config};
      if (!spec.vehicles.empty()) s.config.vehicles = {spec.vehicles[v]};
      if (!std::isnan(speed))
        for (VehicleConfig& vc : s.config.vehicles) vc.speed = speed;
      out.push_back(std::move(s));
    }
  return out;
}

// The pieces of one scenario: the vehicle on `roads` roads of the class (on
// the threads, each its own seed), Moses' and the dynamic part's.
Pieces BuildPieces(const Scenario& sc, const PlanSpec& spec, const PreparedBridge& prepared,
                   const MeasuredRecord& channels, int threads) {
  const Config& config = sc.config;
  Pieces p;
  p.vehicle = sc.label;
  p.speed = config.vehicles[0].speed;
  p.channels = channels.channels;
  p.sigma = channels.noise;
  const SimulationResult nominal_run = Simulate(config, &prepared);
  MeasuredRecord nominal =
      MakeSyntheticRecord(nominal_run, p.channels, spec.record_rate_hz, 0.0, 1);
  nominal.noise = p.sigma;
  std::vector<SimulationResult> runs(spec.roads);
  ParallelFor(spec.roads, threads, [&](size_t k) {
    Config c = config;
    c.road.roughness.seed = config.road.roughness.seed + 1 + static_cast<long>(k);
    runs[k] = Simulate(c, &prepared);
  });
  p.runs = spec.roads;
  std::vector<MeasuredRecord> clean;
  for (const SimulationResult& run : runs)
    clean.push_back(MakeSyntheticRecord(run, p.channels, spec.record_rate_hz, 0.0, 1));
  for (size_t v = 0; v < config.vehicles.size(); ++v)
    for (const AxleLine& a : AxleLayoutOf(config.vehicles[v], config.bridge).axles) {
      p.lines.push_back(a);
      p.axle_names.push_back("axle:" + std::to_string(v) + ":" + std::to_string(a.number));
    }
  AddStaticPieces(config, prepared, nominal, clean, &p);
  AddDynamicPieces(config, prepared, nominal, runs, spec, threads, &p);
  return p;
}

}  // namespace

PlanResult PlanInstrumentation(const Config& config, const PlanSpec& spec) {
  ValidatePlanSpec(config, spec);
  const auto start = std::chrono::steady_clock::now();
  const int threads = spec.threads > 0 ? spec.threads : HardwareThreads();
  const auto prepared = PrepareBridge(config);
  const std::vector<Scenario> scenarios = Scenarios(config, spec);
  for (const Scenario& sc : scenarios) {
    ValidateConfig(sc.config);
    CheckKnownVehicle(sc.config, spec.roads, {}, "brvean plan");
  }
  // The channels (the layout's and the candidates', as output columns) and
  // their noise, from the first scenario's crossing.
  const SimulationResult first_run = Simulate(scenarios.front().config, prepared.get());
  const MeasuredRecord channels =
      PlanChannels(config, spec, first_run, {&spec.channels, &spec.candidates});
  std::vector<Pieces> pieces;
  for (const Scenario& sc : scenarios)
    pieces.push_back(BuildPieces(sc, spec, *prepared, channels, threads));
  Planner planner(spec, std::move(pieces));
  PlanResult res;
  std::vector<int> layout, candidates;
  for (const std::string& c : spec.channels)
    layout.push_back(planner.Index(ColumnOf(first_run.output_columns, c)));
  for (const std::string& c : spec.candidates)
    candidates.push_back(planner.Index(ColumnOf(first_run.output_columns, c)));
  if (!layout.empty()) res.proposed = planner.Score(layout, 1.0);
  if (!candidates.empty()) planner.Search(candidates, threads, &res);
  for (size_t k = 0; k < scenarios.size() && spec.simulated_tests > 0; ++k) {
    if (!layout.empty())
      SimulateDefaultPrior(scenarios[k].config, *prepared, spec, res.proposed,
                           &res.proposed.scenarios[k]);
    if (!candidates.empty())
      SimulateDefaultPrior(scenarios[k].config, *prepared, spec, res.chosen,
                           &res.chosen.scenarios[k]);
  }
  if (!spec.wim_detectors.empty()) {
    const MeasuredRecord detectors = PlanChannels(config, spec, first_run, {&spec.wim_detectors});
    for (const Scenario& sc : scenarios)
      DetectorLimits(sc.config, sc.label, *prepared, spec, static_cast<int>(detectors.time.size()),
                     detectors.noise, detectors.channels, &res);
  }
  std::vector<int> curve = layout;
  if (curve.empty())
    for (const std::string& c : res.chosen.channels) curve.push_back(planner.Index(c));
  for (double f : spec.noise_factors) res.noise_curve.push_back(planner.Score(curve, f));
  const PlanLayout& main = layout.empty() ? res.chosen : res.proposed;
  if (!std::isfinite(main.static_mean))
    res.warnings.push_back(
        "the layout cannot separate the axles' static weights (too few channels, or channels "
        "whose influence lines are proportional)");
  if (main.channels.size() < planner.most_axles())
    res.warnings.push_back("fewer channels than axles: the dynamic parts rest on the prior");
  res.evaluations = planner.evaluations();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

PlanCalibration PlanCalibrationCrossing(const ConfigFactory& factory, const CalibrationSpec& spec,
                                        const PlanLayout& layout, double record_rate_hz,
                                        unsigned long long seed) {
  if (layout.channels.empty() || layout.noise.size() != layout.channels.size())
    throw InputError(
        "plan: the calibration crossing needs a layout with a noise level per channel");
  if (!(record_rate_hz > 0)) throw InputError("plan: record_rate must be positive");
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> nominal;
  for (const CalibrationParameter& p : spec.parameters) nominal.push_back(p.initial);
  const SimulationResult run = Simulate(factory(nominal));
  MeasuredRecord rec = MakeSyntheticRecord(run, layout.channels, record_rate_hz, 0.0, 1);
  rec.file = "(plan: simulated calibration crossing)";
  AddNoiseLevels(&rec, layout.noise, seed);
  rec.noise = layout.noise;
  const CalibrationResult r = Calibrate(factory, rec, spec);
  PlanCalibration out;
  for (size_t k = 0; k < spec.parameters.size(); ++k) {
    PlanCalibrationParameter p;
    p.path = spec.parameters[k].path;
    p.value = spec.parameters[k].initial;
    p.std_dev_noise = r.std_dev_noise[k];
    p.std_dev = r.std_dev[k];
    p.poorly_determined = std::find(r.poorly_determined.begin(), r.poorly_determined.end(),
                                    p.path) != r.poorly_determined.end();
    out.parameters.push_back(p);
  }
  out.converged = r.converged;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace brvean
