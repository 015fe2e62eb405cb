# A small turning drum with the out-of-tree wear model impact_power beside the built-in
# excess_kinetic_energy: with k = 1 and exponent 2, impact_power is m v_n^2 on every new contact,
# which excess_kinetic_energy counts too when v_n > 0.1 m/s.
# Run with: MILLSIM_PLUGIN_PATH=<plugin build folder> millsim run scenario.yaml
scenario: impact_power_demo
materials:
  steel: {density: 7640}
time: {dt: 2.0e-5, end: 0.3}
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
recorders: []
wear:
  - {type: impact_power, k: 1.0, exponent: 2}
  - {type: impact_power, k: 3.0, exponent: 2, record_from: 0.1}
  - {type: excess_kinetic_energy}
