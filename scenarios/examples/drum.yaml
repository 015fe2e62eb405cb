# A small rotating drum: 200 steel balls of 10 mm in a 200 mm drum, 40 mm long, turning at
# 40 rpm (about 63 % of critical speed) with rotating end walls. Runs in seconds; the smallest
# complete example of a scenario. Reference of every key: docs/scenarios.md.
scenario: drum
description: small rotating drum, quick end-to-end example

materials:
  steel: {density: 7640}

gravity: [0, 0, -9.81]

time:
  dt: auto            # the time-step advisor: 1 % artificial energy (millsim timestep)
  end: 0.5

bodies:
  - type: lattice
    material: steel
    radius: 0.005
    low: [-0.09, -0.02, -0.09]
    high: [0.09, 0.02, 0.03]
    cylinder_radius: 0.08
    jitter: 0.04
    seed: 7
    count: 200
  - type: mesh
    name: shell
    material: steel
    cylinder: {radius: 0.1, length: 0.04, segments: 48, rows: 2}
    motion: {axis: [0, 1, 0], rpm: -40}      # the mill turns negatively about +y (docs/mills.md#coordinates-and-rotation-sense)
  - type: plane
    name: front_wall
    material: steel
    point: [0, -0.02, 0]
    normal: [0, 1, 0]
    motion: {axis: [0, 1, 0], rpm: -40}
  - type: plane
    name: back_wall
    material: steel
    point: [0, 0.02, 0]
    normal: [0, -1, 0]
    motion: {axis: [0, 1, 0], rpm: -40}

detector: {type: grid}

contact:
  type: linear_spring_slider_damper
  kn: 1.0e5
  kt: 1.0e5
  restitution: 0.8
  mu: 0.75

recorders:
  - {type: sphere_csv, interval: 0.05}
  - {type: energy_csv, interval: 0.01}

output:
  dir: runs/drum
