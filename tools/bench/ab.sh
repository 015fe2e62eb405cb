#!/usr/bin/env bash
# A/B comparison of two builds on the peers' drum from its settled state: 2,000 steps
# (0.60-0.62 s) without recorders, the builds run alternately (so that the shared machine's
# load changes hit both alike), twice each per thread count. Prints one line per run.
# Usage: tools/bench/ab.sh BASELINE_BUILD_DIR [CANDIDATE_BUILD_DIR=build] [threads...]
#   e.g. git worktree add /tmp/base HEAD~1 && cmake -S /tmp/base -B /tmp/base/build && cmake --build /tmp/base/build
#        tools/bench/ab.sh /tmp/base/build build 1
source "$(dirname "$0")/common.sh"
settled_peers_state
baseline="$1"
candidate="${2:-build}"
shift $(( $# >= 2 ? 2 : 1 ))
out=$(mktemp -d)
for repeat in 1 2; do
  for threads in ${@:-1 2}; do
    for build in "$baseline" "$candidate"; do
      "$build/bin/millsim" run "$PEERS" -q -o "$out/run" --threads "$threads" --set "initial_state.file=$SETTLED" \
        --set time.end=0.62 --set recorders=[] --set output.final_state=false
      echo "threads $threads  $build  $("$PY" -c "import json; print(round(json.load(open('$out/run/summary.json'))['particle_steps_per_s']))") particle-steps/s"
    done
  done
done
rm -rf "$out"
