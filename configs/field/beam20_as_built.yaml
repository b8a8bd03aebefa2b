# Field-record scenario, the structure "as built": a 20 m beam whose ends are
# partially fixed by their bearings (rotational springs of k = EI / L at both
# ends: the first frequency 17% above the pinned span's, from the
# characteristic equation). It makes the records; the design model
# (beam20_design.yaml) is pinned and cannot represent the restraint.
# Every number is an ASSUMPTION chosen for a medium-span highway beam: the
# seed paper's Table 1 20 m section, 2% damping, three bottom-flange gauges
# at L/4, L/2, 3L/4 (0.6 m below the neutral axis), a class-B road.
#   make_record configs/field/beam20_as_built.yaml --channel g1 --channel g2 --channel g3 \
#     --rate 200 --noise 0.02 --units strain -o out/field/known_truck.csv
title: 20 m beam, partially fixed ends (the structure as built)
bridge:
  type: beam
  span: 20.0
  flexural_rigidity: 14.45e9
  mass_per_length: 8613.5
  bottom_fibre: 0.6
  bearings: {rotational_stiffness: 7.225e8}   # EI / L: kappa = k L / EI = 1 at both ends
  mesh: {longitudinal: 40}
  damping: {ratio: 0.02, modes: [1, 2]}
vehicles:
  - include: ../vehicles/rigid_3axle.yaml
    speed: 15.0
    entry_time: 0.0
road:
  approach: 15.0
  roughness: {model: iso8608, class: B, seed: 3}
analysis:
  time_step: 0.001
  free_vibration: 0.5
outputs:
  gauges:
    - {name: g1, x: 5.0}
    - {name: g2, x: 10.0}
    - {name: g3, x: 15.0}
