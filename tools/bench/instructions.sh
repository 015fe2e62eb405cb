#!/usr/bin/env bash
# Counts instructions (valgrind's callgrind: repeatable on a shared machine, unlike wall time)
# for 200 steps of scenarios/examples/packed-drum.yaml on one thread, and prints the total and
# the functions that cost most. Compare two builds by running it on each.
# Usage: tools/bench/instructions.sh [scenario] [steps]
set -euo pipefail
cd "$(dirname "$0")/../.."
scenario="${1:-scenarios/examples/packed-drum.yaml}"
steps="${2:-200}"
out=$(mktemp -d)
valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out" build/bin/millsim run "$scenario" -q \
  -o "$out/run" --set recorders=[] --set "time.end=$(awk -v n="$steps" 'BEGIN { print n * 1e-5 }')" \
  --set time.dt=1e-5 --threads 1 2>&1 | grep -E "Collected" | sed 's/.*Collected : /instructions: /'
callgrind_annotate "$out/callgrind.out" 2>/dev/null | grep -E "^ *[0-9,]+ \(" | head -12
