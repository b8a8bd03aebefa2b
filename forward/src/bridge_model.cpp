// Mesh-line generation and the factory that maps a BridgeConfig onto a model.
#include "brvean/bridge_model.h"

#include <algorithm>
#include <cmath>

#include "brvean/beam_model.h"
#include "brvean/errors.h"
#include "brvean/slab_girder_model.h"

namespace brvean {

std::vector<double> MeshLines(double lo, double hi, int target_count,
                              std::vector<double> required) {
  BRVEAN_CHECK(hi > lo && target_count >= 1, "bad mesh range");
  const double tol = 1e-9 * (hi - lo);
  required.push_back(lo);
  required.push_back(hi);
  std::sort(required.begin(), required.end());
  std::vector<double> fixed;
  for (double v : required) {
    if (v < lo - tol || v > hi + tol) continue;
    v = std::clamp(v, lo, hi);
    if (fixed.empty() || v - fixed.back() > tol) fixed.push_back(v);
  }
  fixed.back() = hi;
  const double h = (hi - lo) / target_count;
  std::vector<double> lines{fixed.front()};
  for (size_t k = 1; k < fixed.size(); ++k) {
    const double a = fixed[k - 1], b = fixed[k];
    const int n = std::max(1, static_cast<int>(std::lround((b - a) / h)));
    for (int s = 1; s < n; ++s) lines.push_back(a + (b - a) * s / n);
    lines.push_back(b);
  }
  return lines;
}

std::vector<double> RequiredMeshLinesX(const OutputsConfig& outputs) {
  std::vector<double> x;
  for (const auto& s : outputs.sections) x.push_back(s.x);
  for (const auto& g : outputs.gauges) x.push_back(g.x);
  for (const auto& d : outputs.deflections) x.push_back(d.x);
  for (const auto& a : outputs.accelerations) x.push_back(a.x);
  for (const auto& s : outputs.shears) x.push_back(s.x);
  for (const auto& r : outputs.rotations) x.push_back(r.x);
  return x;
}

namespace {
// mesh.longitudinal counts the elements between the end supports; the
// overhangs get elements of the same length.
int LongitudinalCount(const BridgeConfig& c) {
  const BridgeExtent e = c.extent();
  if (!e.has_overhangs()) return c.mesh_longitudinal;
  return std::max(1, static_cast<int>(std::lround(c.mesh_longitudinal * (e.end() - e.start()) / e.length())));
}
}  // namespace

std::unique_ptr<BridgeModel> BuildBridgeModel(const BridgeConfig& c,
                                              const std::vector<double>& outputs_x) {
  // Support lines are mesh lines too.
  const BridgeExtent extent = c.extent();
  std::vector<double> required_x = outputs_x;
  required_x.insert(required_x.end(), extent.supports().begin(), extent.supports().end());
  for (const auto& seg : c.segments) {
    required_x.push_back(seg.from);
    required_x.push_back(seg.to);
  }
  for (const auto& d : c.diaphragms) required_x.push_back(d.x);
  if (c.type == BridgeType::kBeam) {
    BeamSpec spec;
    spec.span = c.span;
    spec.flexural_rigidity = c.flexural_rigidity;
    spec.mass_per_length = c.mass_per_length;
    spec.bottom_fibre = c.bottom_fibre;
    spec.x_lines = MeshLines(extent.start(), extent.end(), LongitudinalCount(c), required_x);
    spec.supports = extent.supports();
    spec.overhang_left = c.overhang_left;
    spec.overhang_right = c.overhang_right;
    spec.continuous = c.continuity == Continuity::kContinuous;
    spec.segments = c.segments;
    if (!c.bearing_stiffness.empty())
      for (int k = 0; k <= extent.span_count(); ++k) spec.bearing_stiffness.push_back(c.bearing_at(k));
    if (c.has_rotational_restraint())
      for (int k = 0; k <= extent.span_count(); ++k) spec.rotational_stiffness.push_back(c.rotational_at(k));
    return std::make_unique<BeamModel>(spec);
  }
  SlabGirderSpec spec;
  spec.span = c.span;
  spec.width = c.width;
  spec.deck.thickness = c.deck.thickness;
  spec.deck.youngs_modulus = c.deck.youngs_modulus;
  spec.deck.poisson_ratio = c.deck.poisson_ratio;
  spec.deck.density = c.deck.density;
  spec.deck.added_mass = c.added_mass;
  const GirderConfig& g = c.girders;
  for (size_t k = 0; k < g.count(); ++k) {
    GirderSection s;
    s.eccentricity = g.eccentricity[k];
    s.area = g.area[k];
    s.inertia = g.inertia[k];
    s.inertia_lateral = g.inertia_lateral[k];
    s.youngs_modulus = g.youngs_modulus[k];
    s.shear_modulus = g.shear_modulus.empty()
                          ? s.youngs_modulus / (2 * (1 + c.deck.poisson_ratio))
                          : g.shear_modulus[k];
    s.torsional_rigidity = g.torsion_constant.empty()
                               ? g.torsion_ratio[k] * s.youngs_modulus * s.inertia
                               : s.shear_modulus * g.torsion_constant[k];
    s.density = g.density[k];
    s.bottom_fibre = g.bottom_fibre[k];
    spec.girders.push_back(s);
    spec.girder_y.push_back(g.y[k]);
  }
  spec.x_lines = MeshLines(extent.start(), extent.end(), LongitudinalCount(c), required_x);
  spec.y_lines = MeshLines(0, c.width, c.mesh_transverse, g.y);
  spec.supports = extent.supports();
  spec.overhang_left = c.overhang_left;
  spec.overhang_right = c.overhang_right;
  spec.hard_supports = !c.support_twist_free;
  spec.continuous = c.continuity == Continuity::kContinuous;
  spec.skew = c.skew * 3.14159265358979323846 / 180.0;
  spec.segments = c.segments;
  if (c.has_bearings())
    for (int k = 0; k <= extent.span_count(); ++k) {
      spec.bearing_stiffness.emplace_back();
      for (size_t girder = 0; girder < g.count(); ++girder)
        spec.bearing_stiffness.back().push_back(c.bearing_at(k, static_cast<int>(girder)));
    }
  if (c.has_rotational_restraint())
    for (int k = 0; k <= extent.span_count(); ++k) {
      spec.rotational_stiffness.emplace_back();
      for (size_t girder = 0; girder < g.count(); ++girder)
        spec.rotational_stiffness.back().push_back(c.rotational_at(k, static_cast<int>(girder)));
    }
  for (const auto& d : c.diaphragms) {
    SlabGirderSpec::Diaphragm s;
    s.x = d.x;
    s.section.eccentricity = d.eccentricity;
    s.section.area = d.area;
    s.section.inertia = d.inertia;
    s.section.inertia_lateral = d.inertia_lateral;
    s.section.youngs_modulus = d.youngs_modulus;
    s.section.shear_modulus = d.shear_modulus > 0 ? d.shear_modulus : d.youngs_modulus / (2 * (1 + c.deck.poisson_ratio));
    s.section.torsional_rigidity = d.torsion_constant > 0 ? s.section.shear_modulus * d.torsion_constant
                                                          : d.torsion_ratio * d.youngs_modulus * d.inertia;
    s.section.density = d.density;
    spec.diaphragms.push_back(s);
  }
  return std::make_unique<SlabGirderModel>(spec);
}

}  // namespace brvean
