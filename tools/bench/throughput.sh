#!/usr/bin/env bash
# Throughput of the peers' drum from its settled state (0.6 s): particle-steps/s, ns per contact
# and step, contacts per sphere, peak memory, for each thread count, over 5,000 steps
# (0.60-0.65 s) without recorders. Prints one JSON line per thread count.
# Usage: tools/bench/throughput.sh [threads...]   (default: 1 2)
source "$(dirname "$0")/common.sh"
settled_peers_state
out=$(mktemp -d)
for threads in ${@:-1 2}; do
  run_from_settled "$out/t$threads" "$threads" 0.65 --set recorders=[]
  "$PY" - "$out/t$threads/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall_per_step = s["wall_s"] / s["steps"]
print(json.dumps({
    "bench": "throughput", "scene": "peers-drum (settled, 0.60-0.65 s)", "threads": s["threads"],
    "balls": s["balls"], "steps": s["steps"], "wall_s": round(s["wall_s"], 2),
    "particle_steps_per_s": round(s["particle_steps_per_s"]),
    "ns_per_contact_step": round(wall_per_step / s["contacts_mean"] * 1e9, 1),
    "contacts_per_sphere": round(s["contacts_mean"] / s["balls"], 3),
    "peak_memory_mib": round(s["peak_memory_mib"], 1),
}))
PY
done
rm -rf "$out"
