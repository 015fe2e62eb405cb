# 5000 balls of 10 mm packed slightly overlapping (spacing 1.98 r) in a turning drum: thousands
# of contacts from the first step. A quick, repeatable profiling scene (tools/bench/instructions.sh).
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 0.003}
bodies:
  - {type: lattice, material: steel, radius: 0.005, spacing: 0.0099, low: [-0.2, -0.06, -0.2], high: [0.2, 0.06, 0.02],
     cylinder_radius: 0.195, count: 5000}
  - {type: mesh, name: shell, material: steel, cylinder: {radius: 0.2, length: 0.12, segments: 96, rows: 4},
     motion: {axis: [0, 1, 0], rpm: -30}}
  - {type: plane, material: steel, point: [0, -0.06, 0], normal: [0, 1, 0], motion: {axis: [0, 1, 0], rpm: -30}}
  - {type: plane, material: steel, point: [0, 0.06, 0], normal: [0, -1, 0], motion: {axis: [0, 1, 0], rpm: -30}}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
