# The peers' drum (../shared/peers/): the scene LIGGGHTS and YADE ran for the speed comparison.
# 19,054 balls of 15 mm from the jittered lattice, a 2,400-facet wavy liner
# r = 0.386 + 0.006 cos(40 theta) over 0 < y < 0.4, end walls turning with the mill (planes here,
# meshes in LIGGGHTS, whose planes cannot rotate), kn = kt = 1e5, cn = ct = 18.6, mu = 0.75,
# dt = 1e-5 s, 33.70 rpm about -y. 60,000 settling steps, then the timed window of 10,000.
# Generate the liner and the balls first: tools/peers/generate.sh
# Differences to LIGGGHTS: millsim limits spring + damper by Coulomb (LIGGGHTS the spring alone)
# and counts a contact on a mesh edge once (docs/mills.md#mill-geometry), see docs/performance.md.
scenario: peers-drum
materials:
  steel: {density: 7640}
time: {dt: 1.0e-5, end: 0.7}
bodies:
  - {type: sphere_file, material: steel, file: peers-data/balls_jitter.data, format: liggghts_data}
  - type: mesh
    name: liner
    material: steel
    stl: peers-data/liner.stl
    motion: {axis: [0, 1, 0], rpm: -33.70}
  - {type: plane, name: front_wall, material: steel, point: [0, 0, 0], normal: [0, 1, 0],
     motion: {axis: [0, 1, 0], rpm: -33.70}}
  - {type: plane, name: back_wall, material: steel, point: [0, 0.4, 0], normal: [0, -1, 0],
     motion: {axis: [0, 1, 0], rpm: -33.70}}
detector: {type: grid}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, kt: 1.0e5, cn: 18.6, ct: 18.6, mu: 0.75}
recorders:
  - {type: energy_csv, interval: 0.01}
output: {dir: runs/peers-drum}
