// A deck of the Ma Tau Wai bridge's sections and its composite beam, shared
// by the deck tests (multi-span, rotational bearings, structural outputs).
#pragma once

#include <cmath>
#include <vector>

#include "brvean/config.h"

namespace brvean {
namespace test_decks {

// The Ma Tau Wai deck's sections (the seed paper's five-girder deck,
// configs/ma_tau_wai.yaml), spans chosen by the test.
inline BridgeConfig Deck(std::vector<double> spans, Continuity continuity, int mesh_longitudinal) {
  BridgeConfig b;
  b.type = BridgeType::kSlabOnGirder;
  b.spans = spans;
  b.span = 0;
  for (double s : spans) b.span += s;
  b.continuity = continuity;
  b.width = 9.326;
  b.deck = {0.20, 3.4e10, 0.2, 2400};
  GirderConfig& g = b.girders;
  g.y = {0.933, 2.799, 4.663, 6.527, 8.393};
  const size_t n = g.y.size();
  g.eccentricity.assign(n, 0.85);
  g.area.assign(n, 0.55);
  g.inertia.assign(n, 0.10);
  g.inertia_lateral.assign(n, 0.02);
  g.torsion_ratio.assign(n, 0.10);
  g.youngs_modulus.assign(n, 3.4e10);
  g.density.assign(n, 2500);
  g.bottom_fibre.assign(n, 0.65);
  b.mesh_longitudinal = mesh_longitudinal;
  b.mesh_transverse = 10;
  return b;
}

// The composite section of Deck (one material): deck W t at z = 0, girders
// A at z = -e. Centroid d = sum A e / (W t + sum A) below the mid-plane;
// I = W t^3 / 12 + W t d^2 + sum (I_g + A (e - d)^2). `factor` scales the
// girders' E (a segment): transformed areas factor A, factor I_g.
struct Composite {
  double ei, mass;
};
inline Composite CompositeOf(const BridgeConfig& b, double factor = 1.0) {
  const double wt = b.width * b.deck.thickness;
  double a = 0, ae = 0, ig = 0, m = b.deck.density * wt;
  for (size_t k = 0; k < b.girders.count(); ++k) {
    a += factor * b.girders.area[k];
    ae += factor * b.girders.area[k] * b.girders.eccentricity[k];
    ig += factor * b.girders.inertia[k];
    m += b.girders.density[k] * b.girders.area[k];
  }
  const double d = ae / (wt + a);
  double i = b.width * std::pow(b.deck.thickness, 3) / 12 + wt * d * d + ig;
  for (size_t k = 0; k < b.girders.count(); ++k)
    i += factor * b.girders.area[k] * std::pow(b.girders.eccentricity[k] - d, 2);
  return {b.deck.youngs_modulus * i, m};
}

inline BridgeConfig BeamOf(const BridgeConfig& deck, int elements) {
  BridgeConfig b;
  b.type = BridgeType::kBeam;
  b.spans = deck.spans;
  b.span = deck.span;
  b.continuity = deck.continuity;
  const Composite c = CompositeOf(deck);
  b.flexural_rigidity = c.ei;
  b.mass_per_length = c.mass;
  b.mesh_longitudinal = elements;
  return b;
}

}  // namespace test_decks
}  // namespace brvean
