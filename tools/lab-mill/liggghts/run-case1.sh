#!/usr/bin/env bash
# Lab-mill case 1 in LIGGGHTS (Debian package `liggghts`) on millsim's own liner and start:
# whether another DEM code on the same stand-in liner predicts the same rotation power as
# millsim (docs/lab-mill.md, Discussion). Builds the files (make_case1_files.py), runs
# in.case1 on RANKS MPI ranks (default 2) to END seconds (default 3.5), then prints the mean
# rotation power (liner + end walls) over FROM..END (default 2.5) with its standard error
# (from 0.1 s block means) next to millsim's `millsim report` figure for the same window: of
# MILLSIM_RUN when given, else of millsim run here on the same start and model to END
# (OUTDIR/millsim; kept and reused while its settings are the same).
# E (restitution, default 0.8) and MU (friction, default 0.75) set both codes' model; COULOMB
# sets millsim's Coulomb limit: spring_and_damper (default, the source's law) or spring
# (LIGGGHTS' own: the spring alone limited, the damper only while sticking; like with like).
# MILLSIM (default build/bin/millsim) names the millsim build (a snapshot, for one kernel).
# About 25 minutes for 3.5 s on 2 cores for LIGGGHTS, as long again for millsim.
# Usage: [RANKS=2] [END=3.5] [FROM=2.5] [E=0.8] [MU=0.75] [COULOMB=spring_and_damper|spring] [MILLSIM_RUN=dir] [MILLSIM=bin]
#        tools/lab-mill/liggghts/run-case1.sh [OUTDIR=runs/liggghts-case1]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
out="${1:-runs/liggghts-case1}"
ranks="${RANKS:-2}" end="${END:-3.5}" from="${FROM:-2.5}"
e="${E:-0.8}" mu="${MU:-0.75}" coulomb="${COULOMB:-spring_and_damper}"
case "$coulomb" in spring_and_damper | spring) ;; *) echo "COULOMB must be spring_and_damper or spring, not '$coulomb'" >&2; exit 2 ;; esac
millsim="${MILLSIM:-build/bin/millsim}"
command -v liggghts > /dev/null || { echo "needs LIGGGHTS: apt-get install --no-install-recommends liggghts" >&2; exit 1; }
mkdir -p "$out"
"$millsim" mesh scenarios/lab-mill/case1.yaml -o "$out/liner-binary.stl" > /dev/null
"$millsim" run scenarios/lab-mill/case1.yaml -q -o "$out/start" --set time.end=1.0e-5 \
  --set 'recorders=[{type: sphere_csv, interval: 1.0}]' --set output.final_state=false
/usr/bin/python3 tools/lab-mill/liggghts/make_case1_files.py "$out/liner-binary.stl" "$out/start/spheres.csv" \
  "$out/start/summary.json" "$out" "$e"
read -r cn rpm < "$out/params.txt"
steps=$(/usr/bin/python3 -c "print(round($end / 1.0e-5))")
mpirun --allow-run-as-root --oversubscribe -np "$ranks" liggghts -in tools/lab-mill/liggghts/in.case1 \
  -var DIR "$out" -var CN "$cn" -var RPM "$rpm" -var NSTEPS "$steps" -var MU "$mu" -log "$out/log.liggghts" -echo none > "$out/stdout.txt"
/usr/bin/python3 - "$out/power.txt" "$from" "$end" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
start, end = float(sys.argv[2]), float(sys.argv[3])
kept = [(r[0] * 1e-5, r[1] + r[2], r[1]) for r in rows if start < r[0] * 1e-5 <= end + 1e-9]
total = [k[1] for k in kept]
blocks = [statistics.mean(total[i:i + 10]) for i in range(0, len(total) - 9, 10)]
error = statistics.stdev(blocks) / len(blocks) ** 0.5 if len(blocks) > 1 else float("nan")
print(f"LIGGGHTS rotation power {start}-{end} s: {statistics.mean(total):.1f} +- {error:.1f} W "
      f"(liner {statistics.mean(k[2] for k in kept):.1f} W, {len(kept)} samples of 0.01 s)")
PY
settings=(--set "contact.restitution=$e" --set "contact.mu=$mu" --set "contact.coulomb=$coulomb" --set "time.end=$end")
run="${MILLSIM_RUN:-$out/millsim}"
# the liner is part of what the run must match (case1.yaml may move to another stand-in)
made_with="$(/usr/bin/python3 tools/lab-mill/liner_name.py scenarios/lab-mill/case1.yaml) ${settings[*]}"
if [ -z "${MILLSIM_RUN:-}" ] && [ "$(cat "$run/settings.txt" 2>/dev/null)" != "$made_with" ]; then
  echo "millsim: case 1 with ${settings[*]} -> $run"
  rm -rf "$run"
  "$millsim" run scenarios/lab-mill/case1.yaml -q -o "$run" --threads "$ranks" "${settings[@]}"
  echo "$made_with" > "$run/settings.txt"
fi
echo "millsim ($run), same window:"
"$millsim" report "$run" --from "$from" --to "$end" | grep -E "drive_avg|window"
