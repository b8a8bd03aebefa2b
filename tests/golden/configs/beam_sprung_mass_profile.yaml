# Golden case (tests/golden_test.cpp): a damped sprung mass over a 25 m beam
# (60 elements, 1 ms, full FE) on a measured-style profile with two kinks
# (kinked_profile.csv: flat, a ramp to 10 mm, level) - the case of
# item 1, kept here as it runs today so that a fix shows as a deliberate change.
title: golden, sprung mass on a kinked profile
bridge:
  type: beam
  span: 25.0
  flexural_rigidity: 2.87e9
  mass_per_length: 2303
  mesh: {longitudinal: 60}
  damping: {ratio: 0.0, modes: [1, 2]}
vehicles:
  - model: sprung_mass
    speed: 25.0
    mass: 5750
    stiffness: 1.595e6
    damping: 4.0e5
road:
  approach: 0.0
  roughness: {model: profile, file: kinked_profile.csv}
analysis:
  time_step: 0.001
  method: full
  free_vibration: 0.2
outputs:
  deflections: [{name: mid, x: 12.5}]
  sections: [{name: mid, x: 12.5}]
