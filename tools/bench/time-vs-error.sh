#!/usr/bin/env bash
# Wall time against error on the peers' drum, from its settled state (0.6 s) over the same
# simulated window (0.60-0.80 s): dt from the advisor's value (3.0e-5 s) down to a 4x smaller
# reference (7.5e-6 s), and detector / skin variants at the advisor's dt. For each run: wall
# time, the window averages of the rotation (drive) power and of the centre of gravity (x, z),
# each with its standard error (batch means), and their differences from the reference with the
# combined standard error - a difference below two standard errors is reported as noise.
# Prints one JSON line per run and a table, and writes docs/img/time-vs-error.png.
# The scene `case1` does the same on lab-mill case 1 from its pseudo-steady state over 0.2 s,
# dt from 2e-5 s through the scenario's 1e-5 s (the advisor's 1.07e-5 s for e = 0.8) down to a
# 4x smaller reference (2.5e-6 s); it writes docs/img/time-vs-error-case1.png.
# Usage: tools/bench/time-vs-error.sh [threads] [peers|case1]
#   (default 2 peers; peers about 5 minutes on 2 cores, case1 about 12)
source "$(dirname "$0")/common.sh"
threads="${1:-2}"
scene="${2:-peers}"
recorders='recorders=[{type: energy_csv, interval: 0.002}, {type: centre_of_gravity_csv, interval: 0.002}]'
if [ "$scene" = case1 ]; then
  lab_case1_state
  out=runs/bench/time-vs-error-case1
  rm -rf "$out"
  mkdir -p "$out"
  runs=(
    "dt=2.5e-6|--set time.dt=2.5e-6"   # the reference
    "dt=5.0e-6|--set time.dt=5.0e-6"
    "dt=1.0e-5 (scenario)|--set time.dt=1.0e-5"
    "dt=1.5e-5|--set time.dt=1.5e-5"
    "dt=2.0e-5|--set time.dt=2.0e-5"
    "dt=1.0e-5 sweep_and_prune|--set time.dt=1.0e-5 --set detector.type=sweep_and_prune"
  )
  for k in "${!runs[@]}"; do
    read -r -a options <<< "${runs[$k]#*|}"
    run_case1_from_steady "$out/run$k" "$threads" 0.2 --set "$recorders" "${options[@]}"
    echo "${runs[$k]%%|*}" > "$out/run$k/label"
  done
  start=$(cat "${CASE1_STATE%.h5}.time")
  end=$("$PY" -c "print(round($start + 0.2, 9))")
  "$PY" tools/bench/time_vs_error.py "$out" docs/img/time-vs-error-case1.png "$start" "$end" \
    "lab-mill case 1, $start-$end s from its steady state"
  exit 0
fi
settled_peers_state
out=runs/bench/time-vs-error
rm -rf "$out"
mkdir -p "$out"
advisor=3.0e-5
runs=(
  "dt=7.5e-6|--set time.dt=7.5e-6"   # the reference: first, every other run compares with it
  "dt=1.0e-5|--set time.dt=1.0e-5"
  "dt=1.5e-5|--set time.dt=1.5e-5"
  "dt=2.0e-5|--set time.dt=2.0e-5"
  "dt=3.0e-5 (advisor)|--set time.dt=$advisor"
  "dt=3.0e-5 skin r/8|--set time.dt=$advisor --set detector.skin=0.0009375"
  "dt=3.0e-5 skin r/2|--set time.dt=$advisor --set detector.skin=0.00375"
  "dt=3.0e-5 sweep_and_prune|--set time.dt=$advisor --set detector.type=sweep_and_prune"
)
for k in "${!runs[@]}"; do
  label="${runs[$k]%%|*}"
  read -r -a options <<< "${runs[$k]#*|}"
  run_from_settled "$out/run$k" "$threads" 0.8 --set "$recorders" "${options[@]}"
  echo "$label" > "$out/run$k/label"
done
"$PY" tools/bench/time_vs_error.py "$out" docs/img/time-vs-error.png
