// Compiles configured outputs into response functionals.
#include "brvean/outputs.h"

#include "brvean/errors.h"

namespace brvean {

std::vector<OutputColumn> OutputNames(const OutputsConfig& outputs) {
  std::vector<OutputColumn> names;
  for (const auto& s : outputs.sections) names.push_back({s.name, "moment:" + s.name});
  for (const auto& d : outputs.deflections) names.push_back({d.name, "deflection:" + d.name});
  for (const auto& g : outputs.gauges) names.push_back({g.name, "strain:" + g.name});
  for (const auto& a : outputs.accelerations) names.push_back({a.name, "acceleration:" + a.name});
  for (const auto& r : outputs.reactions) names.push_back({r.name, "reaction:" + r.name});
  for (const auto& s : outputs.shears) names.push_back({s.name, "shear:" + s.name});
  for (const auto& r : outputs.rotations) names.push_back({r.name, "rotation:" + r.name});
  return names;
}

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
  for (const auto& s : outputs.shears) compiled.push_back({"shear:" + s.name, model.section_shear(s.x)});
  for (const auto& r : outputs.rotations) compiled.push_back({"rotation:" + r.name, model.rotation(r.x, r.y)});
  return compiled;
}

EnvelopeLayout AppendEnvelopeOutputs(const BridgeModel& model, std::vector<CompiledOutput>* outputs) {
  EnvelopeLayout layout;
  layout.first = static_cast<int>(outputs->size());
  const std::vector<BridgeModel::MeshLine> lines = model.mesh_lines();
  auto add = [&](int line, int quantity, ResponseFunctional f) {
    outputs->push_back({"envelope:" + std::to_string(line) + ":" + std::to_string(quantity), std::move(f)});
    layout.line.push_back(line);
    layout.quantity.push_back(quantity);
  };
  for (size_t l = 0; l < lines.size(); ++l) {
    const int line = static_cast<int>(l);
    layout.x.push_back(lines[l].x);
    // A clamped deck end has no moment to read (section_moment says so): the
    // envelope there stays empty (NaN in Envelopes).
    try {
      add(line, kEnvelopeMoment, model.section_moment(lines[l].x));
    } catch (const InputError&) {
    }
    add(line, kEnvelopeShear, model.section_shear(lines[l].x));
    for (size_t n = 0; n < lines[l].y.size(); ++n)
      add(line, kEnvelopeDeflection, model.deflection(lines[l].node_x[n], lines[l].y[n]));
  }
  return layout;
}

}  // namespace brvean
