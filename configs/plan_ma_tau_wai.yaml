# Planning the Ma Tau Wai instrumentation (brvean plan): which 5 of a
# 20-point grid of bottom-flange strain gauges (the five girders at the fifth
# points of the 28 m span) identify the control vehicle's axle loads best,
# what the seed paper's 7 series-circuit gauges would give, and the smallest
# axle two near-support gauges would detect for weigh-in-motion.
#
# The bridge, vehicle and road are those of configs/ma_tau_wai.yaml (where
# every number's source is given); the analysis is modal (the plan's model
# simulates the vehicle on `roads` roads).
# ASSUMPTIONS (state your own): gauge noise 0.5 microstrain RMS per sample at
# 1 kHz (a foil gauge on a 24-bit bridge amplifier, typically 0.2 - 1
# microstrain); load cells under the bearings 200 N RMS (0.1% of a 200 kN
# cell's range).
bridge:
  type: slab_on_girder
  span: 28.0
  width: 9.326
  deck: {thickness: 0.20, youngs_modulus: 4.058e10, poisson_ratio: 0.2, density: 2400}
  girders:
    y: [0.933, 2.799, 4.663, 6.527, 8.393]
    eccentricity: 0.849
    area: 0.485
    inertia: 0.1156
    inertia_lateral: 0.0114
    torsion_ratio: 0.10
    youngs_modulus: 4.058e10
    density: 2500
    bottom_fibre: 0.651
  added_mass: 0.0
  mesh: {longitudinal: 28, transverse: 10}
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION: 2% (not measured in the paper)
vehicles:
  - model: two_axle_3d
    speed: 10.0
    entry_time: 0.0
    centreline_y: 2.648
    axle_spacing: 4.6
    track_width: 2.0
    axle_mass: [6520, 8860]
    unsprung_mass: [500, 500]
    tire_stiffness: [3.25e6, 3.25e6]
    suspension_stiffness: [4.709e5, 7.946e5]
    interleaf_friction: 0.1
    # ASSUMPTION: brvean's documented default estimate written out (uniform box
    # 1.2 S long, 1.1 S_w square section); the paper used MacInnis et al. (1997).
    radius_of_gyration: {pitch: 1.594, roll: 0.898}
road:
  approach: 20.0
  roughness: {model: psd, coefficient: 0.64e-6, exponent: 2.0, band: [0.01, 4.0], terms: 1000, seed: 1}
analysis:
  time_step: 0.001
  method: modal
  modes: 30
  free_vibration: 0.3
outputs:
  gauges:
    - {name: g1x1, x: 5.6, girders: [1]}
    - {name: g1x2, x: 11.2, girders: [1]}
    - {name: g1x3, x: 16.8, girders: [1]}
    - {name: g1x4, x: 22.4, girders: [1]}
    - {name: g2x1, x: 5.6, girders: [2]}
    - {name: g2x2, x: 11.2, girders: [2]}
    - {name: g2x3, x: 16.8, girders: [2]}
    - {name: g2x4, x: 22.4, girders: [2]}
    - {name: g3x1, x: 5.6, girders: [3]}
    - {name: g3x2, x: 11.2, girders: [3]}
    - {name: g3x3, x: 16.8, girders: [3]}
    - {name: g3x4, x: 22.4, girders: [3]}
    - {name: g4x1, x: 5.6, girders: [4]}
    - {name: g4x2, x: 11.2, girders: [4]}
    - {name: g4x3, x: 16.8, girders: [4]}
    - {name: g4x4, x: 22.4, girders: [4]}
    - {name: g5x1, x: 5.6, girders: [5]}
    - {name: g5x2, x: 11.2, girders: [5]}
    - {name: g5x3, x: 16.8, girders: [5]}
    - {name: g5x4, x: 22.4, girders: [5]}
    - {name: ch1, x: 3.215, girders: all}
    - {name: ch2, x: 6.765, girders: all}
    - {name: ch3, x: 10.315, girders: all}
    - {name: ch4, x: 13.866, girders: all}
    - {name: ch5, x: 17.416, girders: all}
    - {name: ch6, x: 21.210, girders: all}
    - {name: ch7, x: 24.516, girders: all}
    - {name: entry, x: 1.0, girders: all}
    - {name: exit, x: 27.0, girders: all}
  reactions: [{name: r0, support: 0}, {name: r1, support: 1}]
plan:
  channels: [ch1, ch2, ch3, ch4, ch5, ch6, ch7]   # the seed paper's layout
  noise: {strain: 0.5e-6, reaction: 200}
  record_rate: 1000
  rate: 200
  roads: 8
  search:
    candidates: [g1x1, g1x2, g1x3, g1x4, g2x1, g2x2, g2x3, g2x4, g3x1, g3x2, g3x3, g3x4, g4x1, g4x2, g4x3, g4x4, g5x1, g5x2, g5x3, g5x4]
    budget: 5
  wim: {detectors: [entry, exit, r0, r1]}   # near-support gauges, and load cells under the bearings
