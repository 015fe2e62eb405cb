# Step-size sensitivity (docs/wear-study.md#step-size-sensitivity): study-1d-4-steps.yaml's steps
# with twice its calibrated K. The result is linear in K when steps are small, so this
# study's profile at 2383 + d hours should match study-1d-4-steps' at 2383 + 2 d; the outputs are
# the halves of study-1d-4-steps' (tools/wear/step_sensitivity.sh runs both and compares).
study:
  type: wear
  name: study-1d-2k
  scenario: slice-1d-periodic.yaml
  wear_model: tangential_damping_energy
  wear_constant: {from_study: study-1d-4-steps.yaml, scale: 2}
  smoother: {type: relaxation, passes: 1}
  steps: [2383, 12120, 23669]
  outputs: [4721.5, 7251.5, 9531.5, 13026, 17708.5, 21962]
  measured: data/duolift_5p8m_profiles.csv
  shell_radius: 2.9
  life_limit_mm: 20
