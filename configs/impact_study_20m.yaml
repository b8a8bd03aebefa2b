# Impact-factor study in the manner of the seed's companion paper (Part II:
# speed and roughness): the Table 1 20 m bridge as a slab-on-girder deck (see
# configs/table1_20m_slab.yaml for every number and assumption) crossed by
# Table 1's vehicle on a class-B road (A_r = 0.64e-6, the seed's), 30 m run-up.
# Run the study (6 speeds x 10 roughness samples, both cores):
#   brvean sweep configs/impact_study_20m.yaml --vary vehicles[0].speed=5:30:6 \
#       --vary road.roughness.seed=1:10:10 -o out/impact
# and compare sweep.yaml's DAF statistics with the codes (docs/impact_study.md).
title: Impact study, Table 1 20 m slab-on-girder bridge, rough road
bridge:
  type: slab_on_girder
  span: 20.0
  width: 11.25
  deck: {thickness: 0.20, youngs_modulus: 3.2e10, poisson_ratio: 0.2, density: 2461.0}
  girders:
    y: [1.125, 3.375, 5.625, 7.875, 10.125]
    eccentricity: 0.60
    area: 0.25
    inertia: 0.0309554
    inertia_lateral: 0.0309554    # ASSUMPTION: lateral bending barely matters for vertical loads
    torsion_ratio: 0.10       # seed paper section 6.1 assumption (GJ = 10% EI)
    youngs_modulus: 3.2e10
    density: 2461.0
    bottom_fibre: 0.50        # ASSUMPTION: girder depth 2(e - t/2), centroid at mid-depth
  mesh: {longitudinal: 20, transverse: 10}
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION: 2%
vehicles:
  # Table 1's vehicle as the BRVEAN two-axle model. From Table 1: total mass,
  # axle distance, tire stiffness (read as per axle). ASSUMPTIONS (not in the
  # paper): equal axle masses, unsprung mass 10% of each axle, suspension
  # stiffness equal to the tire stiffness, 1.8 m track.
  - model: two_axle_3d
    speed: 15.0               # varied by the sweep
    centreline_y: 5.625       # on the central girder
    axle_spacing: 4.0
    track_width: 1.8
    axle_mass: [4307.0, 4307.0]
    unsprung_mass: 430.7
    tire_stiffness: 531324
    suspension_stiffness: 531324
    interleaf_friction: 0.1     # ASSUMPTION, as the seed's control vehicle
road:
  approach: 30.0
  roughness: {model: psd, coefficient: 0.64e-6, exponent: 2.0, band: [0.01, 4.0], terms: 1000, seed: 1}
analysis:
  time_step: 0.001
  method: modal
  modes: 30
  free_vibration: 0.5
outputs:
  sections: [{name: mid, x: 10.0}]
  deflections: [{name: mid, x: 10.0, y: 5.625}]
  gauges: [{name: mid, x: 10.0, girders: all}]
