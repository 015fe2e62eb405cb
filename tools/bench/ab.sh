#!/usr/bin/env bash
# A/B comparison of two builds on the peers' drum from its settled state (2,000 steps,
# 0.60-0.62 s), with SCENE=case1 on lab-mill case 1 from its steady state (2,000 steps), or with
# SCENE=slice / slice2d on the industrial 1D / 2D periodic slice from the 1D slice's final state
# (2,000 steps, its six wear models on; the 1D run is made first if missing, about 7 minutes), without
# recorders, the builds run alternately (so that the shared machine's load changes hit both
# alike), REPEATS times each per thread count (default 2). Prints one line per run, then per
# build and thread count the best and the median (the best is the least disturbed by other load).
# PIN=cpus runs every run under `taskset -c cpus` (e.g. PIN=1 for one-thread runs on one vCPU:
# steadier than letting the scheduler move the thread).
# SETS="key=value ..." adds those --set overrides to every run (e.g. the slice before its wear
# models record: SETS="wear.0.record_from=22.35 ... wear.5.record_from=22.35").
# Usage: [SCENE=case1|slice|slice2d] [REPEATS=n] [PIN=cpus] [SETS=...] tools/bench/ab.sh BASELINE_BUILD_DIR [CANDIDATE_BUILD_DIR=build] [threads...]
#   e.g. git worktree add /tmp/base HEAD~1 && cmake -S /tmp/base -B /tmp/base/build && cmake --build /tmp/base/build
#        tools/bench/ab.sh /tmp/base/build build 1
source "$(dirname "$0")/common.sh"
case "${SCENE:-peers}" in
  case1) lab_case1_state ;;
  slice | slice2d) slice_state 0 ;;
  peers) settled_peers_state ;;
  *) echo "ab.sh: SCENE must be peers, case1, slice or slice2d, not '$SCENE'" >&2; exit 2 ;;
esac
baseline="$1"
candidate="${2:-build}"
shift $(( $# >= 2 ? 2 : 1 ))
out=$(mktemp -d)
extra=()
for assignment in ${SETS:-}; do extra+=(--set "$assignment"); done
for repeat in $(seq "${REPEATS:-2}"); do
  for threads in ${@:-1 2}; do
    for build in "$baseline" "$candidate"; do
      MILLSIM="$build/bin/millsim"  # the runners of common.sh run this build
      LAUNCH=(${PIN:+taskset -c "$PIN"})
      case "${SCENE:-peers}" in
        case1) run_case1_from_steady "$out/run" "$threads" 0.02 --set recorders=[] "${extra[@]}" ;;
        slice) run_slice_from_state "$out/run" "$threads" 0.1 "$SLICE" "${extra[@]}" ;;
        slice2d) run_slice_from_state "$out/run" "$threads" 0.1 scenarios/industrial-wear/slice-2d-periodic.yaml "${extra[@]}" ;;
        *) run_from_settled "$out/run" "$threads" 0.62 --set recorders=[] "${extra[@]}" ;;
      esac
      echo "threads $threads  $build  $("$PY" -c "import json; print(round(json.load(open('$out/run/summary.json'))['particle_steps_per_s']))") particle-steps/s"
    done
  done
done | tee "$out/runs.txt"
"$PY" - "$out/runs.txt" <<'SUMMARY'
import collections, statistics, sys
rates = collections.defaultdict(list)
for line in open(sys.argv[1]):
    _, threads, build, rate, _ = line.split()
    rates[(threads, build)].append(float(rate))
for (threads, build), r in rates.items():
    print(f"summary threads {threads}  {build}  best {max(r):.3g}  median {statistics.median(r):.3g}  ({len(r)} runs)")
SUMMARY
rm -rf "$out"
