# The 2D study at the 8-step cadence of study-1d-8-steps (docs/wear-study.md#shipped-studies):
# study-2d-4-steps' first step (9,737 h on the 2383 h rates) folds the 2D plate; here the rates are
# renewed at every measured time through 12120 h, then about every 5,000 h. 2D mesh on the 250 mm
# slice between frictionless walls, 2 relaxation passes, 8 recorded rotations per step. K:
# study-1d-4-steps.yaml's calibrated K. Long: about 20 min per step on 2 cores.
study:
  type: wear
  name: study-2d-8-steps
  scenario: slice-2d-walls.yaml
  wear_model: tangential_damping_energy
  wear_constant: {from_study: study-1d-4-steps.yaml}
  smoother: {type: relaxation, passes: 2}
  steps: [2383, 7060, 12120, 17000, 22000, 27000, 32000, 37000, 41541]
  outputs: [7060, 12120, 16680, 23669, 33034, 41541]
  measured: data/duolift_5p8m_profiles.csv
  shell_radius: 2.9
  record_rotations: 8
  life_limit_mm: 20
