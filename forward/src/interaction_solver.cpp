// Coupled bridge-vehicle Newmark integration. See interaction_solver.h.
#include "brvean/interaction_solver.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "brvean/bridge_dynamics.h"
#include "brvean/errors.h"
#include "brvean/outputs.h"
#include "brvean/road_profile.h"
#include "brvean/sparse_solver.h"
#include "brvean/vehicle.h"

namespace brvean {
namespace {

double MaxOffset(const VehicleConfig& v) {
  switch (v.model) {
    case VehicleModel::kTwoAxle3d:
      return v.axle_spacing;
    case VehicleModel::kMovingForce:
      return v.axle_offsets.back();
    case VehicleModel::kSprungMass:
      return 0.0;
  }
  return 0.0;
}

double FrontX(const VehicleConfig& v, double approach, double t) {
  return -approach + v.speed * std::max(0.0, t - v.entry_time);
}

// Eq. (32): w^2 = g sum W y / sum W y^2 with the bridge's self-weight (as
// consistent nodal weights M u g) and the given static wheel loads, y the
// static deflection under all of them.
double RayleighFrequency(const BridgeModel& model, const SparseSpdSolver& k_solver,
                         const std::vector<std::pair<LoadSite, double>>& wheel_loads) {
  const Vector unit = model.downward_unit();
  Vector f = kGravity * (model.mass() * unit);
  for (const auto& [site, force] : wheel_loads)
    if (site.on_bridge) f += force * site.load.dense(model.dof_count());
  const Vector y = k_solver.solve(f);
  double kinetic = y.dot(model.mass() * y);  // sum m y^2 of the bridge (consistent)
  for (const auto& [site, force] : wheel_loads)
    if (site.on_bridge) kinetic += force / kGravity * std::pow(site.load.dot(y), 2);
  return std::sqrt(f.dot(y) / kinetic) / (2 * M_PI);
}

}  // namespace

OutputPeaks PeaksOf(const SimulationResult& result, int o) {
  const auto dyn = result.outputs.col(o), stat = result.static_outputs.col(o);
  const double smax = stat.maxCoeff(), smin = stat.minCoeff();
  const bool positive = std::abs(smax) >= std::abs(smin);
  return {positive ? dyn.maxCoeff() : dyn.minCoeff(), positive ? smax : smin};
}

double SimulationEndTime(const Config& c) {
  double end = 0;
  for (const auto& v : c.vehicles)
    end = std::max(end, v.entry_time + (c.road.approach + c.bridge.span + MaxOffset(v)) / v.speed);
  return end + c.analysis.free_vibration;
}

std::shared_ptr<const Matrix> PreparedBridge::static_flexibility(const std::vector<int>& w) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  auto it = flexibility_cache_.find(w);
  if (it != flexibility_cache_.end()) return it->second;
  Matrix unit = Matrix::Zero(model->dof_count(), static_cast<int>(w.size()));
  for (size_t j = 0; j < w.size(); ++j) unit(w[j], static_cast<int>(j)) = 1.0;
  auto flex = std::make_shared<const Matrix>(k_solver.solve(unit));
  flexibility_cache_.emplace(w, flex);
  return flex;
}

std::shared_ptr<const PreparedBridge> PrepareBridge(const Config& config) {
  auto p = std::make_shared<PreparedBridge>();
  const AnalysisConfig& an = config.analysis;
  p->model = BuildBridgeModel(config.bridge, RequiredMeshLinesX(config.outputs));
  p->outputs = CompileOutputs(*p->model, config.outputs);
  const auto& dm = config.bridge.damping.modes;
  const int need = std::max({dm[0], dm[1], 5, an.method == SolverMethod::kModal ? an.modes : 0});
  if (need >= p->model->dof_count())
    throw InputError(config.source_file + ": analysis.modes: the model has only " +
                     std::to_string(p->model->dof_count()) + " dofs");
  p->modes = SolveNaturalModes(*p->model, need, /*label=*/false);
  p->damping = RayleighDamping(config.bridge.damping.ratio, p->modes.omega(dm[0] - 1), p->modes.omega(dm[1] - 1));
  if (!p->k_solver.factor(p->model->stiffness()))
    throw RunError("bridge stiffness is singular (a mechanism): check supports and sections");
  return p;
}

bool RoadSensitivitySupported(const Config& config) {
  if (config.analysis.method != SolverMethod::kModal || config.road.roughness.model != RoughnessModel::kKnots)
    return false;
  for (const auto& v : config.vehicles)
    if (v.model == VehicleModel::kSprungMass) return false;
  return true;
}

SimulationResult Simulate(const Config& config, const PreparedBridge* prepared, const RoadSensitivity* sensitivity) {
  using Clock = std::chrono::steady_clock;
  const auto t_setup = Clock::now();
  if (config.vehicles.empty())
    throw InputError(config.source_file + ": vehicles: simulate needs at least one vehicle");
  if (config.outputs.empty())
    throw InputError(config.source_file + ": outputs: simulate needs at least one output");
  const AnalysisConfig& an = config.analysis;
  SimulationResult res;

  // Bridge, outputs, modes, damping (or the shared preparation).
  std::shared_ptr<const PreparedBridge> own;
  if (!prepared) {
    own = PrepareBridge(config);
    prepared = own.get();
  }
  const BridgeModel* model = prepared->model.get();
  const auto& outputs = prepared->outputs;
  const NaturalModes& modes = prepared->modes;
  const RayleighCoefficients damping = prepared->damping;
  const SparseSpdSolver& k_solver = prepared->k_solver;
  res.natural_frequencies_hz = modes.frequencies_hz().head(std::min<int>(10, modes.omega.size()));
  {
    // Average-acceleration Newmark is stable for any step, but a mode with
    // fewer than two steps per period (beyond the step's Nyquist frequency) is
    // not resolved at all. Modal: warn for the highest retained mode (the user
    // chose to keep it). Full FE keeps every mode and the highest are never
    // resolved; there warn only if the fundamental has fewer than 20 steps.
    const bool modal = an.method == SolverMethod::kModal;
    const int top = modal ? an.modes - 1 : 0;
    const double f_top = modes.omega(top) / (2 * M_PI);
    if (f_top * an.time_step > (modal ? 0.5 : 0.05)) {
      char w[220];
      std::snprintf(w, sizeof w,
                    "analysis.time_step %.4g s resolves mode %d (%.1f Hz) with only %.1f steps per period; "
                    "it is not resolved (use time_step <= %.3g s or fewer modes)",
                    an.time_step, top + 1, f_top, 1.0 / (f_top * an.time_step), 0.5 / f_top);
      res.warnings.push_back(w);
    }
  }

  // Vehicles and the road.
  NewmarkParameters nm{an.time_step, an.newmark_beta, an.newmark_gamma};
  std::vector<std::unique_ptr<Vehicle>> vehicles;
  std::vector<int> first_wheel;
  int wheels = 0;
  double max_offset = 0;
  for (const auto& vc : config.vehicles) {
    vehicles.push_back(MakeVehicle(vc, config.bridge, nm));
    first_wheel.push_back(wheels);
    wheels += vehicles.back()->wheel_count();
    max_offset = std::max(max_offset, MaxOffset(vc));
  }
  const double approach = config.road.approach;
  const double t_end = SimulationEndTime(config);
  const int steps = static_cast<int>(std::ceil(t_end / an.time_step - 1e-9));
  double x_end = 0;
  for (const auto& vc : config.vehicles) x_end = std::max(x_end, FrontX(vc, approach, t_end));
  // Flat where the vehicles start at rest, then a taper onto the rough road.
  const double taper = std::min(5.0, approach / 2);
  const RoadProfile road(config.road.roughness, -approach, x_end + 1.0, taper);
  // The road is linear in the knot elevations: d road / d z_j is the road of
  // unit elevation at knot j (same interpolation, same taper).
  const int tcols = sensitivity ? static_cast<int>(sensitivity->knots.size()) : 0;
  std::vector<RoadProfile> unit_roads;
  std::vector<int> column_of_knot;
  if (sensitivity) {
    if (!RoadSensitivitySupported(config))
      throw InternalError("road sensitivities need the modal method, road.roughness.model: knots and "
                          "moving_force / two_axle_3d vehicles");
    const size_t nk = config.road.roughness.profile_x.size();
    column_of_knot.assign(nk, -1);
    for (int c = 0; c < tcols; ++c) {
      const int j = sensitivity->knots[c];
      BRVEAN_CHECK(j >= 0 && static_cast<size_t>(j) < nk, "knot index out of range");
      column_of_knot[j] = c;
      RoughnessConfig unit = config.road.roughness;
      unit.profile_elevation.assign(nk, 0.0);
      unit.profile_elevation[j] = 1.0;
      unit_roads.emplace_back(unit, -approach, x_end + 1.0, taper);
    }
  }

  // Wheel sites for every step, and the compact dof set W they touch.
  std::vector<LoadSite> raw_sites(static_cast<size_t>(steps + 1) * wheels);
  std::vector<double> road_u(raw_sites.size());
  res.time.resize(steps + 1);
  res.front_x.resize(steps + 1, static_cast<int>(vehicles.size()));
  // d road_u / d z_c for every (step, wheel), sparse: the knots whose
  // Catmull-Rom support (two intervals each side, and the 1 cm reading grid)
  // covers the wheel.
  std::vector<int> sens_start, sens_col;
  std::vector<double> sens_val;
  if (sensitivity) sens_start.reserve(raw_sites.size() + 1);
  std::vector<int> w_of_dof(model->dof_count(), -1);
  std::vector<int> w_dofs;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * an.time_step;
    res.time[k] = t;
    for (size_t v = 0; v < vehicles.size(); ++v) {
      const double front = FrontX(config.vehicles[v], approach, t);
      res.front_x(k, static_cast<int>(v)) = front;
      for (int j = 0; j < vehicles[v]->wheel_count(); ++j) {
        const WheelLoad& w = vehicles[v]->wheels()[j];
        const size_t idx = static_cast<size_t>(k) * wheels + first_wheel[v] + j;
        raw_sites[idx] = model->vertical_load(front - w.offset, w.y);
        road_u[idx] = -road.elevation(front - w.offset);  // downward
        if (sensitivity) {
          const auto& px = config.road.roughness.profile_x;
          const double x = front - w.offset;
          const int nk = static_cast<int>(px.size());
          const int in = static_cast<int>(std::upper_bound(px.begin(), px.end(), x) - px.begin()) - 1;
          sens_start.push_back(static_cast<int>(sens_col.size()));
          for (int j = std::max(0, in - 2); j <= std::min(nk - 1, in + 3); ++j)
            if (column_of_knot[j] >= 0) {
              const double d = -unit_roads[column_of_knot[j]].elevation(x);
              if (d != 0.0) {
                sens_col.push_back(column_of_knot[j]);
                sens_val.push_back(d);
              }
            }
        }
        for (int dof : raw_sites[idx].load.index)
          if (w_of_dof[dof] < 0) {
            w_of_dof[dof] = static_cast<int>(w_dofs.size());
            w_dofs.push_back(dof);
          }
      }
    }
  }
  if (sensitivity) sens_start.push_back(static_cast<int>(sens_col.size()));
  std::vector<WheelSite> sites(raw_sites.size());
  for (size_t i = 0; i < raw_sites.size(); ++i) {
    const LoadSite& s = raw_sites[i];
    sites[i].on_bridge = s.on_bridge;
    sites[i].element = s.element;
    sites[i].element_load = s.element_load;
    for (size_t a = 0; a < s.load.index.size(); ++a) {
      sites[i].w.push_back(w_of_dof[s.load.index[a]]);
      sites[i].val.push_back(s.load.value[a]);
    }
  }

  DynamicsSetup setup;
  setup.model = model;
  setup.outputs = &outputs;
  setup.w_dofs = w_dofs;
  setup.newmark = nm;
  setup.damping = damping;
  setup.modes = &modes;
  setup.mode_count = an.modes;
  setup.static_correction = an.static_correction;
  const std::shared_ptr<const Matrix> kinv_w = prepared->static_flexibility(w_dofs);
  setup.static_flexibility = kinv_w.get();
  setup.max_sites = wheels;
  const auto bridge = an.method == SolverMethod::kFull ? MakeFullDynamics(setup) : MakeModalDynamics(setup);
  res.dofs = model->dof_count();
  res.modes_used = an.method == SolverMethod::kModal ? an.modes : 0;

  // Static response of each output to a unit load on each W dof: row K^-1 E_W.
  const int nout = static_cast<int>(outputs.size());
  const int nw = static_cast<int>(w_dofs.size());
  Matrix static_w(nout, nw);
  for (int o = 0; o < nout; ++o)
    for (int j = 0; j < nw; ++j) static_w(o, j) = outputs[o].functional.row.dot(kinv_w->col(j));

  // Eq. (32), the first vehicle's axle group centred at midspan.
  {
    std::vector<std::pair<LoadSite, double>> loads;
    const auto& v0 = *vehicles[0];
    const double front = config.bridge.span / 2 + MaxOffset(config.vehicles[0]) / 2;
    for (const auto& w : v0.wheels()) loads.emplace_back(model->vertical_load(front - w.offset, w.y), w.force);
    res.rayleigh_loaded_hz = RayleighFrequency(*model, k_solver, loads);
    res.rayleigh_unloaded_hz = RayleighFrequency(*model, k_solver, {});
  }

  // Result storage (allocated once, before the loop).
  for (size_t v = 0; v < vehicles.size(); ++v) {
    for (const auto& w : vehicles[v]->wheels())
      res.wheel_columns.push_back("wheel:" + std::to_string(v) + ":" + std::to_string(w.axle) + ":" +
                                  (config.bridge.type == BridgeType::kBeam ? std::string("centre") : w.side));
  }
  for (const auto& c : outputs) res.output_columns.push_back(c.column);
  res.outputs = Matrix::Zero(steps + 1, nout);
  res.static_outputs = Matrix::Zero(steps + 1, nout);
  res.wheel_forces = Matrix::Zero(steps + 1, wheels);
  for (size_t v = 0; v < vehicles.size(); ++v) {
    const std::string id = std::to_string(v);
    res.vehicle_columns.push_back("body_displacement:" + id);
    res.vehicle_columns.push_back("body_acceleration:" + id);
    if (vehicles[v]->has_rotation()) {
      res.vehicle_columns.push_back("pitch:" + id);
      res.vehicle_columns.push_back("roll:" + id);
    }
  }
  res.vehicle_response = Matrix::Zero(steps + 1, static_cast<int>(res.vehicle_columns.size()));

  Vector p(wheels), p_static(wheels), b_hist(wheels), u(wheels), f(wheels), dp(wheels), out(nout);
  Matrix g(wheels, wheels), d = Matrix::Zero(wheels, wheels), jac(wheels, wheels);
  Eigen::PartialPivLU<Matrix> lu(wheels);
  for (size_t v = 0; v < vehicles.size(); ++v)
    for (int j = 0; j < vehicles[v]->wheel_count(); ++j)
      p_static(first_wheel[v] + j) = vehicles[v]->wheels()[j].force;
  p = p_static;
  std::vector<const WheelSite*> step_sites(wheels);
  long iteration_total = 0;

  auto record = [&](int k) {
    const size_t base = static_cast<size_t>(k) * wheels;
    bridge->outputs(out);
    for (int o = 0; o < nout; ++o) {
      double dyn = out(o), stat = 0;
      for (int j = 0; j < wheels; ++j) {
        const WheelSite& s = sites[base + j];
        if (!s.on_bridge) continue;
        const LoadSite& raw = raw_sites[base + j];
        dyn += outputs[o].functional.load_term(raw, p(j));
        stat += outputs[o].functional.load_term(raw, p_static(j));
        for (size_t a = 0; a < s.w.size(); ++a) stat += p_static(j) * s.val[a] * static_w(o, s.w[a]);
      }
      res.outputs(k, o) = dyn;
      res.static_outputs(k, o) = stat;
    }
    res.wheel_forces.row(k) = p.transpose();
    int col = 0;
    for (const auto& veh : vehicles) {
      const VehicleResponse r = veh->response();
      res.vehicle_response(k, col++) = r.body_displacement;
      res.vehicle_response(k, col++) = r.body_acceleration;
      if (veh->has_rotation()) {
        res.vehicle_response(k, col++) = r.pitch;
        res.vehicle_response(k, col++) = r.roll;
      }
    }
  };
  record(0);

  // Tangent-linear storage (allocated once).
  Matrix t_db, t_dr, t_dv, t_cv, t_a, t_rhs, t_dp, t_du, t_out;
  Eigen::PartialPivLU<Matrix> t_lu(wheels);
  if (sensitivity) {
    if (!bridge->supports_tangent()) throw InternalError("road sensitivities need the modal bridge");
    for (auto& veh : vehicles) {
      if (!veh->supports_tangent()) throw InternalError("road sensitivities: vehicle model without a tangent");
      veh->tangent_reset(tcols);
    }
    bridge->tangent_reset(tcols);
    for (Matrix* m : {&t_db, &t_dr, &t_cv, &t_rhs, &t_dp, &t_du}) m->setZero(wheels, tcols);
    t_dv.setZero(wheels, wheels);
    t_a.setZero(wheels, wheels);
    t_out.setZero(nout, tcols);
    res.output_sensitivity.assign(nout, Matrix::Zero(tcols, steps + 1));
  }
  // Columns in increasing knot order are excited one after another as the
  // wheels reach their knots: only the first `active` are advanced (the rest
  // are zero and stay zero until a wheel reaches them).
  bool ordered = true;
  for (int c = 1; c < tcols; ++c) ordered = ordered && sensitivity->knots[c] > sensitivity->knots[c - 1];
  int active = ordered ? 0 : tcols;
  // One step of the tangent-linear model, after step k is committed:
  //   du = dr + db_hist + G dP,  dP = Dv du + cv  =>  (I - Dv G) dP = Dv (dr + db_hist) + cv.
  auto tangent_step = [&](int k) {
    const size_t base = static_cast<size_t>(k) * wheels;
    for (int e = sens_start[base]; e < sens_start[base + wheels]; ++e) active = std::max(active, sens_col[e] + 1);
    if (active == 0) return;
    const int nc = active;
    auto db = t_db.leftCols(nc), dr = t_dr.leftCols(nc), rhs = t_rhs.leftCols(nc), dp = t_dp.leftCols(nc),
         du = t_du.leftCols(nc), out = t_out.leftCols(nc);
    bridge->tangent_predict(step_sites, db);
    dr.setZero();
    for (int j = 0; j < wheels; ++j)
      for (int e = sens_start[base + j]; e < sens_start[base + j + 1]; ++e) t_dr(j, sens_col[e]) += sens_val[e];
    t_dv.setZero();
    for (size_t v = 0; v < vehicles.size(); ++v) {
      const int n = vehicles[v]->wheel_count(), o = first_wheel[v];
      vehicles[v]->tangent_forces(t_dv.block(o, o, n, n), t_cv.middleRows(o, n).leftCols(nc));
    }
    t_a.noalias() = -t_dv * g;
    t_a.diagonal().array() += 1.0;
    du = dr + db;
    rhs = t_cv.leftCols(nc);
    rhs.noalias() += t_dv * du;
    t_lu.compute(t_a);
    dp = t_lu.solve(rhs);
    du.noalias() += g * dp;
    for (size_t v = 0; v < vehicles.size(); ++v) {
      const int n = vehicles[v]->wheel_count(), o = first_wheel[v];
      vehicles[v]->tangent_commit(t_du.middleRows(o, n).leftCols(nc), t_dp.middleRows(o, n).leftCols(nc));
    }
    bridge->tangent_commit(step_sites, dp);
    bridge->tangent_outputs(out);
    for (int o = 0; o < nout; ++o) {
      auto row = res.output_sensitivity[o].col(k).head(nc);
      row = out.row(o).transpose();
      for (int j = 0; j < wheels; ++j) {
        if (!sites[base + j].on_bridge) continue;
        const double unit = outputs[o].functional.load_term(raw_sites[base + j], 1.0);
        if (unit != 0.0) row += unit * dp.row(j).transpose();
      }
    }
  };
  res.setup_seconds = std::chrono::duration<double>(Clock::now() - t_setup).count();

  const auto t_loop = Clock::now();
  for (int k = 1; k <= steps; ++k) {
    const size_t base = static_cast<size_t>(k) * wheels;
    for (int j = 0; j < wheels; ++j) step_sites[j] = &sites[base + j];
    for (auto& veh : vehicles) veh->predict();
    bridge->predict(step_sites, b_hist, g);
    int it = 0;
    double change = 0;
    for (;;) {
      ++it;
      u = Eigen::Map<const Vector>(&road_u[base], wheels) + b_hist + g * p;
      for (size_t v = 0; v < vehicles.size(); ++v) {
        const int n = vehicles[v]->wheel_count(), o = first_wheel[v];
        vehicles[v]->forces(u.segment(o, n), f.segment(o, n), d.block(o, o, n, n));
      }
      // Newton on R(P) = P - F(u(P)): (I - dF/du G) dP = R.
      jac.noalias() = -d * g;
      jac.diagonal().array() += 1.0;
      lu.compute(jac);
      dp = lu.solve(p - f);
      p -= dp;
      change = 0;
      for (int j = 0; j < wheels; ++j)
        change = std::max(change, std::abs(dp(j)) / std::max(std::abs(p(j)), p_static(j)));
      if (!std::isfinite(change)) {
        std::ostringstream s;
        s << "non-finite wheel force at step " << k << " (t = " << res.time[k] << " s)";
        throw RunError(s.str());
      }
      if (change <= an.coupling_tolerance) break;
      if (it >= an.coupling_max_iterations) {
        std::ostringstream s;
        s << "coupling did not converge at step " << k << " (t = " << res.time[k]
          << " s): relative change of wheel force " << change << " after " << it
          << " iterations (tolerance " << an.coupling_tolerance << ")";
        throw RunError(s.str());
      }
    }
    for (int j = 0; j < wheels; ++j) p(j) = std::max(0.0, p(j));
    iteration_total += it;
    res.max_iterations = std::max(res.max_iterations, it);
    u = Eigen::Map<const Vector>(&road_u[base], wheels) + b_hist + g * p;
    bridge->commit(step_sites, p);
    for (size_t v = 0; v < vehicles.size(); ++v) {
      vehicles[v]->commit(u.segment(first_wheel[v], vehicles[v]->wheel_count()));
      res.airborne_wheel_steps += vehicles[v]->airborne();
    }
    if (sensitivity) tangent_step(k);
    record(k);
  }
  res.loop_seconds = std::chrono::duration<double>(Clock::now() - t_loop).count();
  res.mean_iterations = steps > 0 ? static_cast<double>(iteration_total) / steps : 0.0;

  // Axle forces: sum of an axle's wheels.
  for (size_t v = 0; v < vehicles.size(); ++v) {
    int max_axle = 0;
    for (const auto& w : vehicles[v]->wheels()) max_axle = std::max(max_axle, w.axle);
    for (int a = 1; a <= max_axle; ++a) {
      res.axle_columns.push_back("axle:" + std::to_string(v) + ":" + std::to_string(a));
      Vector sum = Vector::Zero(steps + 1);
      for (int j = 0; j < vehicles[v]->wheel_count(); ++j)
        if (vehicles[v]->wheels()[j].axle == a) sum += res.wheel_forces.col(first_wheel[v] + j);
      res.axle_forces.conservativeResize(steps + 1, static_cast<int>(res.axle_columns.size()));
      res.axle_forces.col(res.axle_columns.size() - 1) = sum;
    }
  }
  return res;
}

}  // namespace brvean
