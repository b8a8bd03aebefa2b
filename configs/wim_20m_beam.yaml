# Bridge weigh-in-motion on the 20 m beam of the seed's Table 1 (EI, mass;
# 2% damping an ASSUMPTION) with five channels: the two support reactions
# (load cells under the bearings) as the axle detectors (their influence
# lines step under each axle: one sharp event per axle in the derivative,
# docs/wim.md) and three bending sections at the quarter points and midspan.
# The shipped record (datasets/wim/beam20_2min/, 2 minutes of traffic, 2%
# noise, drift) was made by tools/scripts/make_wim_dataset.sh with brvean's
# own forward model on a 4x finer mesh (80 elements, full FE, 1/2048 s) and
# the vehicle library; this config weighs on 20 elements with the model's
# influence lines.
# Run: brvean wim configs/wim_20m_beam.yaml -o out/wim
title: B-WIM on the 20 m Table 1 beam
bridge:
  type: beam
  span: 20.0
  flexural_rigidity: 14.45e9
  mass_per_length: 8613.5
  mesh: {longitudinal: 20}
  damping: {ratio: 0.02, modes: [1, 2]}
road:
  approach: 15.0
  roughness: {model: iso8608, class: A, seed: 11, tyre_patch: 0.24}
analysis:
  time_step: 0.00048828125      # 1/2048 s (the record generator's step; 4 per sample at 512 Hz)
  method: full
  free_vibration: 1.0
outputs:
  sections:
    - {name: q1, x: 5.0}
    - {name: mid, x: 10.0}
    - {name: q3, x: 15.0}
  reactions:
    - {name: r0, support: 0}
    - {name: r1, support: 1}
wim:
  measured:
    file: ../datasets/wim/beam20_2min/record.csv
    units: si
    channels: [r0, q1, mid, q3, r1]
  detectors: {entry: r0, exit: r1}
  directions: both              # two lanes, opposite directions (a beam: the same influence lines)
  reference: ../datasets/wim/beam20_2min/reference.csv
