// Coupled bridge-vehicle Newmark integration. See interaction_solver.h.
#include "brvean/interaction_solver.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "brvean/errors.h"
#include "brvean/interrupt.h"
#include "brvean/outputs.h"
#include "brvean/sparse_solver.h"
#include "brvean/thread_pool.h"
#include "brvean/validation.h"
#include "brvean/vehicle.h"
#include "crossing.h"

namespace brvean {
namespace {

using crossing::CouplingStatus;
using crossing::CouplingStep;
using crossing::Recorder;
using crossing::RoadInputs;
using crossing::TangentStep;
using crossing::VehicleSet;
using crossing::WheelSiteTable;

// Eq. (32): w^2 = g sum W y / sum W y^2 with the bridge's self-weight (as
// consistent nodal weights M u g) and the given static wheel loads, y the
// static deflection under all of them.
double RayleighFrequency(const PreparedBridge& prepared, const std::vector<std::pair<LoadSite, double>>& wheel_loads) {
  const BridgeModel& model = *prepared.model;
  const Vector unit = model.downward_unit();
  Vector f = kGravity * (model.mass() * unit);
  for (const auto& [site, force] : wheel_loads)
    if (site.on_bridge) f += force * site.load.dense(model.dof_count());
  const Vector y = prepared.solve_stiffness(f);
  double kinetic = y.dot(model.mass() * y);  // sum m y^2 of the bridge (consistent)
  for (const auto& [site, force] : wheel_loads)
    if (site.on_bridge) kinetic += force / kGravity * std::pow(site.load.dot(y), 2);
  return std::sqrt(f.dot(y) / kinetic) / (2 * M_PI);
}

// Eq. (32) with the first vehicle's axle group centred on the bridge, and
// with the self-weight alone.
void RayleighEstimates(const Config& config, const PreparedBridge& prepared, const Vehicle& first,
                       SimulationResult* res) {
  const BridgeModel& model = *prepared.model;
  std::vector<std::pair<LoadSite, double>> loads;
  const double front =
      config.bridge.extent().length() / 2 + AxleLayoutOf(config.vehicles[0], config.bridge).length() / 2;
  for (const auto& w : first.wheels()) loads.emplace_back(model.vertical_load(front - w.offset, w.y), w.force);
  res->rayleigh_loaded_hz = RayleighFrequency(prepared, loads);
  res->rayleigh_unloaded_hz = RayleighFrequency(prepared, {});
}

// Average-acceleration Newmark is stable for any step, but a mode with fewer
// than two steps per period (beyond the step's Nyquist frequency) is not
// resolved at all. Modal: warn for the highest retained mode (the user chose
// to keep it). Full FE keeps every mode and the highest are never resolved;
// there warn only if the fundamental has fewer than 20 steps.
void TimeStepWarning(const AnalysisConfig& an, const NaturalModes& modes, SimulationResult* res) {
  const bool modal = an.method == SolverMethod::kModal;
  const int top = modal ? an.modes - 1 : 0;
  const double f_top = modes.omega(top) / (2 * M_PI);
  if (f_top * an.time_step > (modal ? 0.5 : 0.05)) {
    char w[220];
    std::snprintf(w, sizeof w,
                  "analysis.time_step %.4g s resolves mode %d (%.1f Hz) with only %.1f steps per period; "
                  "it is not resolved (use time_step <= %.3g s or fewer modes)",
                  an.time_step, top + 1, f_top, 1.0 / (f_top * an.time_step), 0.5 / f_top);
    res->warnings.push_back(w);
  }
}

// The bridge operator for the run: full FE or modal, on the wheels' dof set W.
std::unique_ptr<BridgeDynamics> MakeDynamics(const Config& config, const PreparedBridge& prepared,
                                             const NewmarkParameters& nm, const std::vector<int>& w_dofs,
                                             const StaticFlexibility* flexibility, int wheels) {
  const AnalysisConfig& an = config.analysis;
  DynamicsSetup setup;
  setup.model = prepared.model.get();
  setup.outputs = &prepared.outputs;
  setup.w_dofs = w_dofs;
  setup.newmark = nm;
  setup.damping = prepared.damping;
  setup.modes = &prepared.modes;
  setup.mode_count = an.modes;
  setup.static_correction = an.static_correction;
  setup.static_flexibility = flexibility;
  setup.max_sites = wheels;
  return an.method == SolverMethod::kFull ? MakeFullDynamics(setup) : MakeModalDynamics(setup);
}

[[noreturn]] void CouplingFailed(const CouplingStatus& status, int k, double t, double tolerance) {
  std::ostringstream s;
  if (!status.finite) {
    s << "non-finite wheel force at step " << k << " (t = " << t << " s)";
  } else {
    s << "coupling did not converge at step " << k << " (t = " << t
      << " s): relative change of wheel force " << status.change << " after " << status.iterations
      << " iterations (tolerance " << tolerance << ")";
  }
  throw RunError(s.str());
}

// The time loop (seed paper 3.2, steps 1-8): predict vehicles and bridge,
// iterate the wheel forces, commit, record.
void RunSteps(const Config& config, VehicleSet& vs, BridgeDynamics& bridge, const WheelSiteTable& sites,
              const RoadInputs& road, Recorder& recorder, TangentStep* tangent, SimulationResult* res) {
  const int wheels = vs.wheels, steps = static_cast<int>(res->time.size()) - 1;
  Vector p = vs.p_static, b_hist(wheels), u(wheels);
  Matrix g(wheels, wheels);
  CouplingStep coupling(wheels, config.analysis.coupling_tolerance, config.analysis.coupling_max_iterations);
  std::vector<const WheelSite*> step_sites;
  long iteration_total = 0;
  recorder.record(0, bridge, p);
  for (int k = 1; k <= steps; ++k) {
    if ((k & 63) == 0) PollInterrupt();  // a stop asked from outside (Python's Ctrl-C)
    sites.step_sites(k, &step_sites);
    for (size_t v = 0; v < vs.vehicles.size(); ++v) {
      const int n = vs.vehicles[v]->wheel_count(), o = vs.first_wheel[v];
      vs.vehicles[v]->set_road(road.at(k).segment(o, n), road.rate_at(k).segment(o, n));
      vs.vehicles[v]->set_longitudinal_acceleration(vs.trajectories[v].acceleration(res->time[k]));
      vs.vehicles[v]->predict();
    }
    bridge.predict(step_sites, b_hist, g);
    const CouplingStatus status = coupling.solve(vs, road.at(k), b_hist, g, p, u);
    if (!status.converged) CouplingFailed(status, k, res->time[k], config.analysis.coupling_tolerance);
    iteration_total += status.iterations;
    res->max_iterations = std::max(res->max_iterations, status.iterations);
    bridge.commit(step_sites, p);
    for (size_t v = 0; v < vs.vehicles.size(); ++v) {
      vs.vehicles[v]->commit(u.segment(vs.first_wheel[v], vs.vehicles[v]->wheel_count()));
      res->airborne_wheel_steps += vs.vehicles[v]->airborne();
    }
    if (tangent) tangent->step(k, road, sites, step_sites, g);
    recorder.record(k, bridge, p);
  }
  res->mean_iterations = steps > 0 ? static_cast<double>(iteration_total) / steps : 0.0;
  // Wheels off the road more than now and then: the run is at the edge of
  // what a point contact without tire separation dynamics describes.
  const double airborne = steps > 0 ? static_cast<double>(res->airborne_wheel_steps) / (static_cast<double>(steps) * wheels) : 0.0;
  if (airborne > 0.01) {
    char w[240];
    std::snprintf(w, sizeof w,
                  "%.1f%% of the wheel-steps had a wheel off the road (contact force 0): the road is very rough for this "
                  "speed and vehicle, and the point contact's results (lift-off, impact on landing) are rough too",
                  100 * airborne);
    res->warnings.push_back(w);
  }
}

}  // namespace

OutputPeaks PeaksOf(const SimulationResult& result, int o) {
  const auto dyn = result.outputs.col(o), stat = result.static_outputs.col(o);
  const double smax = stat.maxCoeff(), smin = stat.minCoeff();
  const bool positive = std::abs(smax) >= std::abs(smin);
  return {positive ? dyn.maxCoeff() : dyn.minCoeff(), positive ? smax : smin};
}

std::shared_ptr<const Matrix> PreparedBridge::full_flexibility(const std::vector<int>& w) const {
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto it = flexibility_cache_.find(w);
    if (it != flexibility_cache_.end() && it->second.full) return it->second.full;
  }
  // The solve outside the lock, so that other lookups (other wheel-site
  // sets, the site tables) do not wait for it. Two threads asking for the
  // same set at once both solve (the solver takes several at once); the
  // first stored is kept, and the two are the same bits (the same
  // arithmetic on the same factor).
  auto solved = std::make_shared<const Matrix>(k_solver.solve_unit_columns(w));
  std::lock_guard<std::mutex> lock(cache_mutex_);
  Flexibility& entry = flexibility_cache_[w];
  if (!entry.full) entry.full = std::move(solved);
  return entry.full;
}

std::shared_ptr<const StaticFlexibility> PreparedBridge::static_flexibility(const std::vector<int>& w) const {
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto it = flexibility_cache_.find(w);
    if (it != flexibility_cache_.end() && it->second.restricted) return it->second.restricted;
  }
  const int nw = static_cast<int>(w.size()), nout = static_cast<int>(outputs.size());
  auto flex = std::make_shared<StaticFlexibility>();
  flex->at_w.resize(nw, nw);
  flex->at_outputs.resize(nout, nw);
  // A factored preparation: rows of its own K^-1 E_W. A perturbed one:
  // E^T K'^-1 E_W = E^T F - (K^-1 E)^T dK F to first order, F = K_base^-1 E_W.
  const Matrix& f = base ? *base->full_flexibility(w) : *full_flexibility(w);
  for (int j = 0; j < nw; ++j) flex->at_w.row(j) = f.row(w[j]);
  for (int o = 0; o < nout; ++o)
    for (int j = 0; j < nw; ++j) flex->at_outputs(o, j) = outputs[o].functional.row.dot(f.col(j));
  if (base) {
    // dK F is zero outside the rows dK touches (a girder value: the girders'
    // dofs), so the products run over those rows S only.
    std::vector<int> s;
    for (int i = 0; i < delta_k.outerSize(); ++i)
      if (delta_k.col(i).nonZeros() > 0) s.push_back(i);  // dK symmetric: column pattern = row pattern
    const Matrix dk_f = (delta_k * f)(s, Eigen::all);
    flex->at_w.noalias() -= f(s, Eigen::all).transpose() * dk_f;
    Matrix rows(model->dof_count(), nout);
    for (int o = 0; o < nout; ++o) rows.col(o) = outputs[o].functional.row.dense(model->dof_count());
    flex->at_outputs.noalias() -= base->k_solver.solve(rows)(s, Eigen::all).transpose() * dk_f;
  }
  std::lock_guard<std::mutex> lock(cache_mutex_);
  Flexibility& entry = flexibility_cache_[w];
  if (!entry.restricted) entry.restricted = flex;
  return entry.restricted;
}

std::shared_ptr<const crossing::WheelSiteTable> PreparedBridge::wheel_sites(
    const std::vector<double>& paths, const std::function<std::shared_ptr<const crossing::WheelSiteTable>()>& make) const {
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    for (const auto& [key, table] : site_cache_)
      if (key == paths) return table;
  }
  auto table = make();  // outside the lock: the other threads' runs go on
  if (paths.size() > kSiteCacheValues) return table;
  std::lock_guard<std::mutex> lock(cache_mutex_);
  for (const auto& [key, kept] : site_cache_)
    if (key == paths) return kept;  // another thread made it meanwhile: the same table
  site_cache_.emplace_back(paths, table);
  size_t values = 0;
  for (const auto& entry : site_cache_) values += entry.first.size();
  while (site_cache_.size() > kSiteTables || values > kSiteCacheValues) {
    values -= site_cache_.front().first.size();
    site_cache_.pop_front();
  }
  return table;
}

Vector PreparedBridge::solve_stiffness(const Vector& b) const {
  if (!base) return k_solver.solve(b);
  const Vector x = base->k_solver.solve(b);
  return x - base->k_solver.solve(Vector(delta_k * x));
}

namespace crossing {

int ModesToPrepare(const Config& config) {
  const auto& dm = config.bridge.damping.modes;
  return std::max({dm[0], dm[1], 5, config.analysis.method == SolverMethod::kModal ? config.analysis.modes : 0});
}

void DampingAndOutputs(const Config& config, PreparedBridge* p) {
  const auto& dm = config.bridge.damping.modes;
  p->damping = RayleighDamping(config.bridge.damping.ratio, p->modes.omega(dm[0] - 1), p->modes.omega(dm[1] - 1));
  p->outputs = CompileOutputs(*p->model, config.outputs, p->damping.alpha, p->damping.beta);
  if (config.outputs.envelopes) p->envelope = AppendEnvelopeOutputs(*p->model, &p->outputs);
}

}  // namespace crossing

std::shared_ptr<const PreparedBridge> PrepareBridge(const Config& config) {
  ValidateBridgeConfig(config);
  auto p = std::make_shared<PreparedBridge>();
  p->key = PreparationKey(config);
  p->model = BuildBridgeModel(config.bridge, RequiredMeshLinesX(config.outputs));
  const int need = crossing::ModesToPrepare(config);
  if (need >= p->model->dof_count())
    throw InputError(config.source_file + ": analysis.modes: the model has only " +
                     std::to_string(p->model->dof_count()) + " dofs");
  if (!p->k_solver.factor(p->model->stiffness()))
    throw RunError("bridge stiffness is singular (a mechanism): check supports and sections");
  p->modes = SolveNaturalModes(*p->model, need, /*label=*/false, &p->k_solver);
  crossing::DampingAndOutputs(config, p.get());
  return p;
}

bool RoadSensitivitySupported(const Config& config) {
  if (config.analysis.method != SolverMethod::kModal || config.road.roughness.model != RoughnessModel::kKnots)
    return false;
  for (const auto& v : config.vehicles) {
    const VehicleModelInfo* m = FindVehicleModel(v.model);
    if (!m || !m->road_tangent(v)) return false;
  }
  return true;
}

SimulationResult Simulate(const Config& config, const PreparedBridge* prepared, const RoadSensitivity* sensitivity) {
  using Clock = std::chrono::steady_clock;
  const auto t_setup = Clock::now();
  if (config.vehicles.empty())
    throw InputError(config.source_file + ": vehicles: simulate needs at least one vehicle");
  if (config.outputs.empty())
    throw InputError(config.source_file + ": outputs: simulate needs at least one output");
  ValidateConfig(config);
  const AnalysisConfig& an = config.analysis;
  SimulationResult res;
  // Bridge, outputs, modes, damping (or the shared preparation).
  std::shared_ptr<const PreparedBridge> own;
  if (!prepared) {
    own = PrepareBridge(config);
    prepared = own.get();
  } else if (prepared->key != PreparationKey(config)) {
    throw InputError(config.source_file + ": Simulate: the prepared bridge was made for another bridge, outputs "
                     "or analysis.modes than this config's (PrepareBridge of this config)");
  }
  const BridgeModel& model = *prepared->model;
  res.natural_frequencies_hz = prepared->modes.frequencies_hz().head(std::min<int>(10, prepared->modes.omega.size()));
  TimeStepWarning(an, prepared->modes, &res);
  if (sensitivity && !RoadSensitivitySupported(config))
    throw InternalError("road sensitivities need the modal method, road.roughness.model: knots and "
                        "vehicle models with a tangent-linear model");

  // Vehicles, the time grid, the road under the wheels and where they load the bridge.
  const NewmarkParameters nm{an.time_step, an.newmark_beta, an.newmark_gamma};
  VehicleSet vs(config, nm);
  const int steps = static_cast<int>(std::ceil(SimulationEndTime(config) / an.time_step - 1e-9));
  res.time.resize(steps + 1);
  res.front_x.resize(steps + 1, static_cast<int>(vs.vehicles.size()));
  for (int k = 0; k <= steps; ++k) {
    res.time[k] = k * an.time_step;
    for (size_t v = 0; v < vs.vehicles.size(); ++v) res.front_x(k, static_cast<int>(v)) = vs.trajectories[v].front(res.time[k]);
  }
  const RoadInputs road(config, vs, res.time, sensitivity);
  const std::vector<double> paths = crossing::WheelPaths(vs, res.front_x);
  const std::shared_ptr<const WheelSiteTable> site_table =
      prepared->wheel_sites(paths, [&] { return std::make_shared<const WheelSiteTable>(model, paths); });
  const WheelSiteTable& sites = *site_table;

  const std::shared_ptr<const StaticFlexibility> flexibility = prepared->static_flexibility(sites.w_dofs());
  const auto bridge = MakeDynamics(config, *prepared, nm, sites.w_dofs(), flexibility.get(), vs.wheels);
  res.dofs = model.dof_count();
  res.modes_used = an.method == SolverMethod::kModal ? an.modes : 0;
  // Static response of each output to a unit load on each W dof: row K^-1 E_W.
  const auto& outputs = prepared->outputs;
  const Matrix& static_w = flexibility->at_outputs;
  RayleighEstimates(config, *prepared, *vs.vehicles[0], &res);

  Recorder recorder(outputs, prepared->envelope, sites, vs, static_w, steps, &res);
  std::unique_ptr<TangentStep> tangent;
  if (sensitivity) tangent = std::make_unique<TangentStep>(*sensitivity, vs, *bridge, outputs, steps, &res);
  res.setup_seconds = std::chrono::duration<double>(Clock::now() - t_setup).count();
  const auto t_loop = Clock::now();
  RunSteps(config, vs, *bridge, sites, road, recorder, tangent.get(), &res);
  res.loop_seconds = std::chrono::duration<double>(Clock::now() - t_loop).count();
  recorder.finish();
  if (prepared->envelope.first >= 0 && !res.output_sensitivity.empty())
    res.output_sensitivity.resize(static_cast<size_t>(prepared->envelope.first));  // the configured outputs'
  return res;
}

}  // namespace brvean
