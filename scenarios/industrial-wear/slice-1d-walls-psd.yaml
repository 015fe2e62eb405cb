# slice-1d-walls.yaml with the real ball charge: four sizes instead of 5,187 balls of 70 mm (docs/wear.md#the-real-ball-charge).
# Industrial mill, 250 mm axial slice, 1D mesh, closed by two frictionless end planes (docs/wear.md#the-industrial-slice).
# The 5.8 m cement mill's first compartment at 13.48 rpm (76.75 % of critical with
# the 2.9 m shell radius) with the 36 Duolift plates of the 2383 h profile
# (liners/duolift_5p8m_2383h.csv, docs/decisions.md D47). The real charge's mass in 250 mm
# in its four sizes (5,104 balls). kn = kt = 2.5e6 N/m, e = 0.3 (cn from the lightest ball pair's m/2,
# the 63 mm balls', for every contact), ct = cn, mu = 0.75, dt = 5e-5 s. 2 rotations to the first pseudo steady state,
# then 3 recorded (one rotation is 60 / 13.48 = 4.451 s; end = 5 rotations).
scenario: slice-1d-walls-psd
description: industrial (four ball sizes) 5.8 m mill, 250 mm slice between frictionless walls, 1D mesh (35 segments x 3 rows per plate), six wear measures

materials:
  steel: {density: 7640}

time: {dt: 5.0e-5, end: 22.256}

bodies:
  - type: mill
    name: liner
    material: steel
    length: 0.250
    y_centre: 0.125
    liner: {profile: liners/duolift_5p8m_2383h.csv, plates: 36, discretisation: equal, segments: 35, rows: 3}
    speed: {rpm: 13.48}
    ends: frictionless_walls
    # the first compartment's four sizes (82.3 / 79.0 / 72.4 / 63.0 mm, 22.7 / 27.2 / 44.3 / 51.0 t of
    # 145.2 t) at the one-size charge's mass: 5,187 balls of 70 mm of 7640 kg/m^3, 7,117.1 kg
    charge:
      material: steel
      mass: 7117.1
      sizes: [{diameter: 0.0823, mass_pct: 15.634}, {diameter: 0.0790, mass_pct: 18.733},
              {diameter: 0.0724, mass_pct: 30.510}, {diameter: 0.0630, mass_pct: 35.123}]
      jitter: 0.04
      seed: 1

contact:
  type: linear_spring_slider_damper
  kn: 2.5e6
  kt: 2.5e6
  restitution: 0.3
  mu: 0.75

recorders:
  - {type: energy_csv, interval: 0.01}
  - {type: centre_of_gravity_csv, interval: 0.01}
  - {type: position_density, interval: 0.05, block: 1.0}

wear:
  - {type: normal_damping_energy, record_from: {rotations: 2}}
  - {type: tangential_damping_energy, record_from: {rotations: 2}}
  - {type: sliding_energy, record_from: {rotations: 2}}
  - {type: archard, record_from: {rotations: 2}}
  - {type: finnie, record_from: {rotations: 2}}
  - {type: excess_kinetic_energy, record_from: {rotations: 2}}
