# The multi-step liner-wear study on the 250 mm periodic slice with the 1D mesh
# (docs/wear-study.md): 4 steps (2383, 12120, 23669, 33034 -> 41541 h), one relaxation pass, K
# calibrated first on the measured 2383, 7060 and 12120 h profiles (DEM runs on the 2383 h liner -
# step 1's own run - and on the 7060 h liner). Run: build/bin/millsim run scenarios/industrial-wear/study-1d-4-steps.yaml --threads 2
study:
  type: wear
  name: study-1d-4-steps
  scenario: slice-1d-periodic.yaml
  wear_model: tangential_damping_energy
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
