# Sweep (b), docs/sweeps.md#shipped-sweeps: the linear spring-slider-damper of case 1 against
# Hertz-Mindlin at the same contact duration: E = 65.27 MPa (E* = 35.86 MPa, nu = 0.3) gives the
# linear law's 0.8183 ms for a ball pair at 5 m/s (`millsim timestep`), same e = 0.8 and mu = 0.75.
# Both continue case 1's final state (Hertz-Mindlin with its contacts afresh), settle 1 s, average 2 s;
# dt from the advisor per variant.
study:
  type: sweep
  name: case1-laws
  base: ../lab-mill/case1.yaml
  set: [time.dt=auto]
  continue: {from: ../lab-mill/case1.yaml, settle_s: 1.0, record_s: 2.0}
  variants:
    - {name: linear}
    - name: hertz_mindlin
      contact: {type: hertz_mindlin, youngs_modulus: 6.527e7, poisson_ratio: 0.3, restitution: 0.8, mu: 0.75}
      initial_state.contact_history: drop
