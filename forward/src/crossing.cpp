// The pieces of a coupled crossing. See crossing.h.
#include "crossing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "brvean/errors.h"

namespace brvean::crossing {

VehicleSet::VehicleSet(const Config& config, const NewmarkParameters& newmark) {
  for (const auto& vc : config.vehicles) {
    vehicles.push_back(MakeVehicle(vc, config.bridge, newmark));
    trajectories.emplace_back(vc, config.road.approach, config.bridge.extent().far_end(), config.bridge.extent().start());
    first_wheel.push_back(wheels);
    wheels += vehicles.back()->wheel_count();
  }
  p_static.resize(wheels);
  for (size_t v = 0; v < vehicles.size(); ++v)
    for (int j = 0; j < vehicles[v]->wheel_count(); ++j) p_static(first_wheel[v] + j) = vehicles[v]->wheels()[j].force;
}

std::vector<double> WheelPaths(const VehicleSet& vs, const Matrix& front_x) {
  std::vector<double> paths;
  paths.reserve(2 * front_x.rows() * vs.wheels + 1);
  paths.push_back(vs.wheels);
  for (Eigen::Index k = 0; k < front_x.rows(); ++k)
    for (size_t v = 0; v < vs.vehicles.size(); ++v) {  // wheel order: first_wheel[v] + j
      const double front = front_x(k, static_cast<Eigen::Index>(v));
      for (const WheelLoad& w : vs.vehicles[v]->wheels()) {
        paths.push_back(front - w.offset);
        paths.push_back(w.y);
      }
    }
  return paths;
}

WheelSiteTable::WheelSiteTable(const BridgeModel& model, const std::vector<double>& paths)
    : wheels_(static_cast<int>(paths.at(0))) {
  raw_.resize((paths.size() - 1) / 2);  // step-major, wheel-minor: index(k, wheel)
  std::vector<int> w_of_dof(model.dof_count(), -1);
  for (size_t i = 0; i < raw_.size(); ++i) {
    LoadSite& site = raw_[i];
    site = model.vertical_load(paths[1 + 2 * i], paths[2 + 2 * i]);
    for (int dof : site.load.index)
      if (w_of_dof[dof] < 0) {
        w_of_dof[dof] = static_cast<int>(w_dofs_.size());
        w_dofs_.push_back(dof);
      }
  }
  sites_.resize(raw_.size());
  for (size_t i = 0; i < raw_.size(); ++i) {
    const LoadSite& s = raw_[i];
    WheelSite& site = sites_[i];
    site.on_bridge = s.on_bridge;
    site.element = s.element;
    site.w.resize(s.load.index.size());
    for (size_t a = 0; a < s.load.index.size(); ++a) site.w[a] = w_of_dof[s.load.index[a]];
    site.val = s.load.value;
  }
}

void WheelSiteTable::step_sites(int step, std::vector<const WheelSite*>* out) const {
  out->resize(wheels_);
  for (int j = 0; j < wheels_; ++j) (*out)[j] = &sites_[index(step, j)];
}

RoadInputs::RoadInputs(const Config& config, const VehicleSet& vs, const std::vector<double>& time,
                       const RoadSensitivity* sensitivity)
    : wheels_(vs.wheels) {
  const double approach = config.road.approach;
  const double t_end = SimulationEndTime(config);
  // The road from where the forward vehicles start to where they get.
  double x_end = 0;
  bool backward = false;
  for (const auto& t : vs.trajectories) {
    backward = backward || t.backward();
    x_end = std::max(x_end, t.front(t_end));
  }
  // Flat where the vehicles start at rest, then a taper onto the rough road:
  // at -approach, and (only with backward vehicles) at the far start.
  // A backward vehicle starts at rest at far_end + approach: the road ends
  // there, flat beyond (a forward vehicle's run-out past it is on the flat).
  const double taper = std::min(5.0, approach / 2);
  const double road_end = backward ? config.bridge.extent().far_end() + approach : x_end + 1.0;
  const double road_start = config.bridge.extent().start() - approach;  // (a left overhang's tip - approach)
  const RoadProfile road(config.road.roughness, road_start, road_end, taper, backward ? taper : 0.0);
  // The road is linear in the knot elevations: d road / d z_j is the road of
  // unit elevation at knot j (same interpolation, same taper).
  const auto& px = config.road.roughness.profile_x;
  const int nk = static_cast<int>(px.size());
  std::vector<RoadProfile> unit_roads;
  std::vector<int> column_of_knot;
  if (sensitivity) {
    column_of_knot.assign(nk, -1);
    for (size_t c = 0; c < sensitivity->knots.size(); ++c) {
      const int j = sensitivity->knots[c];
      BRVEAN_CHECK(j >= 0 && j < nk, "knot index out of range");
      column_of_knot[j] = static_cast<int>(c);
      RoughnessConfig unit = config.road.roughness;
      unit.profile_elevation.assign(nk, 0.0);
      unit.profile_elevation[j] = 1.0;
      unit_roads.emplace_back(unit, road_start, road_end, taper, backward ? taper : 0.0);
    }
  }
  const int steps = static_cast<int>(time.size()) - 1;
  road_u_.resize(static_cast<size_t>(steps + 1) * wheels_);
  road_rate_.resize(road_u_.size());
  // d road_u / d z_c for every (step, wheel), sparse: the knots whose
  // Catmull-Rom support (two intervals each side, and the 1 cm reading grid)
  // covers the wheel.
  if (sensitivity) sens_start_.reserve(road_u_.size() + 1);
  for (int k = 0; k <= steps; ++k)
    for (size_t v = 0; v < vs.vehicles.size(); ++v) {
      const double front = vs.trajectories[v].front(time[k]);
      for (int j = 0; j < vs.vehicles[v]->wheel_count(); ++j) {
        const double x = front - vs.vehicles[v]->wheels()[j].offset;
        road_u_[static_cast<size_t>(k) * wheels_ + vs.first_wheel[v] + j] = -road.elevation(x);  // downward
        road_rate_[static_cast<size_t>(k) * wheels_ + vs.first_wheel[v] + j] =
            -road.slope(x) * vs.trajectories[v].rate(time[k]);
        if (!sensitivity) continue;
        const int in = static_cast<int>(std::upper_bound(px.begin(), px.end(), x) - px.begin()) - 1;
        sens_start_.push_back(static_cast<int>(sens_col_.size()));
        for (int q = std::max(0, in - 2); q <= std::min(nk - 1, in + 3); ++q)
          if (column_of_knot[q] >= 0) {
            const RoadProfile& unit = unit_roads[column_of_knot[q]];
            const double d = -unit.elevation(x), r = -unit.slope(x) * vs.trajectories[v].rate(time[k]);
            if (d != 0.0 || r != 0.0) {
              sens_col_.push_back(column_of_knot[q]);
              sens_val_.push_back(d);
              sens_rate_.push_back(r);
            }
          }
      }
    }
  if (sensitivity) sens_start_.push_back(static_cast<int>(sens_col_.size()));
}

CouplingStep::CouplingStep(int wheels, double tolerance, int max_iterations)
    : tolerance_(tolerance),
      max_iterations_(max_iterations),
      f_(wheels),
      dp_(wheels),
      d_(Matrix::Zero(wheels, wheels)),
      jac_(wheels, wheels),
      lu_(wheels) {}

CouplingStatus CouplingStep::solve(VehicleSet& vs, const Eigen::Ref<const Vector>& road, const Vector& b_hist,
                                   const Matrix& g, Vector& p, Vector& u) {
  CouplingStatus status;
  const int wheels = vs.wheels;
  for (;;) {
    ++status.iterations;
    u = road + b_hist + g * p;
    for (size_t v = 0; v < vs.vehicles.size(); ++v) {
      const int n = vs.vehicles[v]->wheel_count(), o = vs.first_wheel[v];
      vs.vehicles[v]->forces(u.segment(o, n), f_.segment(o, n), d_.block(o, o, n, n));
    }
    // Newton on R(P) = P - F(u(P)): (I - dF/du G) dP = R.
    jac_.noalias() = -d_ * g;
    jac_.diagonal().array() += 1.0;
    // The same matrix as the last factored (an iteration whose vehicles kept
    // their branches, in this step's fixed g): the same factors.
    if (factored_jac_.rows() != jac_.rows() || factored_jac_ != jac_) {
      lu_.compute(jac_);
      factored_jac_ = jac_;
    }
    dp_ = lu_.solve(p - f_);
    p -= dp_;
    status.change = 0;
    for (int j = 0; j < wheels; ++j)
      status.change = std::max(status.change, std::abs(dp_(j)) / std::max(std::abs(p(j)), vs.p_static(j)));
    if (!std::isfinite(status.change)) {
      status.finite = false;
      return status;
    }
    if (status.change <= tolerance_) break;
    if (status.iterations >= max_iterations_) return status;
  }
  status.converged = true;
  for (int j = 0; j < wheels; ++j) p(j) = std::max(0.0, p(j));
  u = road + b_hist + g * p;
  return status;
}

Recorder::Recorder(const std::vector<CompiledOutput>& outputs, const EnvelopeLayout& envelope,
                   const WheelSiteTable& sites, const VehicleSet& vs, const Matrix& static_w, int steps,
                   SimulationResult* res)
    : outputs_(outputs), envelope_(envelope), sites_(sites), vehicles_(vs), static_w_(static_w), res_(res),
      histories_(envelope.first >= 0 ? envelope.first : static_cast<int>(outputs.size())) {
  // Each wheel by its side (left, right; centre for an axle's only load),
  // on a beam too, where both wheels of an axle act on the centre line:
  // the names stay unique.
  for (size_t v = 0; v < vs.vehicles.size(); ++v)
    for (const auto& w : vs.vehicles[v]->wheels())
      res->wheel_columns.push_back("wheel:" + std::to_string(v) + ":" + std::to_string(w.axle) + ":" + w.side);
  for (int o = 0; o < histories_; ++o) res->output_columns.push_back(outputs[o].column);
  res->outputs = Matrix::Zero(steps + 1, histories_);
  res->static_outputs = Matrix::Zero(steps + 1, histories_);
  const auto lines = static_cast<Eigen::Index>(envelope.x.size());
  envelope_max_ = Matrix::Constant(lines, 3, -std::numeric_limits<double>::infinity());
  envelope_min_ = Matrix::Constant(lines, 3, std::numeric_limits<double>::infinity());
  res->wheel_forces = Matrix::Zero(steps + 1, vs.wheels);
  for (size_t v = 0; v < vs.vehicles.size(); ++v) {
    const std::string id = std::to_string(v);
    res->vehicle_columns.push_back("body_displacement:" + id);
    res->vehicle_columns.push_back("body_acceleration:" + id);
    if (vs.vehicles[v]->has_rotation()) {
      res->vehicle_columns.push_back("pitch:" + id);
      res->vehicle_columns.push_back("roll:" + id);
    }
  }
  res->vehicle_response = Matrix::Zero(steps + 1, static_cast<int>(res->vehicle_columns.size()));
  out_.resize(static_cast<Eigen::Index>(outputs.size()));
}

void Recorder::record(int k, const BridgeDynamics& bridge, const Vector& p) {
  const int wheels = vehicles_.wheels;
  const Vector& p_static = vehicles_.p_static;
  bridge.outputs(out_);
  for (size_t o = static_cast<size_t>(histories_); o < outputs_.size(); ++o) {  // envelopes: dynamic only
    double dyn = out_(o);
    for (int j = 0; j < wheels; ++j)
      if (sites_.site(k, j).on_bridge) dyn += outputs_[o].functional.load_term(sites_.raw(k, j), p(j));
    const size_t e = o - static_cast<size_t>(histories_);
    double& hi = envelope_max_(envelope_.line[e], envelope_.quantity[e]);
    double& lo = envelope_min_(envelope_.line[e], envelope_.quantity[e]);
    hi = std::max(hi, dyn);
    lo = std::min(lo, dyn);
  }
  for (size_t o = 0; o < static_cast<size_t>(histories_); ++o) {
    double dyn = out_(o), stat = 0;
    for (int j = 0; j < wheels; ++j) {
      const WheelSite& s = sites_.site(k, j);
      if (!s.on_bridge) continue;
      const LoadSite& raw = sites_.raw(k, j);
      dyn += outputs_[o].functional.load_term(raw, p(j));
      stat += outputs_[o].functional.load_term(raw, p_static(j));
      for (size_t a = 0; a < s.w.size(); ++a) stat += p_static(j) * s.val[a] * static_w_(o, s.w[a]);
    }
    res_->outputs(k, o) = dyn;
    res_->static_outputs(k, o) = stat;
  }
  res_->wheel_forces.row(k) = p.transpose();
  int col = 0;
  for (const auto& veh : vehicles_.vehicles) {
    const VehicleResponse r = veh->response();
    res_->vehicle_response(k, col++) = r.body_displacement;
    res_->vehicle_response(k, col++) = r.body_acceleration;
    if (veh->has_rotation()) {
      res_->vehicle_response(k, col++) = r.pitch;
      res_->vehicle_response(k, col++) = r.roll;
    }
  }
}

void Recorder::finish() {
  if (envelope_.first >= 0) {
    Envelopes& env = res_->envelopes;
    env.x = envelope_.x;
    auto column = [&](const Matrix& m, int q) {
      std::vector<double> v(env.x.size());
      for (size_t l = 0; l < v.size(); ++l) {
        const double value = m(static_cast<Eigen::Index>(l), q);
        v[l] = std::isinf(value) ? std::numeric_limits<double>::quiet_NaN() : value;  // never read: not available
      }
      return v;
    };
    env.moment_max = column(envelope_max_, kEnvelopeMoment);
    env.moment_min = column(envelope_min_, kEnvelopeMoment);
    env.shear_max = column(envelope_max_, kEnvelopeShear);
    env.shear_min = column(envelope_min_, kEnvelopeShear);
    env.deflection_max = column(envelope_max_, kEnvelopeDeflection);
    env.deflection_min = column(envelope_min_, kEnvelopeDeflection);
  }
  const auto rows = res_->wheel_forces.rows();
  for (size_t v = 0; v < vehicles_.vehicles.size(); ++v) {
    const Vehicle& veh = *vehicles_.vehicles[v];
    int max_axle = 0;
    for (const auto& w : veh.wheels()) max_axle = std::max(max_axle, w.axle);
    for (int a = 1; a <= max_axle; ++a) {
      res_->axle_columns.push_back("axle:" + std::to_string(v) + ":" + std::to_string(a));
      Vector sum = Vector::Zero(rows);
      for (int j = 0; j < veh.wheel_count(); ++j)
        if (veh.wheels()[j].axle == a) sum += res_->wheel_forces.col(vehicles_.first_wheel[v] + j);
      res_->axle_forces.conservativeResize(rows, static_cast<int>(res_->axle_columns.size()));
      res_->axle_forces.col(res_->axle_columns.size() - 1) = sum;
    }
  }
}

TangentStep::TangentStep(const RoadSensitivity& sensitivity, VehicleSet& vs, BridgeDynamics& bridge,
                         const std::vector<CompiledOutput>& outputs, int steps, SimulationResult* res)
    : vehicles_(vs), bridge_(bridge), outputs_(outputs), res_(res), wheels_(vs.wheels),
      columns_(static_cast<int>(sensitivity.knots.size())), lu_(vs.wheels) {
  if (!bridge.supports_tangent()) throw InternalError("road sensitivities need the modal bridge");
  for (auto& veh : vs.vehicles) {
    if (!veh->supports_tangent()) throw InternalError("road sensitivities: vehicle model without a tangent");
    veh->tangent_reset(columns_);
  }
  bridge.tangent_reset(columns_);
  for (Matrix* m : {&db_, &dr_, &drate_, &cv_, &rhs_, &dp_, &du_}) m->setZero(wheels_, columns_);
  dv_.setZero(wheels_, wheels_);
  a_.setZero(wheels_, wheels_);
  const int nout = static_cast<int>(outputs.size());
  out_.setZero(nout, columns_);
  res->output_sensitivity.assign(nout, Matrix::Zero(columns_, steps + 1));
  // Columns in increasing knot order are excited one after another as the
  // wheels reach their knots: only the first `active` are advanced (the rest
  // are zero and stay zero until a wheel reaches them).
  bool ordered = true;
  for (int c = 1; c < columns_; ++c) ordered = ordered && sensitivity.knots[c] > sensitivity.knots[c - 1];
  active_ = ordered ? 0 : columns_;
}

// One step of the tangent-linear model, after step k is committed:
//   du = dr + db_hist + G dP,  dP = Dv du + cv  =>  (I - Dv G) dP = Dv (dr + db_hist) + cv.
void TangentStep::step(int k, const RoadInputs& road, const WheelSiteTable& sites,
                       const std::vector<const WheelSite*>& step_sites, const Matrix& g) {
  const std::vector<int>& col = road.columns();
  const std::vector<double>& val = road.values();
  const std::vector<double>& rate = road.rate_values();
  for (int e = road.begin(k, 0); e < road.end(k, wheels_ - 1); ++e) active_ = std::max(active_, col[e] + 1);
  if (active_ == 0) return;
  const int nc = active_;
  auto db = db_.leftCols(nc), dr = dr_.leftCols(nc), drate = drate_.leftCols(nc), rhs = rhs_.leftCols(nc), dp = dp_.leftCols(nc),
       du = du_.leftCols(nc), out = out_.leftCols(nc);
  bridge_.tangent_predict(step_sites, db);
  dr.setZero();
  drate.setZero();
  for (int j = 0; j < wheels_; ++j)
    for (int e = road.begin(k, j); e < road.end(k, j); ++e) {
      dr_(j, col[e]) += val[e];
      drate_(j, col[e]) += rate[e];
    }
  dv_.setZero();
  for (size_t v = 0; v < vehicles_.vehicles.size(); ++v) {
    const int n = vehicles_.vehicles[v]->wheel_count(), o = vehicles_.first_wheel[v];
    vehicles_.vehicles[v]->tangent_road(dr.middleRows(o, n), drate.middleRows(o, n));
    vehicles_.vehicles[v]->tangent_forces(dv_.block(o, o, n, n), cv_.middleRows(o, n).leftCols(nc));
  }
  a_.noalias() = -dv_ * g;
  a_.diagonal().array() += 1.0;
  du = dr + db;
  rhs = cv_.leftCols(nc);
  rhs.noalias() += dv_ * du;
  lu_.compute(a_);
  dp = lu_.solve(rhs);
  du.noalias() += g * dp;
  for (size_t v = 0; v < vehicles_.vehicles.size(); ++v) {
    const int n = vehicles_.vehicles[v]->wheel_count(), o = vehicles_.first_wheel[v];
    vehicles_.vehicles[v]->tangent_commit(du_.middleRows(o, n).leftCols(nc), dp_.middleRows(o, n).leftCols(nc));
  }
  bridge_.tangent_commit(step_sites, dp);
  bridge_.tangent_outputs(out);
  for (size_t o = 0; o < outputs_.size(); ++o) {
    auto row = res_->output_sensitivity[o].col(k).head(nc);
    row = out.row(o).transpose();
    for (int j = 0; j < wheels_; ++j) {
      if (!sites.site(k, j).on_bridge) continue;
      const double unit = outputs_[o].functional.load_term(sites.raw(k, j), 1.0);
      if (unit != 0.0) row += unit * dp.row(j).transpose();
    }
  }
}

}  // namespace brvean::crossing
