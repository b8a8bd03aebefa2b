# Field records, the structure "as built": a 20 m beam whose ends are
# partially fixed by their bearings (rotational springs k = EI / L at both
# ends: the first frequency 17% above the pinned span's), meshed twice as
# finely as the models that fit it and solved by full FE at half their time
# step. It makes the records of datasets/field/ (tools/scripts/make_field_records.sh);
# the models of beam20_calibrate*.yaml are coarser, modal, and start pinned.
# Every number is an ASSUMPTION chosen for a medium-span highway beam: the
# seed paper's Table 1 20 m section, 2% damping, three bottom-flange gauges
# at L/4, L/2, 3L/4 (0.6 m below the neutral axis), a class-B road.
title: 20 m beam, partially fixed ends (as built), a 3S2 tractor-semitrailer crossing
bridge:
  type: beam
  span: 20.0
  flexural_rigidity: 14.45e9
  mass_per_length: 8613.5
  bottom_fibre: 0.6
  bearings: {rotational_stiffness: 7.225e8}   # EI / L: kappa = k L / EI = 1 at both ends
  mesh: {longitudinal: 80}
  damping: {ratio: 0.02, modes: [1, 2]}
vehicles:
  - include: ../vehicles/tractor_3s2.yaml   # a truck of the traffic, to identify
    speed: 18.0
road:
  approach: 15.0
  roughness: {model: iso8608, class: B, seed: 5, tyre_patch: 0.24}
analysis:
  time_step: 0.0005
  method: full
  free_vibration: 0.3
outputs:
  gauges:
    - {name: g1, x: 5.0}
    - {name: g2, x: 10.0}
    - {name: g3, x: 15.0}
