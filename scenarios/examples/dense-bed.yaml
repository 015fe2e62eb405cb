# A dense bed: 360 balls of 15 mm poured into a 94.5 mm square box (tools/bench/stability-limit.sh
# runs it at multiples of the stability bound; the stability tests use the same scene).
materials: {steel: {density: 7640}}
time: {dt: 1.6e-4, end: 2.0}
bodies:
  - {type: lattice, material: steel, radius: 0.0075, low: [0, 0, 0], high: [0.0945, 0.0945, 0.3], jitter: 0.04}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: steel, point: [0.0945, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 1, 0]}
  - {type: plane, material: steel, point: [0, 0.0945, 0], normal: [0, -1, 0]}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: 1.0e5, restitution: 0.3, mu: 0.75}
recorders: [{type: sphere_csv, interval: 0.1}]
