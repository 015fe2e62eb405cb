#!/usr/bin/env bash
# Lab-mill case 1 in LIGGGHTS (Debian package `liggghts`) on millsim's own liner and start:
# whether another DEM code on the same stand-in liner predicts the same rotation power as
# millsim (docs/lab-mill.md, Discussion). Builds the files (make_case1_files.py), runs
# in.case1 on RANKS MPI ranks (default 2) to END seconds (default 3.5), then prints the mean
# rotation power (liner + end walls) over FROM..END (default 2.5) with its standard error
# (from 0.1 s block means) next to millsim's `millsim report` figure for the same window when
# a full millsim run of case 1 is there (MILLSIM_RUN, else runs/lab-mill/case1 from
# tools/lab-mill/study.sh, else runs/check7/case1). About 25 minutes for 3.5 s on 2 cores.
# Usage: [RANKS=2] [END=3.5] [FROM=2.5] [MILLSIM_RUN=dir] tools/lab-mill/liggghts/run-case1.sh [OUTDIR=runs/liggghts-case1]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
out="${1:-runs/liggghts-case1}"
ranks="${RANKS:-2}" end="${END:-3.5}" from="${FROM:-2.5}"
command -v liggghts > /dev/null || { echo "needs LIGGGHTS: apt-get install --no-install-recommends liggghts" >&2; exit 1; }
mkdir -p "$out"
build/bin/millsim mesh scenarios/lab-mill/case1.yaml -o "$out/liner-binary.stl" > /dev/null
build/bin/millsim run scenarios/lab-mill/case1.yaml -q -o "$out/start" --set time.end=1.0e-5 \
  --set 'recorders=[{type: sphere_csv, interval: 1.0}]' --set output.final_state=false
/usr/bin/python3 tools/lab-mill/liggghts/make_case1_files.py "$out/liner-binary.stl" "$out/start/spheres.csv" \
  "$out/start/summary.json" "$out"
read -r cn rpm < "$out/params.txt"
steps=$(/usr/bin/python3 -c "print(round($end / 1.0e-5))")
mpirun --allow-run-as-root --oversubscribe -np "$ranks" liggghts -in tools/lab-mill/liggghts/in.case1 \
  -var DIR "$out" -var CN "$cn" -var RPM "$rpm" -var NSTEPS "$steps" -log "$out/log.liggghts" -echo none > "$out/stdout.txt"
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
for run in ${MILLSIM_RUN:-} runs/lab-mill/case1 runs/check7/case1; do
  if [ -f "$run/energy.csv" ]; then
    echo "millsim ($run), same window:"; build/bin/millsim report "$run" --from "$from" --to "$end" | grep -E "drive_avg|window"
    break
  fi
done
