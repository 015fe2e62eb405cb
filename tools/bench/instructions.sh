#!/usr/bin/env bash
# Counts instructions (valgrind's callgrind: repeatable on a shared machine, unlike wall time)
# on one thread, and prints the total and the functions that cost most. Compare two builds by
# running it on each (MILLSIM=other/bin/millsim). Valgrind 3.19 cannot run AVX-512 code, which the
# default build (MILLSIM_ARCH=native) has on such a CPU: by default this runs build-callgrind/, an
# AVX2 build (MILLSIM_ARCH=x86-64-v3) made here on first use (a few minutes).
#   tools/bench/instructions.sh [scenario] [steps]: 200 steps of scenarios/examples/packed-drum.yaml
#     (or the scenario given) from its start, without recorders;
#   tools/bench/instructions.sh case1 [steps]: 200 steps of lab-mill case 1 from its steady state
#     (tools/bench/common.sh makes it once), with its recorders, as a full run has them.
set -euo pipefail
cd "$(dirname "$0")/../.."
scenario="${1:-scenarios/examples/packed-drum.yaml}"
steps="${2:-200}"
MILLSIM_RUN="${MILLSIM:-build-callgrind/bin/millsim}"
if [ -z "${MILLSIM:-}" ]; then
  cmake -S . -B build-callgrind -DCMAKE_BUILD_TYPE=Release -DMILLSIM_ARCH=x86-64-v3 -DMILLSIM_BUILD_TESTS=OFF > /dev/null
  cmake --build build-callgrind -j"$(nproc)" > /dev/null
fi
out=$(mktemp -d)
callgrind=(valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out")
if [ "$scenario" = case1 ]; then
  source tools/bench/common.sh
  lab_case1_state
  MILLSIM="$MILLSIM_RUN" LAUNCH=("${callgrind[@]}")
  run_case1_from_steady "$out/run" 1 "$("$PY" -c "print($steps * 1e-5)")" 2>&1
else
  "${callgrind[@]}" "$MILLSIM_RUN" run "$scenario" -q -o "$out/run" --set recorders=[] \
    --set "time.end=$(awk -v n="$steps" 'BEGIN { print n * 1e-5 }')" --set time.dt=1e-5 --threads 1 2>&1
fi | grep -E "Collected" | sed 's/.*Collected : /instructions: /'
callgrind_annotate "$out/callgrind.out" 2>/dev/null | grep -E "^ *[0-9,]+ \(" | head -12
rm -rf "$out"
