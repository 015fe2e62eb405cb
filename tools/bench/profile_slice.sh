#!/usr/bin/env bash
# Where a step spends its time: `perf record` over 4,000 steps (0.2 s) of the industrial 1D
# periodic slice from the final state of a full run (runs/slice-1d-periodic, made first if
# missing), no recorders, without wear models - or, with SCENE=peers, over 2,000 steps of the
# peers' drum from its settled state; THREADS threads (default 1: with 2, libgomp's share is the
# threads' waiting). Prints the functions above 0.5 %, libraries named (libgomp has no symbols).
# Needs Debian's linux-perf (perf) and permission to profile (root, or kernel.perf_event_paranoid <= 1).
# Usage: [SCENE=peers] [THREADS=n] tools/bench/profile_slice.sh
source "$(dirname "$0")/common.sh"
out=$(mktemp -d)
threads=${THREADS:-1}
if [ "${SCENE:-slice}" = peers ]; then
  settled_peers_state
  run=("$MILLSIM" run "$PEERS" -q -o "$out/run" --threads "$threads" --set "initial_state.file=$SETTLED"
    --set time.end=0.62 --set recorders=[] --set output.final_state=false)
else
  slice_state 0.2
  run=("$MILLSIM" run "$SLICE" -q -o "$out/run" --threads "$threads" --set "initial_state.file=$STATE"
    --set "time.end=$SLICE_END" --set recorders=[] --set wear=[] --set output.final_state=false)
fi
perf record -q -o "$out/perf.data" "${run[@]}" > /dev/null 2>&1
perf report -i "$out/perf.data" --no-children --stdio --sort dso,symbol 2> /dev/null |
  awk '/^ +[0-9]+\.[0-9]+%/ && $1 + 0 >= 0.5 {share = $1; dso = $2; sub(/.*\[[.k]\] /, ""); sub(/ +- +- *$/, ""); print share, dso, $0}'
rm -rf "$out"
