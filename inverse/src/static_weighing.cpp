// Static weighing (bridge weigh-in-motion): Moses' influence-line fit of the
// axle weights, influence lines calibrated from a known truck, and the
// channels' static responses to a unit axle load they share with the
// time-domain method. See force_identification.h.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "brvean/errors.h"
#include "brvean/validation.h"
#include "identification.h"

namespace brvean {

std::vector<GroupWeight> AxleGroupWeights(const Config& config, const std::vector<double>& static_weights,
                                          double group_spacing) {
  std::vector<GroupWeight> groups;
  size_t index = 0;
  for (size_t v = 0; v < config.vehicles.size(); ++v) {
    const std::vector<AxleLine> axles = AxleLayoutOf(config.vehicles[v], config.bridge).axles;
    for (size_t a = 0; a < axles.size(); ++a, ++index) {
      BRVEAN_CHECK(index < static_weights.size(), "one static weight per axle");
      const bool joins = a > 0 && std::abs(axles[a].offset - axles[a - 1].offset) < group_spacing;
      if (!joins) groups.push_back({"", static_cast<int>(v), axles[a].number, axles[a].number, 0.0});
      groups.back().last_axle = axles[a].number;
      groups.back().weight += static_weights[index];
    }
  }
  BRVEAN_CHECK(index == static_weights.size(), "one static weight per axle");
  for (GroupWeight& g : groups)
    g.name = "group:" + std::to_string(g.vehicle) + ":" + std::to_string(g.first_axle) +
             (g.last_axle > g.first_axle ? "-" + std::to_string(g.last_axle) : "");
  return groups;
}

std::vector<GroupWeight> VehicleWeights(const Config& config, const std::vector<double>& static_weights) {
  std::vector<GroupWeight> vehicles;
  for (const GroupWeight& g : AxleGroupWeights(config, static_weights, 1e9)) {
    GroupWeight v = g;
    v.name = "vehicle:" + std::to_string(g.vehicle);
    vehicles.push_back(v);
  }
  return vehicles;
}
namespace identification {

std::vector<const ResponseFunctional*> ChannelFunctionals(const PreparedBridge& prepared, const MeasuredRecord& record,
                                                          bool static_response) {
  std::vector<const ResponseFunctional*> rows;
  for (const auto& ch : record.channels) {
    const CompiledOutput* found = nullptr;
    for (const auto& o : prepared.outputs)
      if (!found && OutputColumnMatches(o.column, ch)) found = &o;
    if (!found) throw InputError(record.file + ": channel '" + ch + "' is not an output of the config");
    // Static weighing and the kinematics fit read the static response: an
    // accelerometer has none (a reaction's is its stiffness row).
    if (static_response && found->functional.row.index.empty() && found->functional.reads_motion())
      throw InputError(record.file + ": channel '" + ch + "' (" + found->column +
                       ") has no static response: static weighing (moses) and the speed/spacing fit use moments, "
                       "strains, deflections or reactions");
    rows.push_back(&found->functional);
  }
  return rows;
}

StaticAxleResponse::StaticAxleResponse(const PreparedBridge& prepared, const MeasuredRecord& record)
    : model_(*prepared.model), rows_(ChannelFunctionals(prepared, record, true)) {
  const int n = model_.dof_count();
  kinv_rows_.resize(n, static_cast<int>(rows_.size()));
  for (size_t c = 0; c < rows_.size(); ++c) kinv_rows_.col(c) = rows_[c]->row.dense(n);
  kinv_rows_ = prepared.k_solver.solve(kinv_rows_);
}

void StaticAxleResponse::add(const AxleLine& axle, double x, Eigen::Ref<Vector> out) const {
  for (size_t w = 0; w < axle.y.size(); ++w) {
    const LoadSite site = model_.vertical_load(x, axle.y[w]);
    if (!site.on_bridge) continue;
    for (size_t c = 0; c < rows_.size(); ++c)
      out(c) += axle.share[w] * (site.load.dot(kinv_rows_.col(c)) + rows_[c]->load_term(site, 1.0));
  }
}

Vector ChannelWeights(const MeasuredRecord& record) {
  const std::vector<double> sigma = ChannelNoise(record);
  Vector weight(static_cast<int>(sigma.size()));
  for (size_t c = 0; c < sigma.size(); ++c) weight(c) = 1.0 / sigma[c];
  return weight;
}

namespace {
// Linear interpolation of column c of a table at x (0 outside the span).
double TableAt(const InfluenceLineTable& t, int c, double x) {
  if (x <= t.x.front() || x >= t.x.back()) return 0.0;
  const auto it = std::upper_bound(t.x.begin(), t.x.end(), x);
  const size_t j = static_cast<size_t>(it - t.x.begin()) - 1;
  const double f = (x - t.x[j]) / (t.x[j + 1] - t.x[j]);
  return (1 - f) * t.values(j, c) + f * t.values(j + 1, c);
}

}  // namespace

IdentificationResult StaticWeights(const Config& config, const MeasuredRecord& record,
                                   const InfluenceLineTable* table, const PreparedBridge* prepared) {
  const auto start = std::chrono::steady_clock::now();
  IdentificationResult res;
  res.channels = record.channels;
  if (config.vehicles.empty()) throw InputError(config.source_file + ": vehicles: identify needs the axle positions");
  const int nc = static_cast<int>(record.channels.size()), nt = static_cast<int>(record.time.size());
  const Vector weight = ChannelWeights(record);
  // The influence lines: a calibrated table's, or the model's.
  std::vector<int> table_column(nc, -1);
  std::unique_ptr<StaticAxleResponse> model_lines;
  if (table) {
    for (int c = 0; c < nc; ++c) {
      const auto it = std::find(table->channels.begin(), table->channels.end(), record.channels[c]);
      if (it == table->channels.end())
        throw InputError(record.file + ": channel '" + record.channels[c] + "' has no calibrated influence line");
      table_column[c] = static_cast<int>(it - table->channels.begin());
    }
  } else {
    model_lines = std::make_unique<StaticAxleResponse>(*prepared, record);
  }
  struct StaticAxle {
    Trajectory trajectory;
    AxleLine lines;
    bool seen = false;
  };
  std::vector<StaticAxle> axles;
  for (size_t v = 0; v < config.vehicles.size(); ++v)
    for (const AxleLine& lines : AxleLayoutOf(config.vehicles[v], config.bridge).axles) {
      axles.push_back({Trajectory(config.vehicles[v], config.road.approach, config.bridge.extent().far_end(), config.bridge.extent().start()), lines});
      res.axle_columns.push_back("axle:" + std::to_string(v) + ":" + std::to_string(lines.number));
    }
  const int na = static_cast<int>(axles.size());
  const BridgeExtent extent = config.bridge.extent();
  Matrix a_mat = Matrix::Zero(nt * nc, na);
  Vector y(nt * nc), line(nc);
  res.forces = Matrix::Constant(nt, na, NAN);
  for (int k = 0; k < nt; ++k) {
    for (int c = 0; c < nc; ++c) y(k * nc + c) = weight(c) * record.values(k, c);
    for (int i = 0; i < na; ++i) {
      StaticAxle& ax = axles[i];
      const double x = ax.trajectory.axle(record.time[k], ax.lines.offset);
      if (!extent.on_deck(x)) continue;
      ax.seen = true;
      res.forces(k, i) = 0;  // marks "on the span"; filled below
      line.setZero();
      if (table) {
        for (int c = 0; c < nc; ++c) line(c) = TableAt(*table, table_column[c], x);
      } else {
        model_lines->add(ax.lines, x, line);
      }
      a_mat.block(k * nc, i, nc, 1) = weight.cwiseProduct(line);
    }
  }
  for (int i = 0; i < na; ++i)
    if (!axles[i].seen) throw InputError(config.source_file + ": " + res.axle_columns[i] + " is never on the span during the record");
  if (nc * nt < na) throw InputError(record.file + ": fewer samples than axles");
  const Vector wts = a_mat.colPivHouseholderQr().solve(y);
  {
    // Axles whose influence-line columns are nearly dependent (e.g. a tandem
    // spaced closer than the lines can resolve) cannot be weighed separately.
    const Eigen::JacobiSVD<Matrix> svd(a_mat);
    const Vector sv = svd.singularValues();
    const double cond = sv(0) / std::max(sv(sv.size() - 1), 1e-300);
    // Measured on Ma Tau Wai: 3.3 at 4.6 m spacing, 7 at 2 m, 14 at 1 m, 45 at
    // 0.3 m (weights there off by a factor 10); the split errors grow with it.
    res.condition_number = cond;
    if (cond > 30) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "ill-conditioned: the axle weights are poorly separable from these records (condition number "
                    "%.3g); the gross weight is reliable, the split is not",
                    cond);
      res.warning = text;
    }
  }
  const Vector fit = a_mat * wts;
  res.residual_norm = (fit - y).norm();
  for (int i = 0; i < na; ++i) {
    res.static_weights.push_back(wts(i));
    res.gross_weight += wts(i);
    for (int k = 0; k < nt; ++k)
      if (!std::isnan(res.forces(k, i))) res.forces(k, i) = wts(i);
  }
  res.time = record.time;
  res.measured = record.values;
  res.fit.resize(nt, nc);
  for (int k = 0; k < nt; ++k)
    for (int c = 0; c < nc; ++c) res.fit(k, c) = fit(k * nc + c) / weight(c);
  res.unknowns = na;
  res.equations = nt * nc;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace identification

using identification::StaticWeights;

InfluenceLineTable CalibrateInfluenceLines(const Config& config, const MeasuredRecord& record, int intervals) {
  if (config.vehicles.size() != 1)
    throw InputError(config.source_file + ": influence-line calibration needs exactly one (known) vehicle");
  if (intervals < 4) throw InputError(config.source_file + ": influence-line calibration needs at least 4 intervals");
  if (config.bridge.extent().has_overhangs())
    throw InputError(config.source_file + ": influence-line calibration is not available yet on a bridge with overhangs "
                     "(its lines are fitted between the end supports)");
  ValidateConfig(config);
  const VehicleConfig& vehicle = config.vehicles[0];
  const std::vector<AxleLine> axles = AxleLayoutOf(vehicle, config.bridge).axles;
  const BridgeExtent extent = config.bridge.extent();
  const Trajectory trajectory(vehicle, config.road.approach, config.bridge.extent().far_end(), config.bridge.extent().start());
  const double span = extent.length(), dx = span / intervals;
  const int nu = intervals - 1;  // interior ordinates; IL = 0 at both supports
  const int nt = static_cast<int>(record.time.size()), nc = static_cast<int>(record.channels.size());
  Matrix a = Matrix::Zero(nt, nu);
  bool seen = false;
  for (int k = 0; k < nt; ++k)
    for (size_t i = 0; i < axles.size(); ++i) {
      const double x = trajectory.axle(record.time[k], axles[i].offset);
      if (!extent.on_deck(x)) continue;
      seen = true;
      const double u = x / dx;
      const int j = std::min(intervals - 1, static_cast<int>(u));
      const double f = u - j;
      // hat functions of ordinates j and j+1 (ordinate m is unknown m-1)
      if (j >= 1) a(k, j - 1) += axles[i].load * (1 - f);
      if (j + 1 <= nu) a(k, j) += axles[i].load * f;
    }
  if (!seen) throw InputError(config.source_file + ": vehicles[0] is never on the span during the record");
  // Second differences of the ordinates (with the zero end values).
  Matrix d2 = Matrix::Zero(nu, nu);
  for (int m = 0; m < nu; ++m) {
    d2(m, m) = -2;
    if (m > 0) d2(m, m - 1) = 1;
    if (m + 1 < nu) d2(m, m + 1) = 1;
  }
  // The smoothing weight by generalised cross validation over all channels:
  // GCV(mu) = n ||Y - A X_mu||^2 / (n - trace H_mu)^2 (a two-axle truck
  // leaves the lines poorly determined at the wavelength 2 x spacing, where
  // W1 + W2 e^{-ik s} is smallest, and the record's dynamics and noise are
  // amplified there without it).
  const Matrix ata = a.transpose() * a;
  const Matrix reg = d2.transpose() * d2;
  const Matrix aty = a.transpose() * record.values;
  const double yty = record.values.squaredNorm(), scale = ata.trace() / reg.trace();
  double best_gcv = INFINITY, mu = 0;
  Matrix ordinates;
  for (double e = -10; e <= 2.01; e += 0.25) {
    const double m = scale * std::pow(10.0, e);
    const Eigen::LDLT<Matrix> ldlt(ata + m * reg);
    if (ldlt.info() != Eigen::Success) continue;
    const Matrix x = ldlt.solve(aty);
    // ||Y - A X||^2 = Y'Y - 2 X'A'Y + X'A'A X, per channel summed
    const double rss = std::max(0.0, yty - 2 * (x.cwiseProduct(aty)).sum() + (x.cwiseProduct(ata * x)).sum());
    const double dof = nt - ldlt.solve(ata).trace();
    if (!(dof > 0)) continue;
    const double gcv = nt * nc * rss / (dof * dof);
    if (gcv < best_gcv) best_gcv = gcv, mu = m, ordinates = x;
  }
  if (!std::isfinite(best_gcv))
    throw InputError(record.file + ": the record does not determine the influence lines (the axles cover too little of the span)");
  InfluenceLineTable t;
  t.channels = record.channels;
  t.smoothing = mu / scale;
  t.values = Matrix::Zero(intervals + 1, nc);
  for (int m = 0; m <= intervals; ++m) t.x.push_back(m * dx);
  t.x.back() = span;
  t.values.middleRows(1, nu) = ordinates;
  return t;
}

IdentificationResult IdentifyStaticWeights(const Config& config, const MeasuredRecord& record,
                                           const InfluenceLineTable* table) {
  ValidateConfig(config);
  if (table) return StaticWeights(config, record, table, nullptr);
  const auto prepared = PrepareBridge(config);
  return StaticWeights(config, record, nullptr, prepared.get());
}


}  // namespace brvean
