# Field records, step 2: the axle forces of a 3S2 tractor-semitrailer
# (datasets/field/tractor_3s2.csv) with the bridge calibrated on the known
# truck (beam20_calibrate.yaml: EI and the end restraint, written in below).
# The truck's axle spacings and speed are taken as known (axle detectors);
# its weights and dynamic loads are what identify finds. Against the truth
# (datasets/field/tractor_3s2_wheel_forces.csv): static axle weights within
# 2.5%, gross within 0.6%; model_adequacy ratio about 1.0. The same record
# identified with the pinned design model (--set
# bridge.bearings.rotational_stiffness=0 --set bridge.flexural_rigidity=14.45e9)
# is 30% light in gross and warns that the model does not explain the record.
#   brvean identify configs/field/beam20_identify.yaml -o out/field/identify
title: 20 m beam (calibrated), a 3S2 tractor-semitrailer identified
bridge:
  type: beam
  span: 20.0
  flexural_rigidity: 1.44657e10     # calibrated (beam20_calibrate.yaml)
  mass_per_length: 8613.5
  bottom_fibre: 0.6
  bearings: {rotational_stiffness: 7.21103e8}   # calibrated, as above
  mesh: {longitudinal: 40}
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION: 2%
vehicles:
  - include: ../vehicles/tractor_3s2.yaml   # its axle offsets are what identify uses
    speed: 18.0
road:
  approach: 15.0
  roughness: {model: iso8608, class: B, seed: 5, tyre_patch: 0.24}
analysis: {time_step: 0.001, method: modal, modes: 30, free_vibration: 0.3}
outputs:
  gauges:
    - {name: g1, x: 5.0}
    - {name: g2, x: 10.0}
    - {name: g3, x: 15.0}
identification:
  measured: {file: ../../datasets/field/tractor_3s2.csv, units: strain, channels: [g1, g2, g3]}
  method: tikhonov
  regularization: {prior: auto}
  rate_hz: 200
