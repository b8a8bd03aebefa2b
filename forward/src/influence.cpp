// Static influence lines with one CHOLMOD factorization and blocked solves.
#include "brvean/influence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/outputs.h"
#include "brvean/sparse_solver.h"

namespace brvean {

InfluenceTable StaticInfluence(const BridgeModel& model, const std::vector<CompiledOutput>& outputs,
                               const std::vector<WheelLoad>& loads,
                               const std::vector<double>& positions) {
  SparseSpdSolver solver;
  if (!solver.factor(model.stiffness()))
    throw RunError("bridge stiffness is singular (a mechanism): check supports and sections");
  const int n = model.dof_count();
  const int npos = static_cast<int>(positions.size());
  InfluenceTable table;
  table.position = positions;
  table.values = Matrix::Zero(npos, static_cast<int>(outputs.size()));
  // Dense recovery rows once; blocked right-hand sides bound the memory.
  Matrix rows(static_cast<int>(outputs.size()), n);
  for (size_t o = 0; o < outputs.size(); ++o) rows.row(o) = outputs[o].functional.row.dense(n);
  constexpr int kBlock = 256;
  for (int start = 0; start < npos; start += kBlock) {
    const int count = std::min(kBlock, npos - start);
    Matrix rhs = Matrix::Zero(n, count);
    std::vector<std::vector<std::pair<LoadSite, double>>> sites(count);
    for (int c = 0; c < count; ++c) {
      for (const WheelLoad& w : loads) {
        LoadSite site = model.vertical_load(positions[start + c] - w.offset, w.y);
        if (!site.on_bridge) continue;
        for (size_t k = 0; k < site.load.index.size(); ++k)
          rhs(site.load.index[k], c) += w.force * site.load.value[k];
        sites[c].emplace_back(std::move(site), w.force);
      }
    }
    const Matrix d = solver.solve(rhs);
    const Matrix r = rows * d;  // outputs x count
    for (int c = 0; c < count; ++c) {
      for (size_t o = 0; o < outputs.size(); ++o) {
        double v = r(o, c);
        for (const auto& [site, force] : sites[c]) v += outputs[o].functional.load_term(site, force);
        table.values(start + c, o) = v;
      }
    }
  }
  return table;
}


InfluenceTable ConfigInfluence(const Config& config, bool unit, double step, std::vector<std::string>* columns,
                               std::string* description) {
  if (!(step > 0) || !std::isfinite(step))
    throw InputError("--step: must be a positive length in m");
  if (config.outputs.empty())
    throw InputError(config.source_file + ": outputs: influence needs at least one output "
                     "(sections, deflections or gauges)");
  std::vector<WheelLoad> loads;
  // Over the whole deck: a skewed deck's lanes off the centre line start and
  // end up to `overhang` (width/2 tan(skew)) before and after its centre
  // line's ends (a load off the deck adds nothing).
  const BridgeExtent extent = config.bridge.extent();
  double length = extent.far_end() - extent.near_end();
  if (unit) {
    double y = config.bridge.width / 2;
    if (!config.vehicles.empty() && config.vehicles[0].centreline_y)
      y = *config.vehicles[0].centreline_y;
    loads.push_back({1, "centre", 0.0, y, 1.0});
  } else {
    if (config.vehicles.empty())
      throw InputError(config.source_file + ": vehicles: influence needs a vehicle (or --unit)");
    loads = StaticWheelLoads(config.vehicles[0], config.bridge);
    double last = 0;
    for (const auto& w : loads) last = std::max(last, w.offset);
    length += last;
  }
  // Counted in double first: a tiny step must not overflow an int. The grid
  // keeps the structure's start (the first support, a left overhang's tip)
  // on it; a skewed deck's corners before it take `before` more steps.
  const double before = std::ceil((extent.start() - extent.near_end()) / step - 1e-9);
  const double count = before + std::ceil((length - (extent.start() - extent.near_end())) / step - 1e-9);
  if (!(count <= 1e7)) {
    char what[120];
    std::snprintf(what, sizeof what, "--step: %.3g load positions (more than 1e7); use a larger step", count);
    throw InputError(what);
  }
  const int steps = static_cast<int>(count);
  std::vector<double> positions;
  // Front-axle positions from the deck's start (0 at the first support on
  // the centre line; a left overhang's tip or a skewed deck's corner before
  // it) over the length and the overhangs.
  const double last = extent.near_end() + length;
  for (int k = 0; k <= steps; ++k)
    positions.push_back(std::max(extent.near_end(), std::min(last, extent.start() + (k - before) * step)));

  const auto model = BuildBridgeModel(config.bridge, RequiredMeshLinesX(config.outputs));
  const auto compiled = CompileOutputs(*model, config.outputs);
  const InfluenceTable table = StaticInfluence(*model, compiled, loads, positions);

  if (columns) {
    columns->clear();
    for (const auto& c : compiled) columns->push_back(c.column);
  }
  if (description) *description = model->description();
  return table;
}

}  // namespace brvean
