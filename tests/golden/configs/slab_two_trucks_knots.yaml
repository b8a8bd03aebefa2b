# Golden case (tests/golden_test.cpp): two BRVEAN two-axle trucks in two
# lanes of a small slab-on-girder deck, the second entering 0.3 s later, on a
# road given as cubic knots (the calibration's profile form), full FE. Made up.
title: golden, two trucks on a knot road
bridge:
  type: slab_on_girder
  span: 16.0
  width: 8.0
  deck: {thickness: 0.2, youngs_modulus: 3.2e10, poisson_ratio: 0.2, density: 2400}
  girders:
    y: [1.0, 3.0, 5.0, 7.0]
    eccentricity: 0.6
    area: 0.3
    inertia: 0.035
    inertia_lateral: 0.006
    torsion_ratio: 0.12
    youngs_modulus: 3.2e10
    density: 2500
    bottom_fibre: 0.5
  mesh: {longitudinal: 16, transverse: 8}
  damping: {ratio: 0.02, modes: [1, 2]}
vehicles:
  - model: two_axle_3d
    speed: 14.0
    centreline_y: 2.5
    axle_spacing: 4.2
    track_width: 1.8
    axle_mass: [5500, 9500]
    unsprung_mass: [450, 700]
    tire_stiffness: [2.2e6, 3.0e6]
    suspension_stiffness: [4.0e5, 7.0e5]
    interleaf_friction: 0.12
    radius_of_gyration: {pitch: 1.5, roll: 0.8}
  - model: two_axle_3d
    speed: 10.0
    entry_time: 0.3
    centreline_y: 5.8
    axle_spacing: 3.6
    track_width: 1.8
    axle_mass: [4000, 6000]
    unsprung_mass: 400
    tire_stiffness: 1.8e6
    suspension_stiffness: [3.0e5, 5.0e5]
    interleaf_friction: 0.0
road:
  approach: 6.0
  roughness:
    model: knots
    x: [-6, -3, 0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 24]
    elevation: [0, 0.001, -0.002, 0.0015, 0.003, -0.001, 0.0, 0.002, -0.0025, 0.001, 0.0005, -0.001, 0.0, 0.0]
analysis:
  time_step: 0.001
  method: full
  free_vibration: 0.3
outputs:
  sections: [{name: mid, x: 8.0}]
  deflections: [{name: mid, x: 8.0, y: 4.0}]
  gauges: [{name: g1, x: 8.0, girders: [1]}, {name: all, x: 6.0, girders: all}]
