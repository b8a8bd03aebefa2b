# Golden case (tests/golden_test.cpp): two moving_force vehicles on a 25 m
# beam, a three-axle one and a two-axle one entering 0.4 s later, modal with
# the static correction. Made up to cover the moving_force model and several
# vehicles; not a real bridge.
title: golden, moving forces on a beam
bridge:
  type: beam
  span: 25.0
  flexural_rigidity: 3.0e10
  mass_per_length: 9000
  bottom_fibre: 0.6
  mesh: {longitudinal: 30}
  damping: {ratio: 0.02, modes: [1, 2]}
vehicles:
  - model: moving_force
    speed: 18.0
    axle_offsets: [0.0, 4.0, 5.3]
    axle_load: [60000, 90000, 90000]
  - model: moving_force
    speed: 12.0
    entry_time: 0.4
    axle_offsets: [0.0, 3.5]
    axle_load: [30000, 50000]
road:
  approach: 5.0
analysis:
  time_step: 0.002
  method: modal
  modes: 12
  free_vibration: 0.3
outputs:
  sections: [{name: mid, x: 12.5}, {name: q1, x: 6.25}]
  deflections: [{name: mid, x: 12.5}]
  gauges: [{name: g, x: 10.0}]
