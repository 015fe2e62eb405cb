#!/usr/bin/env bash
# The wear study's time against error (docs/performance.md#the-wear-studys-time-against-error): the
# 1D periodic study (scenarios/industrial-wear/study-1d-4-steps.yaml, calibration included) with one
# setting changed at a time from the shipped one (3 recorded rotations per step after 1 of
# settling, dt = 5e-5 s, 4 steps, 35 segments x 3 rows), then combinations, against a reference
# study (12 steps, 6 recorded rotations, dt from the advisor's 0.5 % budget) run twice with two
# lattice seeds for its own noise. Each variant is a study folder in runs/bench/wear-tve/<name>;
# a rerun skips finished variants and goes on with an unfinished one from its finished steps
# (and its step in progress from its checkpoint). Wall time per variant: the sum of the
# invocations' times, in <name>/wall_s. THREADS (default 2) sets the threads per run: results are
# the same bytes at any count, so the references, whose time is not compared, may run side by
# side on one thread each (`THREADS=1 ... run reference-seed1 & THREADS=1 ... run reference-seed2`:
# two threads give the slice 1.52x one thread (docs/performance.md), so two one-thread runs side
# by side should use the cores better); a variant whose time is compared runs alone on 2.
#
#   tools/bench/wear-time-vs-error.sh run [NAME...]    # runs the named variants (all when none), in order
#   tools/bench/wear-time-vs-error.sh report           # the table and the plot from what has run
#   tools/bench/wear-time-vs-error.sh list             # the variants and their settings
#
# The report (tools/bench/wear_time_vs_error.py) writes docs/wear-study/time-vs-error.md and
# docs/img/wear-time-vs-error.png. A 4-step variant takes 15-25 min on 2 cores, a reference
# about 3 h.
source "$(dirname "$0")/common.sh"
out=runs/bench/wear-tve
study=scenarios/industrial-wear/study-1d-4-steps.yaml
steps8='[2383, 7060, 12120, 17000, 22000, 27000, 32000, 37000, 41541]'
steps12='[2383, 4700, 7060, 9600, 12120, 14400, 16680, 20000, 23669, 28000, 33034, 37000, 41541]'
reference="--set 'study.steps=$steps12' --set study.record_rotations=6"
reference_dt='"time.dt=auto", "time.energy_budget=0.005"'

# name|overrides, quoted for the shell (the `study.set` list, when given, replaces the study's
# own: the shipped study has none)
variants=(
  "reference-seed1|$reference --set 'study.set=[$reference_dt]'"
  "reference-seed2|$reference --set 'study.set=[$reference_dt, \"bodies.0.charge.seed=2\"]'"
  "shipped|"
  "record-1|--set study.record_rotations=1"
  "record-2|--set study.record_rotations=2"
  "record-6|--set study.record_rotations=6"
  "settle-0.5|--set study.settle_rotations=0.5"
  "dt-advisor-1pct|--set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.01\"]'"
  "dt-advisor-2pct|--set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\"]'"
  "dt-7.5e-5|--set 'study.set=[\"time.dt=7.5e-5\"]'"
  "steps-8|--set 'study.steps=$steps8'"
  "steps-12|--set 'study.steps=$steps12'"
  "rows-1|--set 'study.set=[\"bodies.0.liner.rows=1\"]'"
  # the shipped setting's own noise: the same study on another lattice seed
  "shipped-seed2|--set 'study.set=[\"bodies.0.charge.seed=2\"]'"
  # combinations of the promising axes
  "record-2-dt-7.5e-5|--set study.record_rotations=2 --set 'study.set=[\"time.dt=7.5e-5\"]'"
  "record-2-dt-advisor-2pct|--set study.record_rotations=2 --set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\"]'"
  "record-1-seed2|--set study.record_rotations=1 --set 'study.set=[\"bodies.0.charge.seed=2\"]'"
  "settle-0.5-dt-advisor-2pct|--set study.settle_rotations=0.5 --set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\"]'"
  "settle-0.5-dt-7.5e-5|--set study.settle_rotations=0.5 --set 'study.set=[\"time.dt=7.5e-5\"]'"
  "record-2-dt-advisor-2pct-seed2|--set study.record_rotations=2 --set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\", \"bodies.0.charge.seed=2\"]'"
  "steps-8-record-2-dt-advisor-2pct|--set 'study.steps=$steps8' --set study.record_rotations=2 --set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\"]'"
  "settle-0.5-record-2-dt-advisor-2pct|--set study.settle_rotations=0.5 --set study.record_rotations=2 --set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\"]'"
  # timing twins: the same settings run again next to each other (the machine's speed drifts
  # 20-40 % an hour, so only times from one sitting compare); their results are byte-identical
  # to the first runs'
  "shipped-retime|"
  "record-2-dt-advisor-2pct-retime|--set study.record_rotations=2 --set 'study.set=[\"time.dt=auto\", \"time.energy_budget=0.02\"]'"
)

settings_of() {
  local name="$1" v
  for v in "${variants[@]}"; do
    if [ "${v%%|*}" = "$name" ]; then echo "${v#*|}"; return 0; fi
  done
  echo "wear-time-vs-error: no variant '$name' (list: $0 list)" >&2
  exit 2
}

run_variant() {
  local name="$1" dir="$out/$1" settings start end
  settings="$(settings_of "$name")"
  if [ -f "$dir/report.md" ] && [ -f "$dir/wall_s" ]; then
    echo "wear-time-vs-error: $name: done before ($(cat "$dir/wall_s") s)"
    return 0
  fi
  mkdir -p "$dir"
  echo "$settings" > "$dir/settings"
  echo "wear-time-vs-error: $name: $settings"
  start=$(date +%s.%N)
  eval "\"$MILLSIM\" run \"$study\" -o \"$dir\" --threads ${THREADS:-2} $settings" >> "$dir.log" 2>&1 || {
    echo "wear-time-vs-error: $name failed (log: $dir.log)" >&2
    add_wall "$dir" "$start"
    return 1
  }
  add_wall "$dir" "$start"
  [ "${THREADS:-2}" = 2 ] || touch "$dir/wall_not_comparable"
  echo "wear-time-vs-error: $name: $(cat "$dir/wall_s") s"
}

# Adds this invocation's time to the variant's wall time (an interrupted variant goes on later).
add_wall() {
  local dir="$1" start="$2" before=0
  [ -f "$dir/wall_s.partial" ] && before=$(cat "$dir/wall_s.partial")
  local total
  total=$("$PY" -c "import time; print(round($before + time.time() - $start, 1))")
  if [ -f "$dir/report.md" ]; then echo "$total" > "$dir/wall_s"; rm -f "$dir/wall_s.partial"
  else echo "$total" > "$dir/wall_s.partial"; fi
}

case "${1:-}" in
  run)
    shift
    names=("$@")
    if [ ${#names[@]} -eq 0 ]; then for v in "${variants[@]}"; do names+=("${v%%|*}"); done; fi
    mkdir -p "$out"
    for name in "${names[@]}"; do run_variant "$name" || true; done
    ;;
  report)
    "$PY" tools/bench/wear_time_vs_error.py "$out" "$MILLSIM" docs/wear-study/time-vs-error.md docs/img/wear-time-vs-error.png
    ;;
  list)
    for v in "${variants[@]}"; do printf '%-18s %s\n' "${v%%|*}" "${v#*|}"; done
    ;;
  *) sed -n 2,19p "$0" >&2; exit 2 ;;
esac
