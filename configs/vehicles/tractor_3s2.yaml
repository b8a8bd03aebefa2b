# A five-axle tractor-semitrailer (3S2: steer axle and drive tandem on the
# tractor, tandem on the trailer), 39.5 t. Every number is an ASSUMPTION of
# typical values for a laden European/US 3S2, not a measured vehicle:
#  - axle loads 5.5 + 2 x 8.5 (tractor) + 2 x 8.5 t (trailer);
#  - tractor body (sprung) mass 5.2 t: a 7.8 t tractor tare minus 2.6 t unsprung;
#    the rest of the tractor axles' load is the kingpin's (brvean places the
#    bodies' centres of gravity to reproduce the stated axle loads);
#  - steer axle on leaf springs (interleaf friction 0.1), drive and trailer
#    tandems on air suspensions (no friction, viscous damping 20 kN s/m per
#    axle), tire damping 2 kN s/m per axle;
#  - tire stiffness per axle with both sides together: 1.8 MN/m (two single
#    tyres), 3.5 MN/m (four dual tyres);
#  - kingpin 0.65 m ahead of the drive tandem's centre, 1.2 m high; centres of
#    gravity 1.1 m (tractor), 1.9 m (laden trailer) above the road.
#   vehicles:
#     - {include: vehicles/tractor_3s2.yaml, speed: 20.0}
# Calibration paths: vehicles[0].tractor.tire_stiffness[1], vehicles[0].kingpin, ...
model: tractor_semitrailer_3d
kingpin: 4.25
kingpin_height: 1.2
tractor:
  axle_offsets: [0.0, 3.6, 4.9]
  axle_mass: [5500, 8500, 8500]
  unsprung_mass: [600, 1000, 1000]
  tire_stiffness: [1.8e6, 3.5e6, 3.5e6]
  suspension_stiffness: [3.0e5, 6.0e5, 6.0e5]
  interleaf_friction: [0.1, 0.0, 0.0]
  suspension_damping: [0.0, 2.0e4, 2.0e4]
  tire_damping: 2.0e3
  track_width: 2.0
  body_mass: 5200
  radius_of_gyration: {pitch: 1.2, roll: 0.8}
  cg_height: 1.1
trailer:
  axle_offsets: [11.6, 12.9]
  axle_mass: [8500, 8500]
  unsprung_mass: [800, 800]
  tire_stiffness: [3.5e6, 3.5e6]
  suspension_stiffness: [1.0e6, 1.0e6]
  suspension_damping: 2.0e4
  tire_damping: 2.0e3
  track_width: 2.0
  radius_of_gyration: {pitch: 3.5, roll: 0.9}
  cg_height: 1.9
