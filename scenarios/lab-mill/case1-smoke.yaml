# Laboratory mill, case 1 (docs/lab-mill.md#study-definition, ../shared/data/lab_mill_cases.yaml), short: the full charge of
# 19,054 balls for 0.15 s (15,000 steps: the charge lands on the liner and starts to be lifted),
# for CI and quick looks. The full case is case1.yaml.
scenario: case1-smoke
description: lab mill case 1 (perfecto_abab_v2, 30 % filling, 70 % critical speed), first 0.15 s

materials:
  steel: {density: 7640}

time: {dt: 1.0e-5, end: 0.15}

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
  type: linear_spring_slider_damper      # docs/lab-mill.md#study-definition's calibrated model
  kn: 1.0e5
  kt: 1.0e5
  restitution: 0.8
  mu: 0.75

recorders:
  - {type: energy_csv, interval: 0.01}
  - {type: centre_of_gravity_csv, interval: 0.01}
  - {type: position_density, interval: 0.01, block: 0.05}   # millsim report: density, contour, shoulder, toe
  - {type: timeseries_hdf5, interval: 0.01}
  - {type: vtk_snapshots, interval: 0.05, frame: liner}    # ParaView: open vtk/snapshot_spheres.pvd and vtk/snapshot_liner.pvd
