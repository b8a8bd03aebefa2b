// The moving-force operator of the time-domain identification and the
// record at the identification rate. See identification.h.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/impulse_response.h"
#include "brvean/thread_pool.h"
#include "identification.h"

namespace brvean::identification {

ResampledRecord Resample(const MeasuredRecord& record, double rate_hz) {
  const int nr = static_cast<int>(record.time.size()),
            nc = static_cast<int>(record.channels.size());
  if (nr < 4) throw InputError(record.file + ": too few samples");
  UniformTimeStep(record.time, record.lines, record.file);
  const double dt_rec = (record.time.back() - record.time.front()) / (nr - 1);
  ResampledRecord r;
  r.block = std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * dt_rec))));
  const int nt = nr / r.block;
  r.dt = r.block * dt_rec;
  r.time.resize(nt);
  r.values = Matrix::Zero(nt, nc);
  for (int k = 0; k < nt; ++k) {
    double t = 0;
    for (int b = 0; b < r.block; ++b) t += record.time[k * r.block + b];
    r.time[k] = t / r.block;
    for (int b = 0; b < r.block; ++b)
      r.values.row(k) += record.values.row(k * r.block + b) / r.block;
  }
  return r;
}

std::vector<AxleWindow> AxleWindows(const Config& config, const std::vector<double>& time,
                                    int* unknowns) {
  std::vector<AxleWindow> axles;
  const BridgeExtent extent = config.bridge.extent();
  for (size_t v = 0; v < config.vehicles.size(); ++v)
    for (const AxleLine& line : AxleLayoutOf(config.vehicles[v], config.bridge).axles) {
      AxleWindow a;
      static_cast<AxleLine&>(a) = line;
      a.vehicle = static_cast<int>(v);
      a.trajectory =
          Trajectory(config.vehicles[v], config.road.approach, config.bridge.extent().far_end(), config.bridge.extent().start());
      axles.push_back(a);
    }
  *unknowns = 0;
  for (auto& a : axles) {
    for (size_t k = 0; k < time.size(); ++k)
      if (extent.on_deck(a.trajectory.axle(time[k], a.offset))) {
        if (a.first < 0) a.first = static_cast<int>(k);
        a.last = static_cast<int>(k);
      }
    if (a.first < 0)
      throw InputError(config.source_file + ": vehicles[" + std::to_string(a.vehicle) + "] axle " +
                       std::to_string(a.number) + " is never on the span during the record");
    a.column = *unknowns;
    *unknowns += a.length();
  }
  return axles;
}

namespace {

// Nodal loads of a unit axle force at x (and, if asked, each wheel's site).
Vector UnitAxleLoad(const BridgeModel& model, const AxleLine& ax, double x,
                    std::vector<LoadSite>* sites) {
  const int n = model.dof_count();
  Vector f = Vector::Zero(n);
  if (sites) sites->clear();
  for (size_t w = 0; w < ax.y.size(); ++w) {
    LoadSite site = model.vertical_load(x, ax.y[w]);
    if (site.on_bridge) f += ax.share[w] * site.load.dense(n);
    if (sites) sites->push_back(site);
  }
  return f;
}

// The same load on the first nm modes, q = Phi^T f, from the wheels'
// sparse rows (a few dozen dofs each) and the shapes' transpose (nm x n: a
// dof's nm values contiguous) instead of a dense n-vector and an n x nm
// product (0.3 s of the Ma Tau Wai record's 1400 columns).
void AddModalLoad(const Matrix& shapes_t, double share, const LoadSite& site, Vector* s) {
  if (!site.on_bridge) return;
  for (size_t k = 0; k < site.load.index.size(); ++k)
    s->noalias() += (share * site.load.value[k]) * shapes_t.col(site.load.index[k]);
}
Vector ModalAxleLoad(const BridgeModel& model, const Matrix& shapes_t, const AxleLine& ax,
                     double x) {
  Vector s = Vector::Zero(shapes_t.rows());
  for (size_t w = 0; w < ax.y.size(); ++w)
    AddModalLoad(shapes_t, ax.share[w], model.vertical_load(x, ax.y[w]), &s);
  return s;
}
// The same from the wheels' sites already found (UnitAxleLoad's).
Vector ModalAxleLoad(const Matrix& shapes_t, const AxleLine& ax,
                     const std::vector<LoadSite>& sites) {
  Vector s = Vector::Zero(shapes_t.rows());
  for (size_t w = 0; w < sites.size(); ++w) AddModalLoad(shapes_t, ax.share[w], sites[w], &s);
  return s;
}

}  // namespace

MovingForceOperator BuildMovingForceOperator(const PreparedBridge& prepared, const Config& config,
                                             const std::vector<const ResponseFunctional*>& rows,
                                             const std::vector<AxleWindow>& axles,
                                             const std::vector<double>& time, double dt,
                                             int unknowns) {
  const BridgeModel& model = *prepared.model;
  const NaturalModes& modes = prepared.modes;
  const BridgeExtent extent = config.bridge.extent();
  const int nm = std::min<int>(config.analysis.modes, static_cast<int>(modes.omega.size()));
  const int nc = static_cast<int>(rows.size()), nt = static_cast<int>(time.size()), ns = 3 * nm;
  // The modal oscillators on q_sub sub-steps per identification step (at
  // most 1 ms and T1/100): the forces are piecewise linear between
  // identification samples and move with the axles inside a step.
  const int q_sub = std::max(
      1, static_cast<int>(std::ceil(dt / std::min(1e-3, 2 * M_PI / modes.omega(0) / 100))));
  const double dtf = dt / q_sub;
  const int nf = (nt - 1) * q_sub + 1;
  const ModalStateSpace fine =
      ModalImpulseStateSpace(modes, nm, prepared.damping,
                             {dtf, config.analysis.newmark_beta, config.analysis.newmark_gamma});
  // impulse[d]: each mode's state d fine steps after a unit load, d < 2 q_sub
  // (the span of a sample's hat).
  std::vector<Vector> impulse{fine.initial};
  for (int d = 1; d < 2 * q_sub; ++d) impulse.push_back(AdvanceModes(fine.step, impulse.back()));
  MovingForceOperator op;
  op.steps = nt;
  op.channels = nc;
  op.step = StepPowers(fine.step, q_sub).back();
  // The channels on the modal states (accelerometers and dynamic reactions
  // read the velocities and accelerations too), and the static correction of
  // the truncated modes (on the displacement part: a truncated mode's
  // quasi-static response has no velocity or acceleration).
  const int n = model.dof_count();
  op.output = Matrix::Zero(nc, ns);
  Matrix out_modal(nc, nm);
  Matrix kinv_rows(n, nc);
  for (int c = 0; c < nc; ++c) {
    for (int m = 0; m < nm; ++m) {
      out_modal(c, m) = rows[c]->row.dot(modes.shapes.col(m));
      op.output(c, 3 * m) = out_modal(c, m);
      op.output(c, 3 * m + 1) = rows[c]->row_velocity.dot(modes.shapes.col(m));
      op.output(c, 3 * m + 2) = rows[c]->row_acceleration.dot(modes.shapes.col(m));
    }
    kinv_rows.col(c) = rows[c]->row.dense(n);
  }
  kinv_rows = prepared.k_solver.solve(kinv_rows);
  const Vector inv_w2 = modes.omega.head(nm).cwiseInverse().cwiseAbs2();
  const Matrix shapes_t = modes.shapes.leftCols(nm).transpose();

  op.sample.resize(unknowns);
  op.near.resize(nc, unknowns);
  op.state.resize(ns, unknowns);
  const double t0 = time.front();
  // One column per (axle, sample), each written by one job: on the hardware
  // threads, every column's arithmetic as in one thread.
  std::vector<std::pair<const AxleWindow*, int>> columns;
  for (const AxleWindow& ax : axles)
    for (int j = ax.first; j <= ax.last; ++j) columns.emplace_back(&ax, j);
  ParallelFor(columns.size(), HardwareThreads(), [&](size_t q) {
    const AxleWindow& ax = *columns[q].first;
    const int j = columns[q].second;
    const int col = ax.column + (j - ax.first);
    // The hat of sample j over fine steps i in (j-1, j+1) identification
    // steps: the modal states at step j (the impulses up to its instant) and
    // at step j + 1 (all of them).
    Vector at_j = Vector::Zero(ns), after = Vector::Zero(ns);
    for (int i = std::max(0, (j - 1) * q_sub + 1); i <= std::min(nf - 1, (j + 1) * q_sub - 1);
         ++i) {
      const double hat = 1.0 - std::abs(i - j * q_sub) / static_cast<double>(q_sub);
      const double x = ax.trajectory.axle(t0 + i * dtf, ax.offset);
      if (hat <= 0 || !extent.on_deck(x)) continue;
      const Vector s = hat * ModalAxleLoad(model, shapes_t, ax, x);
      for (int m = 0; m < nm; ++m) {
        if (i <= j * q_sub)
          at_j.segment<3>(3 * m) += s(m) * impulse[j * q_sub - i].segment<3>(3 * m);
        after.segment<3>(3 * m) += s(m) * impulse[(j + 1) * q_sub - i].segment<3>(3 * m);
      }
    }
    op.sample[col] = j;
    op.state.col(col) = after;
    Vector near = op.output * at_j;
    std::vector<LoadSite> sites;
    const Vector f = UnitAxleLoad(model, ax, ax.trajectory.axle(time[j], ax.offset), &sites);
    const Vector s = ModalAxleLoad(shapes_t, ax, sites);
    // Quasi-static response of the truncated modes, at the loaded step.
    for (int c = 0; c < nc; ++c) {
      double corr = kinv_rows.col(c).dot(f) - out_modal.row(c).dot(s.cwiseProduct(inv_w2));
      for (size_t w = 0; w < sites.size(); ++w)
        if (sites[w].on_bridge) corr += rows[c]->load_term(sites[w], ax.share[w]);
      near(c) += corr;
    }
    op.near.col(col) = near;
  });
  return op;
}

Matrix MovingForceOperator::dense() const {
  Matrix a = Matrix::Zero(static_cast<Eigen::Index>(steps) * channels, columns());
  for (int i = 0; i < columns(); ++i) {
    const int j = sample[i];
    a.col(i).segment(static_cast<Eigen::Index>(j) * channels, channels) = near.col(i);
    Vector x = state.col(i);
    for (int k = j + 1; k < steps; ++k) {
      a.col(i).segment(static_cast<Eigen::Index>(k) * channels, channels) = output * x;
      x = AdvanceModes(step, x);
    }
  }
  return a;
}

Vector MovingForceOperator::apply(const Vector& f) const {
  if (f.size() != columns())
    throw InternalError("MovingForceOperator::apply: " + std::to_string(f.size()) + " forces for " +
                        std::to_string(columns()) + " columns");
  // The modal state of the whole load carried step by step: x(k + 1) =
  // S x(k) + the states the columns of step k leave.
  std::vector<std::vector<int>> at(steps);
  for (int i = 0; i < columns(); ++i) at[sample[i]].push_back(i);
  Vector y(static_cast<Eigen::Index>(steps) * channels);
  Vector x = Vector::Zero(step.cols());
  for (int k = 0; k < steps; ++k) {
    Vector yk = output * x;
    for (int i : at[k]) yk += f(i) * near.col(i);
    y.segment(static_cast<Eigen::Index>(k) * channels, channels) = yk;
    x = AdvanceModes(step, x);
    for (int i : at[k]) x += f(i) * state.col(i);
  }
  return y;
}

}  // namespace brvean::identification
