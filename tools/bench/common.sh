# Shared by the benchmarks (sourced): the peers' drum files and its settled state.
# The settled state (60,000 steps from the jittered start, 0.6 s) is made once and kept in
# runs/bench/peers-settled.h5; delete it to make it again (after a physics change).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
MILLSIM=${MILLSIM:-build/bin/millsim}  # another build: MILLSIM=/path/to/build/bin/millsim
LAUNCH=()  # a command the runners below put before millsim (instructions.sh: valgrind)
PEERS=scenarios/examples/peers-drum.yaml
SETTLED=runs/bench/peers-settled.h5
PY=/usr/bin/python3  # Debian's, with matplotlib (tools/install-deps.sh)

[ -x "$MILLSIM" ] || { echo "build first: tools/build.sh" >&2; exit 1; }
tools/peers/generate.sh > /dev/null

settled_peers_state() {
  if [ -f "$SETTLED" ]; then return; fi
  echo "bench: settling the peers' drum for 0.6 s (60,000 steps, once) -> $SETTLED" >&2
  "$MILLSIM" run "$PEERS" -q -o runs/bench/settle --set time.end=0.6 --set recorders=[] --threads "${SETTLE_THREADS:-2}"
  mkdir -p "$(dirname "$SETTLED")"
  mv runs/bench/settle/final_state.h5 "$SETTLED"
}

# Runs the peers' drum from the settled state: run_from_settled OUT THREADS END [--set ...]
run_from_settled() {
  local out="$1" threads="$2" end="$3"
  shift 3
  "${LAUNCH[@]}" "$MILLSIM" run "$PEERS" -q -o "$out" --threads "$threads" --set "initial_state.file=$SETTLED" \
    --set "time.end=$end" --set output.final_state=false "$@"
}

# Lab-mill case 1 in its pseudo-steady state (the lab-mill issue's benchmark scene): the final
# state of a full run (runs/lab-mill/case1, tools/lab-mill/study.sh) when there is one on case 1's
# liner, else case 1 run once to 2.5 s (about 15 minutes on 2 cores) -> runs/bench/case1-steady.h5,
# with its time in case1-steady.time and its liner profile in case1-steady.liner (a state made on
# another liner, such as the first Perfecto stand-in's, is made again: its balls would stand in
# the new liner's plates).
CASE1=scenarios/lab-mill/case1.yaml
CASE1_STATE=runs/bench/case1-steady.h5
liner_of() { "$PY" tools/lab-mill/liner_name.py "$1"; }  # the profile the scenario's mill names
lab_case1_state() {
  local liner
  liner="$(liner_of "$CASE1")"
  if [ -f "$CASE1_STATE" ] && [ -f "${CASE1_STATE%.h5}.time" ] && [ "$(cat "${CASE1_STATE%.h5}.liner" 2>/dev/null)" = "$liner" ]; then
    return
  fi
  mkdir -p "$(dirname "$CASE1_STATE")"
  if [ -f runs/lab-mill/case1/final_state.h5 ] && [ "$(liner_of runs/lab-mill/case1/scenario.resolved.yaml)" = "$liner" ]; then
    cp runs/lab-mill/case1/final_state.h5 "$CASE1_STATE"
    "$PY" -c "import json; print(json.load(open('runs/lab-mill/case1/summary.json'))['simulated_s'])" \
      > "${CASE1_STATE%.h5}.time"
    echo "$liner" > "${CASE1_STATE%.h5}.liner"
    return
  fi
  echo "bench: running lab-mill case 1 to its steady state at 2.5 s (once) -> $CASE1_STATE" >&2
  "$MILLSIM" run "$CASE1" -q -o runs/bench/case1-settle --set time.end=2.5 --set recorders=[] \
    --threads "${SETTLE_THREADS:-2}"
  mv runs/bench/case1-settle/final_state.h5 "$CASE1_STATE"
  echo 2.5 > "${CASE1_STATE%.h5}.time"
  echo "$liner" > "${CASE1_STATE%.h5}.liner"
}

# Runs case 1 from its steady state for DURATION seconds: run_case1_from_steady OUT THREADS DURATION [--set ...]
run_case1_from_steady() {
  local out="$1" threads="$2" duration="$3"
  shift 3
  local start end
  start=$(cat "${CASE1_STATE%.h5}.time")
  end=$("$PY" -c "print(round($start + $duration, 9))")
  "${LAUNCH[@]}" "$MILLSIM" run "$CASE1" -q -o "$out" --threads "$threads" --set "initial_state.file=$CASE1_STATE" \
    --set "time.end=$end" --set output.final_state=false "$@"
}

# The industrial 1D periodic slice at the end of a full run (runs/slice-1d-periodic, made once if
# missing: about 9 minutes on 2 cores): sets SLICE, STATE and SLICE_END (SECONDS after the state).
SLICE=scenarios/industrial-wear/slice-1d-periodic.yaml
STATE=runs/slice-1d-periodic/final_state.h5
slice_state() {
  if [ ! -f "$STATE" ]; then
    echo "bench: running $SLICE once (2 + 3 rotations) -> $STATE" >&2
    "$MILLSIM" run "$SLICE" -q -o runs/slice-1d-periodic --threads 2
  fi
  local start
  start=$("$PY" -c "import json; print(json.load(open('runs/slice-1d-periodic/summary.json'))['simulated_s'])")
  SLICE_END=$("$PY" -c "print($start + $1)")
}

# Runs a slice scenario (default the 1D periodic one) from the 1D slice's final state (slice_state
# first) for DURATION seconds, its recorders off, its wear models on:
# run_slice_from_state OUT THREADS DURATION [SCENARIO [--set ...]]. Another mesh (the 2D slices)
# starts its facet contacts afresh: the state's contact history is of the 1D mesh's facets (and so do
# the 1D runs and the wear sums, so that both start alike).
run_slice_from_state() {
  local out="$1" threads="$2" duration="$3" scenario="${4:-$SLICE}"
  shift $(( $# >= 4 ? 4 : 3 ))
  local start end
  start=$("$PY" -c "import json; print(json.load(open('runs/slice-1d-periodic/summary.json'))['simulated_s'])")
  end=$("$PY" -c "print(round($start + $duration, 9))")
  "${LAUNCH[@]}" "$MILLSIM" run "$scenario" -q -o "$out" --threads "$threads" --set "initial_state.file=$STATE" \
    --set initial_state.contact_history=drop --set initial_state.plugin_state=drop --set "time.end=$end" --set recorders=[] --set output.final_state=false "$@"
}
