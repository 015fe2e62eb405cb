# The 2D study: unstructured mesh on the 250 mm slice between frictionless walls (walls order the
# balls in axial lanes, so grooves can start; docs/wear-study.md), 4 steps with 2 relaxation passes, 8 recorded
# rotations per step (a 2D mesh needs more to converge: docs/wear.md). K: study-1d-4-steps.yaml's calibrated K.
# Long: about 9 rotations of the 2D slice per step (docs/wear-study.md).
study:
  type: wear
  name: study-2d-4-steps
  scenario: slice-2d-walls.yaml
  wear_model: tangential_damping_energy
  wear_constant: {from_study: study-1d-4-steps.yaml}
  smoother: {type: relaxation, passes: 2}
  steps: [2383, 12120, 23669, 33034, 41541]
  outputs: [7060, 12120, 16680, 23669, 33034, 41541]
  measured: data/duolift_5p8m_profiles.csv
  shell_radius: 2.9
  record_rotations: 8
  life_limit_mm: 20
