// The bridge preparation key. See interaction_solver.h.
#include <cstdio>
#include <string>

#include "brvean/interaction_solver.h"

namespace brvean {
namespace {

class KeyWriter {
 public:
  KeyWriter& operator<<(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%a,", v);  // exact
    s_ += buf;
    return *this;
  }
  KeyWriter& operator<<(int v) { return *this << static_cast<double>(v); }
  KeyWriter& operator<<(const std::string& t) {
    s_ += std::to_string(t.size()) + ":" + t + ",";
    return *this;
  }
  KeyWriter& operator<<(const std::vector<double>& v) {
    s_ += "[";
    for (double x : v) *this << x;
    s_ += "]";
    return *this;
  }
  std::string str() const { return s_; }

 private:
  std::string s_;
};

}  // namespace

std::string PreparationKey(const Config& config) {
  KeyWriter k;
  const BridgeConfig& b = config.bridge;
  k << static_cast<int>(b.type) << b.span << b.width << b.deck.thickness << b.deck.youngs_modulus
    << b.deck.poisson_ratio << b.deck.density;
  const GirderConfig& g = b.girders;
  k << g.y << g.eccentricity << g.area << g.inertia << g.inertia_lateral << g.torsion_ratio << g.torsion_constant
    << g.youngs_modulus << g.shear_modulus << g.density << g.bottom_fibre;
  k << b.added_mass << b.mesh_longitudinal << b.mesh_transverse << b.flexural_rigidity << b.mass_per_length
    << b.bottom_fibre << b.damping.ratio << b.damping.modes[0] << b.damping.modes[1];
  k << b.spans << static_cast<int>(b.continuity) << b.bearing_stiffness;
  for (const auto& seg : b.segments) k << std::string("segment") << seg.from << seg.to << seg.stiffness_factor << seg.mass_factor;
  for (const auto& line : b.bearing_stiffness_per_girder) k << std::string("bearings") << line;
  if (b.has_rotational_restraint()) {
    k << std::string("rotational") << b.rotational_stiffness;
    for (const auto& line : b.rotational_stiffness_per_girder) k << std::string("rotational") << line;
  }
  k << b.skew;
  if (b.support_twist_free) k << std::string("support_twist_free");
  if (b.overhang_left > 0 || b.overhang_right > 0) k << std::string("overhangs") << b.overhang_left << b.overhang_right;
  for (const auto& d : b.diaphragms)
    k << std::string("diaphragm") << d.x << d.eccentricity << d.area << d.inertia << d.inertia_lateral << d.torsion_ratio
      << d.torsion_constant << d.youngs_modulus << d.shear_modulus << d.density;
  for (const auto& s : config.outputs.sections) k << std::string("section") << s.name << s.x;
  for (const auto& d : config.outputs.deflections) k << std::string("deflection") << d.name << d.x << d.y;
  for (const auto& gauge : config.outputs.gauges) {
    k << std::string("gauge") << gauge.name << gauge.x;
    for (int i : gauge.girders) k << i;
  }
  for (const auto& a : config.outputs.accelerations) k << std::string("acceleration") << a.name << a.x << a.y;
  for (const auto& r : config.outputs.reactions) k << std::string("reaction") << r.name << r.support;
  for (const auto& s : config.outputs.shears) k << std::string("shear") << s.name << s.x;
  for (const auto& r : config.outputs.rotations) k << std::string("rotation") << r.name << r.x << r.y;
  if (config.outputs.envelopes) k << std::string("envelopes");
  k << static_cast<int>(config.analysis.method) << config.analysis.modes;
  return k.str();
}

}  // namespace brvean
