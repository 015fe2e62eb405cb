# A three-step wear study on small-mill.yaml (tests/scenario/test_wear_study.cpp's).
study:
  type: wear
  name: small
  scenario: small-mill.yaml
  wear_model: archard
  calibration: {profiles: {0: liners/duolift_eu.csv, 100: liners/duolift_eu.csv}}
  smoother: {type: relaxation, passes: 1}
  steps: [0, 100, 200]
  outputs: [50, 100, 200]
  shell_radius: 0.39
  first_rotations: 1
  settle_rotations: 1
  record_rotations: 1
  life_limit_mm: 5
