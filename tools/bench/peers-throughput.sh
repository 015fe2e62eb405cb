#!/usr/bin/env bash
# millsim on the peers' drum (scenarios/examples/peers-drum.yaml): 60,000 settling steps from
# the jittered start, then the timed window of 10,000 steps, with 1 and 2 threads.
# Prints one JSON line per thread count: particle-steps/s over the window, the liner's and the
# end walls' drive power averaged over the window, and the contact count at the end.
# Usage: tools/bench/peers-throughput.sh [threads...]   (default: 1 2; a full run takes minutes)
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/peers/generate.sh > /dev/null
out=$(mktemp -d)
for threads in ${@:-1 2}; do
  build/bin/millsim run scenarios/examples/peers-drum.yaml -q -o "$out/t$threads" --threads "$threads"
  /usr/bin/python3 - "$out/t$threads" "$threads" <<'PY'
import csv, json, sys
run, threads = sys.argv[1], int(sys.argv[2])
summary = json.load(open(f"{run}/summary.json"))
marks = {m["step"]: m["wall_s"] for m in summary["timing"]}
window = marks[70000] - marks[60000]
rows = [r for r in csv.DictReader(open(f"{run}/energy.csv")) if 0.6 < float(r["time_s"]) <= 0.7 + 1e-9]
def mean(key):
    return sum(float(r[key]) for r in rows) / len(rows)
print(json.dumps({
    "code": "millsim", "threads": threads, "balls": summary["balls"], "window_steps": 10000,
    "window_wall_s": round(window, 3),
    "particle_steps_per_s": round(summary["balls"] * 10000 / window),
    "liner_power_W": round(mean("drive_liner_W"), 1),
    "end_wall_power_W": round(mean("drive_front_wall_W") + mean("drive_back_wall_W"), 1),
    "contacts_at_end": summary["contacts_final"],
}))
PY
done
