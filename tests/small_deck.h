// The small slab-on-girder deck the command-line tests run: 12 m span, three
// girders, a two-axle 3-D vehicle, one output of each kind. Small enough that
// every command finishes in well under a second.
#pragma once

#include <string>

namespace brvean_test {

inline const std::string kSmallDeck = R"(title: small deck
bridge:
  type: slab_on_girder
  span: 12.0
  width: 6.0
  deck: {thickness: 0.2, youngs_modulus: 3.0e10, poisson_ratio: 0.2, density: 2400}
  girders:
    y: [1.0, 3.0, 5.0]
    eccentricity: 0.6
    area: 0.3
    inertia: 0.03
    inertia_lateral: 0.005
    torsion_ratio: 0.1
    youngs_modulus: 3.0e10
    density: 2500
    bottom_fibre: 0.5
  mesh: {longitudinal: 12, transverse: 6}
vehicles:
  - model: two_axle_3d
    speed: 10.0
    centreline_y: 3.0
    axle_spacing: 4.0
    track_width: 2.0
    axle_mass: [5000, 8000]
    unsprung_mass: [400, 600]
    tire_stiffness: 2.0e6
    suspension_stiffness: [4.0e5, 6.0e5]
    interleaf_friction: 0.1
outputs:
  sections: [{name: mid, x: 6.0}]
  deflections: [{name: mid, x: 6.0, y: 3.0}]
  gauges: [{name: g1, x: 5.0, girders: all}]
)";

}  // namespace brvean_test
