# A three-axle rigid truck (steer axle + tandem), 24 t: the example of
# docs/config.md (rigid_truck_3d). Every number is an ASSUMPTION of
# typical values, not a measured vehicle: axle loads of a laden 6x4 tipper
# (6 + 9 + 9 t), dual tyres on the tandem (tire stiffness per axle, both
# sides together), leaf springs with interleaf friction 0.1 (as the seed's
# truck), small viscous tire damping (2 kN s/m per axle); radii of gyration
# left to brvean's default estimate (docs/vehicle.md).
#   vehicles:
#     - {include: vehicles/rigid_3axle.yaml, speed: 15.0}
model: rigid_truck_3d
axle_offsets: [0.0, 4.2, 5.55]
axle_mass: [6000, 9000, 9000]
unsprung_mass: [600, 800, 800]
tire_stiffness: [1.8e6, 3.5e6, 3.5e6]
suspension_stiffness: [3.0e5, 1.0e6, 1.0e6]
interleaf_friction: 0.1
tire_damping: 2.0e3
track_width: 2.0
cg_height: 1.5
