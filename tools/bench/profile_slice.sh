#!/usr/bin/env bash
# Where the industrial 1D periodic slice spends its time (docs/wear.md#wall-time): `perf record`
# over 4,000 steps (0.2 s) from the final state of a full run (runs/slice-1d-periodic, made first
# if missing), one thread, no recorders, without wear models; prints the functions above 0.5 %.
# Needs Debian's linux-perf (perf) and permission to profile (root, or kernel.perf_event_paranoid <= 1).
# Usage: tools/bench/profile_slice.sh
source "$(dirname "$0")/common.sh"
slice_state 0.2
out=$(mktemp -d)
perf record -q -o "$out/perf.data" "$MILLSIM" run "$SLICE" -q -o "$out/run" --threads 1 --set "initial_state.file=$STATE" \
  --set "time.end=$SLICE_END" --set recorders=[] --set wear=[] --set output.final_state=false > /dev/null 2>&1
perf report -i "$out/perf.data" --no-children --stdio 2> /dev/null |
  awk '/^ +[0-9]+\.[0-9]+%/ && $1 + 0 >= 0.5 {share = $1; sub(/.*\[[.k]\] /, ""); print share, $0}'
