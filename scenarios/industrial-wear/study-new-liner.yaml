# A new liner: the Duolift plate as delivered (the 0 h profile), worn with the K calibrated by
# study-1d-4-steps.yaml, without any measured data (a prediction from the geometry alone;
# docs/wear-study.md). The 0-2383 h soft skin is not modelled: hours count from 0 on the new plate.
study:
  type: wear
  name: study-new-liner
  scenario: slice-1d-periodic.yaml
  set: ["bodies.0.liner.profile=liners/duolift_5p8m_0h.csv"]
  wear_model: tangential_damping_energy
  wear_constant: {from_study: study-1d-4-steps.yaml}
  smoother: {type: relaxation, passes: 1}
  steps: [0, 12120, 23669, 33034, 41541]
  outputs: [7060, 12120, 16680, 23669, 33034, 41541]
  shell_radius: 2.9
  life_limit_mm: 20
