#!/usr/bin/env bash
# What each optional piece of work costs on the peers' drum from its settled state (2,000 steps,
# 0.60-0.62 s): nothing recorded; energy bookkeeping on (energy_csv every 10 ms); every sphere
# written (sphere_csv every 1 ms, 20 records); skin 0 (candidates listed every step). Each run is
# repeated and the faster kept (the machine is shared). Prints one JSON line per setting with
# the slowdown relative to the first.
# Usage: tools/bench/switches.sh [threads]   (default 1)
source "$(dirname "$0")/common.sh"
settled_peers_state
threads="${1:-1}"
out=$(mktemp -d)
labels=("nothing recorded" "energy bookkeeping (energy_csv every 10 ms)" "energy_csv + sphere_csv every 1 ms"
        "skin 0 (listing every step)")
options_of() {  # the --set options of setting $1
  case "$1" in
    0) printf '%s\n' --set "recorders=[]" ;;
    1) printf '%s\n' --set "recorders=[{type: energy_csv, interval: 0.01}]" ;;
    2) printf '%s\n' --set "recorders=[{type: energy_csv, interval: 0.01}, {type: sphere_csv, interval: 0.001}]" ;;
    3) printf '%s\n' --set "recorders=[]" --set detector.skin=0 ;;
  esac
}
base=""
for k in "${!labels[@]}"; do
  mapfile -t options < <(options_of "$k")
  best=""
  for repeat in 1 2; do
    run_from_settled "$out/run" "$threads" 0.62 "${options[@]}" > /dev/null
    wall=$("$PY" -c "import json; print(json.load(open('$out/run/summary.json'))['wall_s'])")
    best=$("$PY" -c "print(min(float('$wall'), float('${best:-1e300}')))")
  done
  [ -n "$base" ] || base="$best"
  "$PY" -c "import json; print(json.dumps({'bench': 'switches', 'setting': '${labels[$k]}', 'threads': $threads, 'wall_s': round($best, 2), 'particle_steps_per_s': round(19054 * 2000 / $best), 'relative': round($best / $base, 3)}))"
done
rm -rf "$out"
