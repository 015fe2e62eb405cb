# A 40 mm slice of the lab Duolift mill with 60 balls (tests/scenario/test_wear_study.cpp's): the
# fuzz targets' fast seed with a mill, a liner and wear models (the shipped mills take 20-30 s
# each to load in the checking build).
scenario: small_mill
materials:
  steel: {density: 7640}
time: {dt: 4.0e-5, end: 1.0}
bodies:
  - type: mill
    name: liner
    material: steel
    length: 0.04
    liner: {profile: liners/duolift_eu.csv, plates: 20, discretisation: as_given, rows: 2}
    speed: {rpm: 40}
    ends: periodic
    charge: {material: steel, ball_diameter: 0.015, balls: 60, seed: 3}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
recorders: [{type: energy_csv, interval: 0.01}]
wear: [{type: archard}, {type: normal_damping_energy}]
