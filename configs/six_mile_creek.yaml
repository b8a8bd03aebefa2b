# Six Mile Creek bridge (seed paper 4.2, Table 2): an 11.28 m simply
# supported composite bridge, 180 mm concrete slab on six rolled steel
# joists, crossed by a fully loaded International ACCO 1950A truck.
#
# Where every number comes from:
#  - span 11.28 m, slab 180 mm, six joists "610 mm x 190 mm x 140 kg/m": 4.2.
#  - Joist section: ASSUMPTION, standard tables for the 610 x 229 x 140 kg/m
#    universal beam (BS 4), the rolled section of that depth and mass:
#    A = 178 cm^2, I = 111800 cm^4, I_minor = 4505 cm^4, J = 216 cm^4,
#    depth 617.2 mm; steel E = 2.0e11 Pa, G = 7.7e10 Pa, 7850 kg/m^3.
#  - Deck width and joist spacing: NOT in the paper. ASSUMPTION: 7.8 m deck,
#    joists at 1.30 m centres with 0.65 m edge distance (a two-lane rural
#    bridge of the period).
#  - Slab concrete: ASSUMPTION E = 2.8e10 Pa, nu = 0.2, 2400 kg/m^3. No
#    surfacing mass. Full composite action (shear studs), girder tops at the
#    slab soffit: eccentricity = 0.09 + 0.6172/2 = 0.3986 m.
#  - Truck (4.2): wheelbase 3.124 m, axle masses 4650 / 9150 kg, suspension
#    250 kN/m and tire 1564 kN/m (ASSUMED per axle). Unsprung masses 450 / 890
#    kg (Fafard et al. 1993, quoted in 6.2: ASSUMPTION), track 1.8 m and
#    interleaf friction 0.1: ASSUMPTIONS. Centred on the deck: ASSUMPTION (the
#    total section moment does not depend on it).
#  - Check: the static maximum midspan moment of these two axles on a simple
#    span is about 311 kN m (by statics; docs/verification.md); measured 305..330 kN m (Table 2).
# Run: brvean influence configs/six_mile_creek.yaml
title: Six Mile Creek bridge (seed paper 4.2)
bridge:
  type: slab_on_girder
  span: 11.28
  width: 7.8
  deck: {thickness: 0.18, youngs_modulus: 2.8e10, poisson_ratio: 0.2, density: 2400}
  girders:
    y: [0.65, 1.95, 3.25, 4.55, 5.85, 7.15]
    eccentricity: 0.3986
    area: 0.0178
    inertia: 1.118e-3
    inertia_lateral: 4.505e-5
    torsion_constant: 2.16e-6
    youngs_modulus: 2.0e11
    shear_modulus: 7.7e10
    density: 7850
    bottom_fibre: 0.3086
  mesh: {longitudinal: 24, transverse: 12}
  damping: {ratio: 0.02, modes: [1, 2]}   # ASSUMPTION
vehicles:
  - model: two_axle_3d
    speed: 12.0
    centreline_y: 3.9
    axle_spacing: 3.124
    track_width: 1.8
    axle_mass: [4650, 9150]
    unsprung_mass: [450, 890]
    tire_stiffness: 1.564e6
    suspension_stiffness: 2.5e5
    interleaf_friction: 0.1
road:
  approach: 20.0
  roughness: {model: psd, coefficient: 0.64e-6, exponent: 2.0, band: [0.01, 4.0], terms: 1000, seed: 1}
analysis:
  time_step: 0.0005
outputs:
  sections: [{name: mid, x: 5.64}]
  deflections: [{name: mid_c, x: 5.64, y: 3.9}]
  gauges: [{name: mid, x: 5.64, girders: all}]
