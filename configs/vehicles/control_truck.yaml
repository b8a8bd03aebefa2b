# The seed paper's control truck (two_axle_3d): a two-axle rigid truck with
# leaf-spring suspensions (interleaf friction), as in configs/ma_tau_wai.yaml.
# Source: seed paper Table 2 (axle loads, stiffnesses, friction); the radii of
# gyration are brvean's documented default estimate written out (ASSUMPTION:
# uniform box 1.2 S long, 1.1 S_w square section; the paper used MacInnis et
# al. 1997). Use in a config:
#   vehicles:
#     - {include: vehicles/control_truck.yaml, speed: 10.0, centreline_y: 2.648}
model: two_axle_3d
axle_spacing: 4.6
track_width: 2.0
axle_mass: [6520, 8860]
unsprung_mass: [500, 500]
tire_stiffness: [3.25e6, 3.25e6]
suspension_stiffness: [4.709e5, 7.946e5]
interleaf_friction: 0.1
radius_of_gyration: {pitch: 1.594, roll: 0.898}
