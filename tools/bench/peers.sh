#!/usr/bin/env bash
# millsim and LIGGGHTS 3.8 (Debian `liggghts`) on the peers' drum, in one invocation: for each
# thread count n, LIGGGHTS on n MPI ranks (tools/peers/liggghts/in.mill, a copy of the peers'
# input) and millsim on n threads (scenarios/examples/peers-drum.yaml), both 60,000 settling
# steps from the jittered start and then the timed window of 10,000 steps (0.6-0.7 s).
# Prints per code and n: particle-steps/s over the window, liner and end-wall power averaged over
# the window, contacts at the end; then the ratio millsim / LIGGGHTS. JSON lines.
# The codes differ in detail (LIGGGHTS limits the spring alone by Coulomb, millsim by default
# spring plus damper; LIGGGHTS counts a ball on a facet edge once per facet, millsim once):
# compare the powers as a sanity check, not digit by digit. COULOMB=spring runs millsim with
# LIGGGHTS' Coulomb limit (contact.coulomb: spring) for a like-with-like comparison; the speed
# figures of docs/performance.md are on the default (spring_and_damper).
# Usage: [COULOMB=spring_and_damper|spring] tools/bench/peers.sh [threads...]   (default: 1 2; about 15 minutes on 2 cores)
#        MILLSIM_ONLY=1 tools/bench/peers.sh ...   (skip LIGGGHTS)
source "$(dirname "$0")/common.sh"
coulomb="${COULOMB:-spring_and_damper}"
case "$coulomb" in spring_and_damper | spring) ;; *) echo "COULOMB must be spring_and_damper or spring, not '$coulomb'" >&2; exit 2 ;; esac
out=$(mktemp -d)
data=scenarios/examples/peers-data
balls="$(pwd)/$data/balls_jitter.data"
if [ -z "${MILLSIM_ONLY:-}" ]; then
  command -v liggghts > /dev/null || { echo "LIGGGHTS missing: apt-get install --no-install-recommends liggghts (its recommended paraview removes libvtk9-dev, which the build needs), or MILLSIM_ONLY=1" >&2; exit 1; }
  mkdir -p "$out/lig/liggghts" "$out/lig/mesh"
  cp tools/peers/liggghts/in.mill "$out/lig/liggghts/"
  cp "$data"/liner.stl "$data"/cap0.stl "$data"/cap1.stl "$out/lig/mesh/"
fi
for threads in ${@:-1 2}; do
  if [ -z "${MILLSIM_ONLY:-}" ]; then
    tag="lig_np$threads"
    (cd "$out/lig/liggghts" && mpirun --allow-run-as-root --oversubscribe -np "$threads" liggghts -in in.mill \
      -var BALLS "$balls" \
      -var NSETTLE 60000 -var NTIME 10000 -var TAG "$tag" -var OUTDIR "$out" -log none > "$out/$tag.out" 2>&1) || true
  fi
  # drive power sampled every 0.5 ms (200 samples in the window), as LIGGGHTS averages every 10 steps
  "$MILLSIM" run "$PEERS" -q -o "$out/millsim$threads" --threads "$threads" --set output.final_state=false \
    --set recorders.0.interval=0.0005 --set "contact.coulomb=$coulomb"
  "$PY" - "$out" "$threads" "${MILLSIM_ONLY:-}" "$coulomb" <<'PY'
import csv, json, os, re, sys
out, threads, millsim_only, coulomb = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
run = f"{out}/millsim{threads}"
summary = json.load(open(f"{run}/summary.json"))
marks = {m["step"]: m["wall_s"] for m in summary["timing"]}
window = marks[70000] - marks[60000]
rows = [r for r in csv.DictReader(open(f"{run}/energy.csv")) if 0.6 < float(r["time_s"]) <= 0.7 + 1e-9]
mean = lambda key: sum(float(r[key]) for r in rows) / len(rows)
mine = {"code": "millsim", "coulomb": coulomb, "threads": threads, "window_steps": 10000, "window_wall_s": round(window, 2),
        "particle_steps_per_s": round(summary["balls"] * 10000 / window),
        "liner_power_W": round(mean("drive_liner_W"), 1),
        "end_wall_power_W": round(mean("drive_front_wall_W") + mean("drive_back_wall_W"), 1),
        "contacts_at_end": summary["contacts_final"]}
print(json.dumps(mine))
if millsim_only:
    sys.exit()
text = open(f"{out}/lig_np{threads}.out").read()
loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
if not loops:
    print(json.dumps({"code": "LIGGGHTS", "ranks": threads, "error": "no timed loop; see " + out}))
    sys.exit()
seconds, _, steps, atoms = loops[-1]
power = [l.split() for l in open(f"{out}/lig_np{threads}_power.txt") if not l.startswith("#")][-1]
contacts = None
header = None
for line in text.splitlines():  # the last thermo row of the window: ccsum counts each ball pair twice
    words = line.split()
    if words[:1] == ["Step"] and "ccsum" in words:
        header = words
    elif header and len(words) == len(header) and words[0].isdigit():
        contacts = float(words[header.index("ccsum")]) / 2
walls = open(f"{out}/lig_np{threads}_wall_contacts.txt").read().split("ITEM: NUMBER OF ENTRIES")
wall_contacts = int(walls[-1].split()[0]) if len(walls) > 1 else 0
theirs = {"code": "LIGGGHTS", "ranks": threads, "window_steps": int(steps), "window_wall_s": float(seconds),
          "particle_steps_per_s": round(int(atoms) * int(steps) / float(seconds)),
          "liner_power_W": round(abs(float(power[4])), 1), "end_wall_power_W": round(abs(float(power[5])), 1),
          "contacts_at_end": None if contacts is None else int(contacts + wall_contacts)}
print(json.dumps(theirs))
print(json.dumps({"ratio": "millsim / LIGGGHTS", "threads_or_ranks": threads,
                  "speed": round(mine["particle_steps_per_s"] / theirs["particle_steps_per_s"], 2)}))
PY
done
echo "# logs in $out" >&2
