#!/usr/bin/env bash
# ThreadSanitizer on the threaded code paths (docs/reliability.md#threadsanitizer): clang with
# -fsanitize=thread on every target, plugins included, in ./build-tsan, linked to LLVM's libomp;
# its Archer tool (OMPT) tells ThreadSanitizer about OpenMP's barriers, reductions and task
# ends, which it cannot see in an uninstrumented libomp. Then runs, with 2 threads, scenes big
# enough to take every parallel loop (the thresholds are 4096 spheres and 2048 contacts,
# parallel_contacts in contacts.hpp; 256 spheres whose facets are listed again at once): each detector, each contact law, sphere-facet contacts, the energy ledger, wear
# models, a liner mesh's enclosure check, periodic images. Any report ends the run that raised it
# and fails the script, as does a run Archer did not start in; the logs of a failed check are kept.
# Not in CI (another full build): run it after changing a parallel loop.
#   tools/tsan-check.sh [--build-only] [--no-archer]
set -euo pipefail
cd "$(dirname "$0")/.."
build_only=0 archer=1
for arg in "$@"; do
  case $arg in
    --build-only) build_only=1 ;;
    --no-archer) archer=0 ;;  # to see what ThreadSanitizer reports without it (docs say what)
    *) echo "tsan-check: unknown option $arg" >&2; exit 2 ;;
  esac
done
tools/install-deps.sh --checks
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DMILLSIM_SANITIZE=thread -DMILLSIM_BUILD_TESTS=OFF
cmake --build build-tsan -j"$(nproc)" --target millsim_runtime
[ $build_only -eq 1 ] && exit 0

archer_lib=/usr/lib/llvm-14/lib/libarcher.so
unset MILLSIM_PLUGIN_PATH  # only this build's plugins
if [ $archer -eq 1 ]; then
  [ -f $archer_lib ] || { echo "tsan-check: $archer_lib missing (libomp-14-dev)" >&2; exit 1; }
  export OMP_TOOL_LIBRARIES=$archer_lib ARCHER_OPTIONS="verbose=1"
else
  unset OMP_TOOL_LIBRARIES ARCHER_OPTIONS
fi
# ignore_noninstrumented_modules: libomp's own locks are not instrumented (Archer asks for it)
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 history_size=4 ignore_noninstrumented_modules=1"
export OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive
out=$(mktemp -d /tmp/millsim-tsan.XXXXXX)
cli=build-tsan/bin/millsim
failed=0
check() {  # check NAME SCENARIO [--set ...]: one run with 2 threads
  local name=$1 scenario=$2; shift 2
  local start=$SECONDS rc=0 log=$out/$name.log
  "$cli" run "$scenario" -q --threads 2 -o "$out/$name" "$@" >"$log" 2>&1 || rc=$?
  if [ $archer -eq 1 ] && ! grep -q "Archer detected OpenMP application with TSan" "$log"; then
    if [ $rc -eq 0 ]; then rc=1; fi
    echo "tsan-check: $name: Archer did not start (no 'Archer detected' line): not a valid check" >>"$log"
  fi
  if [ $rc -eq 0 ] && ! grep -q ThreadSanitizer "$log"; then
    echo "tsan-check: $name: no report ($((SECONDS - start)) s; $(grep -o '"contacts_mean": [0-9.]*' "$out/$name/summary.json"))"
  else
    failed=1
    echo "tsan-check: $name: FAILED (exit $rc), its log $log:"
    head -c 20000 "$log"
  fi
}
# 11,000 overlapping balls, the outer ones overlapping the shell's facets: about 25,000 contacts
# (sphere-sphere and sphere-facet) every step, over every contact-list threshold; the energy
# ledger and two wear models on
big_drum=(scenarios/examples/packed-drum.yaml --set 'bodies.0.high=[0.2, 0.06, 0.1]' --set bodies.0.count=11000
  --set bodies.0.cylinder_radius=0.1999 --set 'recorders=[{type: energy_csv, interval: 0.0005}]')
hertz_mindlin='contact={type: hertz_mindlin, youngs_modulus: 6.527e7, poisson_ratio: 0.3, restitution: 0.8, mu: 0.75}'
check drum-grid-linear-wear "${big_drum[@]}" --set 'wear=[{type: archard}, {type: sliding_energy}]'
check drum-sweep-and-prune-linear "${big_drum[@]}" --set detector.type=sweep_and_prune
check drum-grid-hertz-mindlin "${big_drum[@]}" --set "$hertz_mindlin"
# the enclosure check of 19,054 balls in a turning liner mesh (they reach the liner later)
check lab-smoke-liner scenarios/lab-mill/case1-smoke.yaml --set time.end=0.002
# 5,187 balls in a slice periodic along its axis: detection through the periodic images
check slice-1d-periodic scenarios/industrial-wear/slice-1d-periodic.yaml --set time.end=0.02 --set 'wear=[]'
# the same slice tumbling, from the end of a full run where there is one (tools/bench/common.sh's
# slice state): about 5,000 contacts, spheres' facets listed again a few at a time, wear models
slice_state=runs/slice-1d-periodic/final_state.h5
if [ -f $slice_state ]; then
  check slice-1d-tumbling scenarios/industrial-wear/slice-1d-periodic.yaml --set initial_state.file=$slice_state \
    --set time.end=22.266 --set 'recorders=[{type: energy_csv, interval: 0.001}]'
else
  echo "tsan-check: slice-1d-tumbling skipped: no $slice_state (tools/bench/slices.sh makes it)"
fi
[ $failed -eq 0 ] && rm -rf "$out"
exit $failed
