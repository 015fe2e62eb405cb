#!/usr/bin/env bash
# The laboratory-mill study (docs/lab-mill.md) from a clean checkout, one command:
#   tools/lab-mill/study.sh [--threads N] [--report-only] [CASE ...]
# Builds millsim if needed, runs each case (default: case1 case1-e03 case2 case3 case4; about
# 17-25 min each on 2 quiet cores) into runs/lab-mill/CASE, reports it over the study's window 2.5-5 s
# (`millsim report`, which also detects the steady state), plots it, and writes the results section of
# docs/lab-mill.md from every reported case found under runs/lab-mill. --report-only skips the runs (reports and
# the document from runs already there). A case whose run finished on the same scenario and liner
# files (their hashes in CASE/inputs.sha256) is not run again; an interrupted one goes on from its
# newest checkpoint (`millsim run --resume`), so the study can be stopped and started again
# (delete runs/lab-mill/CASE to run a case again after rebuilding millsim). MILLSIM (default
# build/bin/millsim) names another build, e.g. a snapshot that stays the same while the tree moves
# on, so that every case comes from one kernel. Needs tools/install-deps.sh for the plots.
set -euo pipefail
cd "$(dirname "$0")/../.."
threads=2
report_only=0
cases=()
while [ $# -gt 0 ]; do
  case "$1" in
    --threads) threads="$2"; shift 2 ;;
    --report-only) report_only=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) cases+=("$1"); shift ;;
  esac
done
[ ${#cases[@]} -gt 0 ] || cases=(case1 case1-e03 case2 case3 case4)
python=/usr/bin/python3
[ -x "$python" ] || python=python3
millsim=${MILLSIM:-build/bin/millsim}
[ -n "${MILLSIM:-}" ] || [ -x build/bin/millsim ] || tools/build.sh
mkdir -p runs/lab-mill
# The hashes of a case's scenario file and the liner profile it names.
inputs_of() {
  local scenario="scenarios/lab-mill/$1.yaml" liner
  liner="$(/usr/bin/python3 tools/lab-mill/liner_name.py --file "$scenario")"  # a smooth shell names none
  sha256sum "$scenario" ${liner:+"$liner"}
}
finished() { grep -q '"status": "ok"' "$1/summary.json" 2>/dev/null; }
run_case() {
  local c="$1" run="runs/lab-mill/$1"
  if [ "$(cat "$run/inputs.sha256" 2>/dev/null)" = "$(inputs_of "$c")" ]; then
    if finished "$run"; then echo "study: $c finished before on the same inputs"; return; fi
    if ls "$run"/checkpoints/* > /dev/null 2>&1; then
      echo "study: $c goes on from its checkpoint (log in $run.log)"
      "$millsim" run --resume "$run" --threads "$threads" >> "$run.log" 2>&1 && return
      echo "study: $c could not go on (see $run.log): running it from the start"
    fi
  fi
  echo "study: running $c (log in $run.log)"
  rm -rf "$run"
  mkdir -p "$run"
  inputs_of "$c" > "$run/inputs.sha256"
  "$millsim" run "scenarios/lab-mill/$c.yaml" -o "$run" --threads "$threads" > "$run.log" 2>&1
}
for c in "${cases[@]}"; do
  run=runs/lab-mill/$c
  [ "$report_only" = 1 ] || run_case "$c"
  [ -f "$run/summary.json" ] || { echo "study: $run has no run; skipped"; continue; }
  "$millsim" report "$run" --from 2.5 --to 5
  "$python" tools/lab-mill/plot_report.py "$run"
done
"$python" tools/lab-mill/write_study.py runs/lab-mill docs/lab-mill.md
