# A single-file column of 1,000 balls of 15 mm, 15.75 m tall, falling onto a floor: a detector
# benchmark with long-lived contacts (docs/performance.md compares Verlet skins on it).
materials: {steel: {density: 7640}}
time: {dt: auto, end: 0.5}
bodies:
  - {type: lattice, material: steel, radius: 0.0075, low: [0, 0, 0], high: [0.01575, 0.01575, 15.75]}
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.3, mu: 0.75}
