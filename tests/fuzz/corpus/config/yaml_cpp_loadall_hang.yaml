#  area: 0.3
    inertia: 0.03
    inertia_lateral: 0.005
    torsion_ratio: 0.1
,,,,,,,,    youngs_modulus: 3.0e10
    density: 2500
   .0, girders: all}]

#--set
vehicles[0].speed=20
bridge.girders.y[2]=4.5
vehicles[0].axle_mass=[9000].0, 3.0, 5.0]
   abl 11