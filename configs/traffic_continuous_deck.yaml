# Real traffic on the three-span continuous deck of
# configs/continuous_deck_3span.yaml: a loaded five-axle tractor-semitrailer
# (configs/vehicles/tractor_3s2.yaml) eastbound at 20 m/s meets a three-axle
# rigid truck (configs/vehicles/rigid_3axle.yaml) westbound at 15 m/s, in the
# other lane, on an ISO 8608 class B road felt through a 0.24 m tyre patch.
# Every number is an ASSUMPTION (see the bridge's and the vehicles' files):
#  - lanes: centrelines 2.5 m and 6.8 m from the deck's edge (two 3.5 m lanes
#    inside 1 m shoulders on the 9.3 m deck);
#  - the westbound truck enters 0.8 s later, so that the two meet near the
#    middle of the main span;
#  - tyre patch 0.24 m: a loaded truck tyre's contact length (of order 0.2-0.3 m).
# Run: brvean simulate configs/traffic_continuous_deck.yaml
title: a tractor-semitrailer meets a rigid truck on a continuous deck (assumed)
bridge:
  type: slab_on_girder
  spans: [18.0, 24.0, 18.0]
  continuity: continuous
  width: 9.326
  deck: {thickness: 0.20, youngs_modulus: 3.4e10, poisson_ratio: 0.2, density: 2400}
  girders:
    y: [0.933, 2.799, 4.663, 6.527, 8.393]
    eccentricity: 0.849
    area: 0.485
    inertia: 0.1156
    inertia_lateral: 0.0114
    torsion_ratio: 0.10
    youngs_modulus: 3.4e10
    density: 2500
    bottom_fibre: 0.651
  bearings: {stiffness: 2.0e9}
  diaphragms:
    - {x: 0.0, area: 0.36, inertia: 0.0432, eccentricity: 0.70, youngs_modulus: 3.4e10, density: 2500}
    - {x: 18.0, area: 0.36, inertia: 0.0432, eccentricity: 0.70, youngs_modulus: 3.4e10, density: 2500}
    - {x: 42.0, area: 0.36, inertia: 0.0432, eccentricity: 0.70, youngs_modulus: 3.4e10, density: 2500}
    - {x: 60.0, area: 0.36, inertia: 0.0432, eccentricity: 0.70, youngs_modulus: 3.4e10, density: 2500}
  mesh: {longitudinal: 40, transverse: 10}
  damping: {ratio: 0.02, modes: [1, 2]}
vehicles:
  - {include: vehicles/tractor_3s2.yaml, speed: 20.0, centreline_y: 2.5}
  - {include: vehicles/rigid_3axle.yaml, speed: 15.0, entry_time: 0.8, direction: backward, centreline_y: 6.8}
road:
  approach: 20.0
  roughness: {model: iso8608, class: B, terms: 1000, seed: 3, tyre_patch: 0.24}
analysis:
  time_step: 0.002
  method: modal
  modes: 40
  free_vibration: 0.5
outputs:
  sections: [{name: main_mid, x: 30.0}, {name: pier1, x: 18.0}]
  deflections: [{name: main_mid_c, x: 30.0, y: 4.663}]
  accelerations: [{name: a_main_mid, x: 30.0, y: 4.663}]
  gauges:
    - {name: g_main_mid, x: 30.0, girders: all}
  reactions: [{name: r_end, support: 0}, {name: r_pier1, support: 1}]
