# Balls dropped into a turning drum, with the out-of-tree impact_counter wear model.
# Run with: MILLSIM_PLUGIN_PATH=<plugin build folder> millsim run scenario.yaml
scenario: impact_counter_demo
materials:
  steel: {density: 7640}
time: {dt: 2.0e-5, end: 0.1}
bodies:
  - {type: lattice, material: steel, radius: 0.005, low: [-0.05, -0.01, -0.05], high: [0.05, 0.01, 0.0],
     cylinder_radius: 0.08, jitter: 0.04, count: 30}
  - type: mesh
    name: shell
    material: steel
    cylinder: {radius: 0.1, length: 0.02, segments: 32, rows: 1}
    motion: {axis: [0, 1, 0], rpm: -40}
  - {type: plane, material: steel, point: [0, -0.01, 0], normal: [0, 1, 0], no_tangential: true}
  - {type: plane, material: steel, point: [0, 0.01, 0], normal: [0, -1, 0], no_tangential: true}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
wear:
  - {type: impact_counter, start_time: 0.0}
