# Golden case (tests/golden_test.cpp): a moving_force vehicle with a track
# width on a slab-on-girder deck (two wheel lines), an ISO 8608 class C road,
# modal without the static correction, an 8 mm approach taper. Made up.
title: golden, moving force with a track on a deck
bridge:
  type: slab_on_girder
  span: 14.0
  width: 7.0
  deck: {thickness: 0.18, youngs_modulus: 3.0e10, density: 2400}
  girders:
    y: [1.0, 3.5, 6.0]
    eccentricity: 0.55
    area: 0.28
    inertia: 0.03
    inertia_lateral: 0.005
    torsion_constant: 0.004
    youngs_modulus: 3.0e10
    density: 2500
    bottom_fibre: 0.45
  added_mass: 150
  mesh: {longitudinal: 14, transverse: 7}
vehicles:
  - model: moving_force
    speed: 20.0
    centreline_y: 3.0
    track_width: 2.0
    axle_offsets: [0.0, 4.5]
    axle_load: [50000, 100000]
road:
  approach: 10.0
  roughness: {model: iso8608, class: C, seed: 4, terms: 400}
analysis:
  time_step: 0.002
  method: modal
  modes: 20
  static_correction: false
  free_vibration: 0.2
outputs:
  sections: [{name: mid, x: 7.0}]
  deflections: [{name: e, x: 7.0, y: 1.0}]
  gauges: [{name: g, x: 7.0, girders: [1, 3]}]
