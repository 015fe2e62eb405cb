#!/usr/bin/env bash
# The industrial 1D and 2D periodic slices' cost per particle-step, in one invocation: both from
# the 1D slice's final state (runs/slice-1d-periodic, made first if missing: about 7 minutes on 2
# cores), 4,000 steps (0.2 s) each, six wear models on, no recorders, THREADS threads (default 2),
# REPEATS rounds (default 3) of alternating runs. Prints each run (particle-steps/s, the detection
# phase's share), then the medians and the 2D slice's cost per particle-step over the 1D's.
# Usage: [REPEATS=n] [THREADS=n] tools/bench/slices.sh
source "$(dirname "$0")/common.sh"
slice_state 0
out=$(mktemp -d)
for repeat in $(seq "${REPEATS:-3}"); do
  for variant in 1d:"$SLICE" 2d:scenarios/industrial-wear/slice-2d-periodic.yaml; do
    name=${variant%%:*}
    run_slice_from_state "$out/$name" "${THREADS:-2}" 0.2 "${variant#*:}"
    "$PY" -c "
import json; s = json.load(open('$out/$name/summary.json')); p = s['phase_wall_s']
print(f\"round $repeat  $name  {s['particle_steps_per_s']:.4g} particle-steps/s  {s['wall_s']:.2f} s  detect {100 * p['detect'] / s['wall_s']:.0f} %\")"
  done
done | tee "$out/runs.txt"
"$PY" - "$out/runs.txt" <<'SUMMARY'
import collections, statistics, sys
rates = collections.defaultdict(list)
for line in open(sys.argv[1]):
    words = line.split()
    rates[words[2]].append(float(words[3]))
median = {name: statistics.median(r) for name, r in rates.items()}
for name, m in median.items():
    print(f"summary {name}  median {m:.4g} particle-steps/s  ({len(rates[name])} runs)")
print(f"summary 2D cost per particle-step / 1D: {median['1d'] / median['2d']:.2f}")
SUMMARY
rm -rf "$out"
