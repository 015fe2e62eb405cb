# Laboratory mill, case 1 (docs/lab-mill.md#study-definition; ../shared/data/lab_mill_cases.yaml): perfecto_abab_v2 liner,
# 30 % filling, 70 % of the critical speed (from the liner's mean diameter). calibration case: measured 1449 W.
# docs/lab-mill.md#study-definition's calibrated model: kn = kt = 1e5 N/m, e = 0.8 (gives cn), ct = cn, mu = 0.75 for
# ball-ball and ball-wall, dt = 1e-5 s, 5 s simulated, samples every 0.01 s (averages over
# 2.5-5 s). Rotating end walls with friction.
scenario: case1
description: lab mill case 1 (perfecto_abab_v2, 30 % filling, 70 % critical speed)

materials:
  steel: {density: 7640}

time: {dt: 1.0e-5, end: 5.0}

bodies:
  - type: mill
    name: liner
    material: steel
    length: 0.400
    y_centre: 0.200
    liner: {profile: liners/perfecto_abab_v2.csv, plates: 40, discretisation: curvature, tolerance: 0, vertices: 30, rows: 1}
    speed: {critical_pct: 70}
    ends: rotating_walls
    charge: {material: steel, ball_diameter: 0.015, filling_pct: 30, bulk_density: 4580, jitter: 0.04, seed: 1}

contact:
  type: linear_spring_slider_damper
  kn: 1.0e5
  kt: 1.0e5
  restitution: 0.8
  mu: 0.75

recorders:
  - {type: energy_csv, interval: 0.01}
  - {type: centre_of_gravity_csv, interval: 0.01}
  - {type: position_density, interval: 0.01, block: 0.25}   # millsim report: density, contour, shoulder, toe
