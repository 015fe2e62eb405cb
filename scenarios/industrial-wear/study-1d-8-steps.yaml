# The 1D study with 8 steps and no smoothing (a reference for the step-size choice;
# docs/wear-study.md): a DEM run at every measured time through 12120 h, then about every 5,000 h,
# on the 250 mm periodic slice. K: study-1d-4-steps.yaml's calibrated K (run as far as its
# calibration first when runs/study-1d-4-steps has none).
study:
  type: wear
  name: study-1d-8-steps
  scenario: slice-1d-periodic.yaml
  wear_model: tangential_damping_energy
  wear_constant: {from_study: study-1d-4-steps.yaml}
  smoother: {type: none}
  steps: [2383, 7060, 12120, 17000, 22000, 27000, 32000, 37000, 41541]
  outputs: [7060, 12120, 16680, 23669, 33034, 41541]
  measured: data/duolift_5p8m_profiles.csv
  shell_radius: 2.9
  life_limit_mm: 20
