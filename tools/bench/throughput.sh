#!/usr/bin/env bash
# Throughput from a saved steady state, without recorders: particle-steps/s, ns per contact and
# step, contacts per sphere, peak memory, for each scene and thread count. Scenes: `peers` (the
# peers' drum from its settled state, 5,000 steps over 0.60-0.65 s) and `case1` (lab-mill case 1,
# 19,054 balls, from its pseudo-steady state, 5,000 steps = 0.05 s). Prints one JSON line each,
# with the wall time per step of each phase of the step (summary.json's phase_wall_s).
# Usage: tools/bench/throughput.sh [threads...]   (default: 1 2; SCENES="peers case1" by default)
source "$(dirname "$0")/common.sh"
out=$(mktemp -d)
for scene in ${SCENES:-peers case1}; do
  case "$scene" in
    peers) settled_peers_state ;;
    case1) lab_case1_state ;;
    *) echo "unknown scene $scene (peers, case1)" >&2; exit 2 ;;
  esac
  for threads in ${@:-1 2}; do
    if [ "$scene" = peers ]; then
      run_from_settled "$out/$scene$threads" "$threads" 0.65 --set recorders=[]
      label="peers-drum (settled, 0.60-0.65 s)"
    else
      run_case1_from_steady "$out/$scene$threads" "$threads" 0.05 --set recorders=[]
      label="lab-mill case 1 (steady, 0.05 s)"
    fi
    "$PY" - "$out/$scene$threads/summary.json" "$label" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall_per_step = s["wall_s"] / s["steps"]
print(json.dumps({
    "bench": "throughput", "scene": sys.argv[2], "threads": s["threads"],
    "balls": s["balls"], "steps": s["steps"], "wall_s": round(s["wall_s"], 2),
    "particle_steps_per_s": round(s["particle_steps_per_s"]),
    "ns_per_contact_step": round(wall_per_step / s["contacts_mean"] * 1e9, 1),
    "contacts_per_sphere": round(s["contacts_mean"] / s["balls"], 3),
    "peak_memory_mib": round(s["peak_memory_mib"], 1),
    "phase_ms_per_step": {k: round(v / s["steps"] * 1e3, 4) for k, v in s["phase_wall_s"].items()},
}))
PY
  done
done
rm -rf "$out"
