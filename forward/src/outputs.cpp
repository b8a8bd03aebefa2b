// Compiles configured outputs into response functionals.
#include "brvean/outputs.h"

namespace brvean {

std::vector<CompiledOutput> CompileOutputs(const BridgeModel& model, const OutputsConfig& outputs, double alpha,
                                           double beta) {
  std::vector<CompiledOutput> compiled;
  for (const auto& s : outputs.sections)
    compiled.push_back({"moment:" + s.name, model.section_moment(s.x)});
  for (const auto& d : outputs.deflections)
    compiled.push_back({"deflection:" + d.name, model.deflection(d.x, d.y)});
  for (const auto& g : outputs.gauges)
    compiled.push_back({"strain:" + g.name, model.gauge_strain(g.x, g.girders)});
  for (const auto& a : outputs.accelerations)
    compiled.push_back({"acceleration:" + a.name, model.acceleration(a.x, a.y)});
  for (const auto& r : outputs.reactions)
    compiled.push_back({"reaction:" + r.name, model.support_reaction(r.support, alpha, beta)});
  return compiled;
}

}  // namespace brvean
