#!/usr/bin/env bash
# What the wear models and the Verlet skin cost on the industrial 1D periodic slice
# (docs/wear.md#wall-time): 10,000 steps (0.5 s) from the final state of a full run
# (runs/slice-1d-periodic, made first if missing: about 9 minutes on 2 cores), no recorders, two
# threads, REPEATS rounds (default 2) of alternating runs: the six wear models, none, and the
# models with a skin of 17.5 and 26 mm (the default is a quarter of the radius, 8.75 mm).
# Prints wall time, particle-steps/s and the detection and wear phases of each run.
# Usage: [REPEATS=n] tools/bench/slice.sh
source "$(dirname "$0")/common.sh"
slice_state 0.5
out=$(mktemp -d)
for repeat in $(seq "${REPEATS:-2}"); do
  for variant in "wear" "no_wear --set wear=[]" "skin_17.5mm --set detector.skin=0.0175" "skin_26mm --set detector.skin=0.026"; do
    name=${variant%% *}
    extra=()
    [ "$name" = "$variant" ] || read -r -a extra <<< "${variant#* }"
    OMP_PROC_BIND=true OMP_PLACES=cores "$MILLSIM" run "$SLICE" -q -o "$out/$name" --threads 2 \
      --set "initial_state.file=$STATE" --set "time.end=$SLICE_END" --set recorders=[] --set output.final_state=false "${extra[@]}"
    "$PY" -c "
import json; s = json.load(open('$out/$name/summary.json')); p = s['phase_wall_s']
print(f\"round $repeat  {'$name':12s} {s['wall_s']:6.2f} s  {s['particle_steps_per_s']:.3g} particle-steps/s  detect {p['detect']:.2f} s  wear {p['wear']:.2f} s\")"
  done
done
