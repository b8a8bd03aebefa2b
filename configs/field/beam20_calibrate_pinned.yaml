# Field records, step 1 done wrong: the design model (pinned ends) fitted to
# the known truck's crossing (datasets/field/known_truck.csv) by its EI alone.
# The fit "converges" with EI 36% high and a misfit of 7-11% of the signal;
# calibrate says the model cannot explain the record (model_adequacy ratio
# about 7: the residual is smooth model error, not noise).
#   brvean calibrate configs/field/beam20_calibrate_pinned.yaml -o out/field/pinned
title: 20 m beam, design model (pinned) fitted to the known truck
bridge:
  type: beam
  span: 20.0
  flexural_rigidity: 14.45e9      # design value
  mass_per_length: 8613.5
  bottom_fibre: 0.6
  mesh: {longitudinal: 40}
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION: 2%
vehicles:
  - include: ../vehicles/rigid_3axle.yaml   # known: weighed, its suspension from the maker
    speed: 15.0
road:
  approach: 15.0
  roughness: {model: iso8608, class: B, seed: 3, tyre_patch: 0.24}   # ASSUMPTION: the road's class
analysis: {time_step: 0.001, method: modal, modes: 30, free_vibration: 0.3}
outputs:
  gauges:
    - {name: g1, x: 5.0}
    - {name: g2, x: 10.0}
    - {name: g3, x: 15.0}
calibration:
  measured: {file: ../../datasets/field/known_truck.csv, units: strain, channels: [g1, g2, g3]}
  time_shift: {initial: 0.0, bounds: [-0.02, 0.02]}
  parameters:
    - {path: bridge.flexural_rigidity, initial: 14.45e9, bounds: [5.0e9, 4.0e10]}
