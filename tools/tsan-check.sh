#!/usr/bin/env bash
# ThreadSanitizer on the threaded code paths (docs/reliability.md#threadsanitizer): clang with
# -fsanitize=thread on every target, plugins included, in ./build-tsan, linked to LLVM's libomp;
# its Archer tool (OMPT) tells ThreadSanitizer about OpenMP's barriers, reductions and task
# ends, which it cannot see in an uninstrumented libomp. Then runs, with 2 threads, scenes big
# enough to take every parallel loop (the thresholds are 4096 spheres or contacts, 8192 for the
# contact list): each detector, each contact law, a turning liner mesh and its enclosure check,
# periodic images. Any report ends the run that raised it and fails the script.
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
if [ $archer -eq 1 ]; then
  [ -f $archer_lib ] || { echo "tsan-check: $archer_lib missing (libomp-14-dev)" >&2; exit 1; }
  export OMP_TOOL_LIBRARIES=$archer_lib ARCHER_OPTIONS="verbose=1"
fi
# ignore_noninstrumented_modules: libomp's own locks are not instrumented (Archer asks for it)
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 history_size=4 ignore_noninstrumented_modules=1"
export OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive
out=$(mktemp -d /tmp/millsim-tsan.XXXXXX)
trap 'rm -rf "$out"' EXIT
cli=build-tsan/bin/millsim
failed=0
check() {  # check NAME SCENARIO [--set ...]: one run with 2 threads; its log kept on failure
  local name=$1 scenario=$2; shift 2
  local start=$SECONDS rc=0
  "$cli" run "$scenario" -q --threads 2 -o "$out/$name" "$@" >"$out/$name.log" 2>&1 || rc=$?
  if [ $rc -eq 0 ] && ! grep -q ThreadSanitizer "$out/$name.log"; then
    echo "tsan-check: $name: no report ($((SECONDS - start)) s)"
  else
    failed=1
    echo "tsan-check: $name: FAILED (exit $rc), its log:"
    head -c 20000 "$out/$name.log"
  fi
}
# 11,000 overlapping balls: 15,371 contacts from the first step, over every contact-list threshold
big_drum=(scenarios/examples/packed-drum.yaml --set 'bodies.0.high=[0.2, 0.06, 0.1]' --set bodies.0.count=11000)
hertz_mindlin='contact={type: hertz_mindlin, youngs_modulus: 6.527e7, poisson_ratio: 0.3, restitution: 0.8, mu: 0.75}'
check drum-grid-linear "${big_drum[@]}"
check drum-sweep-and-prune-linear "${big_drum[@]}" --set detector.type=sweep_and_prune
check drum-grid-hertz-mindlin "${big_drum[@]}" --set "$hertz_mindlin"
# a turning liner mesh of 19,054 balls: its enclosure check and the sphere-facet paths
check lab-smoke-liner scenarios/lab-mill/case1-smoke.yaml --set time.end=0.002
# periodic images in the detector, 5,187 balls (the wear models, serial, see no contact this early)
check slice-1d-periodic scenarios/industrial-wear/slice-1d-periodic.yaml --set time.end=0.02 \
  --set 'wear=[]'
exit $failed
