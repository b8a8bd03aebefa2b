# A three-span continuous girder (20 + 25 + 20 m) as an Euler-Bernoulli beam,
# crossed by the seed paper's control truck: hogging moments over the piers,
# pier reactions (dynamic, as load cells under the bearings read them) and a
# midspan accelerometer. ILLUSTRATIVE, not a measured bridge: the section is
# the seed paper's Table 1 20 m beam (EI, mass per length) carried over three
# spans; the elastomeric bearings' 2.0e9 N/m is an ASSUMPTION (a typical
# laminated bearing under a girder line), the 2% damping too.
# Run: brvean modes configs/continuous_beam_3span.yaml ; brvean simulate configs/continuous_beam_3span.yaml
title: Three-span continuous beam, 20 + 25 + 20 m (illustrative)
bridge:
  type: beam
  spans: [20.0, 25.0, 20.0]
  continuity: continuous
  bearings: {stiffness: 2.0e9}   # ASSUMPTION, N/m per bearing
  flexural_rigidity: 14.45e9     # seed paper Table 1 (20 m bridge)
  mass_per_length: 8613.5        # seed paper Table 1
  bottom_fibre: 0.8              # ASSUMPTION: neutral axis to bottom fibre
  mesh: {longitudinal: 65}
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION
vehicles:
  # The seed paper's control truck (6.2), as in configs/ma_tau_wai.yaml.
  - model: two_axle_3d
    speed: 15.0
    axle_spacing: 4.6
    track_width: 2.0
    axle_mass: [6520, 8860]
    unsprung_mass: [500, 500]
    tire_stiffness: [3.25e6, 3.25e6]
    suspension_stiffness: [4.67e5, 7.95e5]
    interleaf_friction: 0.1
road:
  approach: 10.0
  roughness: {model: iso8608, class: B, seed: 3}
analysis:
  time_step: 0.001
  method: modal
  modes: 20
  free_vibration: 0.5
outputs:
  sections: [{name: span1, x: 8.0}, {name: pier1, x: 20.0}, {name: span2, x: 32.5}, {name: pier2, x: 45.0}]
  deflections: [{name: span2, x: 32.5}]
  gauges: [{name: pier1_bottom, x: 20.0}]
  accelerations: [{name: span2, x: 32.5}]
  reactions: [{name: abutment0, support: 0}, {name: pier1, support: 1}, {name: pier2, support: 2}, {name: abutment3, support: 3}]
