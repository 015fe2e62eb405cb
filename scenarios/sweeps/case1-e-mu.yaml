# Sweep (a), docs/sweeps.md#shipped-sweeps: the lab mill's case 1 over the restitution e and the
# friction mu at kn = kt = 1e5 N/m (9 variants), and kn = kt = 1e6 N/m at e = 0.6 for each mu (3),
# dt from the time-step advisor per variant (1 % artificial energy). Every variant continues case
# 1's final state (runs/case1/final_state.h5, 5 s simulated; run first when missing), settles for
# 1 s (0.58 rotations) and is averaged over the next 2 s. A few hours on 2 cores: resumable.
study:
  type: sweep
  name: case1-e-mu
  base: ../lab-mill/case1.yaml
  set: [time.dt=auto]
  continue: {from: ../lab-mill/case1.yaml, settle_s: 1.0, record_s: 2.0}
  grid:
    - {contact.restitution: [0.3, 0.6, 0.9], contact.mu: [0.25, 0.5, 0.75]}
    - {contact.kn: [1.0e6], contact.kt: [1.0e6], contact.restitution: [0.6], contact.mu: [0.25, 0.5, 0.75]}
