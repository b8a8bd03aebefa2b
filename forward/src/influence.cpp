// Static influence lines with one CHOLMOD factorization and blocked solves.
#include "brvean/influence.h"

#include <algorithm>

#include "brvean/errors.h"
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

}  // namespace brvean
