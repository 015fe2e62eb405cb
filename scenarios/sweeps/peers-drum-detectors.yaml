# Sweep (c), docs/sweeps.md#shipped-sweeps: the collision detectors on the peers' drum (19,054 balls,
# 0.7 s; generate its files first: tools/peers/generate.sh). Same contacts, so the same results;
# the index's wall_s compares their times. Run with -j 1 so that the times are not shared.
study:
  type: sweep
  name: peers-drum-detectors
  base: ../examples/peers-drum.yaml
  set: ["recorders=[{type: energy_csv, interval: 0.01}]"]
  report: {from_s: 0.6}
  grid: {detector.type: [grid, sweep_and_prune]}
