# The model choice (docs/wear-study.md#shipped-studies): study-1d-4-steps.yaml with the liner
# moved by Archard's sliding-work measure (normal force x sliding distance), which
# study-1d-4-steps' calibration ranked first (error sum 0.661 against 0.899 for the source's
# tangential damping energy: docs/wear-study/study-1d-4-steps_calibration.csv), instead of the
# source's model. Everything else as study-1d-4-steps; K calibrated on the same measured profiles
# (Archard's own K). Run: build/bin/millsim run scenarios/industrial-wear/study-1d-archard.yaml --threads 2
study:
  type: wear
  name: study-1d-archard
  scenario: slice-1d-periodic.yaml
  wear_model: archard
  wear_constant: calibrate
  calibration:
    profiles: {2383: liners/duolift_5p8m_2383h.csv, 7060: liners/duolift_5p8m_7060h.csv, 12120: liners/duolift_5p8m_12120h.csv}
  smoother: {type: relaxation, passes: 1}
  steps: [2383, 12120, 23669, 33034, 41541]
  outputs: [7060, 12120, 16680, 23669, 33034, 41541]
  measured: data/duolift_5p8m_profiles.csv
  shell_radius: 2.9
  first_rotations: 2
  settle_rotations: 1
  record_rotations: 3
  life_limit_mm: 20
