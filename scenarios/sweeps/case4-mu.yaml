# Sweep (d), docs/sweeps.md#shipped-sweeps: the lab mill's case 4 (the Duolift EU liner, whose
# valleys do not lock balls: docs/liners.md#the-laboratory-liners) over the friction mu in
# {0.25, 0.5, 0.75} at the calibrated model's e = 0.8 and kn = kt = 1e5 N/m, dt from the
# time-step advisor per variant (1 % artificial energy). Every variant continues case 4's final
# state (its output folder, 5 s simulated; run first when missing), settles for 1 s and is
# averaged over the next 2 s: the friction trend on a liner that carries no dead ring.
study:
  type: sweep
  name: case4-mu
  base: ../lab-mill/case4.yaml
  set: [time.dt=auto]
  continue: {from: ../lab-mill/case4.yaml, settle_s: 1.0, record_s: 2.0}
  grid: {contact.mu: [0.25, 0.5, 0.75]}
