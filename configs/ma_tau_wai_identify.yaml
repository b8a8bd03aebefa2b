# Axle-force identification on the Ma Tau Wai test span from the synthetic
# "Test 3" record (datasets/ma_tau_wai/, 7 series-circuit channels, 1 kHz, 2%
# noise; true wheel forces in test3_true_wheel_forces.csv, truth.yaml).
# The bridge model is configs/ma_tau_wai.yaml's (see its header) on a 56 x 20
# mesh, modal (30 modes + static correction), with the girder modulus and
# torsion ratio that brvean calibrate found for this record. Identify needs only the bridge
# and where the axles are: speed, entry time and axle spacing of vehicles[0];
# its masses and springs are not used.
# Run: brvean identify configs/ma_tau_wai_identify.yaml -o out/identify
title: Ma Tau Wai Flyover, test span, axle forces from Test 3 (synthetic)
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
    torsion_ratio: 0.1412       # calibrated (brvean calibrate configs/ma_tau_wai_calibrate.yaml)
    youngs_modulus: 4.245e10    # calibrated, as above (the uncalibrated 4.058e10 biases the weights by -4%)
    density: 2500
    bottom_fibre: 0.651
  added_mass: 0.0
  mesh: {longitudinal: 56, transverse: 20}   # mesh-converged for the fitted parameters (docs)
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION: 2% (not measured in the paper)
vehicles:
  - model: two_axle_3d
    speed: 8.0                # the record's stated speed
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
  free_vibration: 1.0
outputs:
  sections: [{name: mid, x: 14.0}]
  deflections: [{name: mid_c, x: 14.0, y: 4.663}]
  gauges:
    - {name: ch1, x: 3.215, girders: all}
    - {name: ch2, x: 6.765, girders: all}
    - {name: ch3, x: 10.315, girders: all}
    - {name: ch4, x: 13.866, girders: all}
    - {name: ch5, x: 17.416, girders: all}
    - {name: ch6, x: 21.210, girders: all}
    - {name: ch7, x: 24.516, girders: all}
identification:
  measured:
    file: ../datasets/ma_tau_wai/test3_synthetic.csv
    units: microstrain
    channels: [ch1, ch2, ch3, ch4, ch5, ch6, ch7]
  method: tikhonov
  regularization: {prior: auto}   # smooth, spectral and vehicle priors, the largest evidence wins (docs/identification.md)
  rate_hz: 200          # the record is block-averaged to this rate
