# study-1d-4-steps.yaml's first step with the K of the 2383-7060 h interval alone (not the
# hour-weighted K of both intervals): its 12120 h profile against the measured one
# (docs/wear-study.md#results).
study:
  type: wear
  name: study-1d-k-first-interval
  scenario: slice-1d-periodic.yaml
  wear_model: tangential_damping_energy
  wear_constant: {from_study: study-1d-4-steps.yaml, interval: 2383}
  smoother: {type: relaxation, passes: 1}
  steps: [2383, 12120]
  outputs: [7060, 12120]
  measured: data/duolift_5p8m_profiles.csv
  shell_radius: 2.9
  life_limit_mm: 20
