#!/usr/bin/env bash
# The checking build (docs/reliability.md): clang with AddressSanitizer and
# UndefinedBehaviorSanitizer on every target, plugins included, and the libFuzzer targets, in
# ./build-check. Then, unless --build-only: the unit and physics tests under the sanitizers, and
# every fuzz target for FUZZ_SECONDS (default 60), as many at a time as there are cores, each
# started from seed 1 (fork mode spreads its jobs over time, so runs differ). CI runs it.
#   tools/check-build.sh [--build-only] [--fuzz-seconds N]
set -euo pipefail
cd "$(dirname "$0")/.."
build_only=0 fuzz_seconds=60
while [ $# -gt 0 ]; do
  case $1 in
    --build-only) build_only=1 ;;
    --fuzz-seconds) fuzz_seconds=$2; shift ;;
    *) echo "check-build: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
tools/install-deps.sh --checks
cmake -S . -B build-check -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DMILLSIM_SANITIZE=address,undefined -DMILLSIM_FUZZ=ON
cmake --build build-check -j"$(nproc)" --target millsim_unit_tests millsim_physics_tests fuzz_targets
[ $build_only -eq 1 ] && exit 0

# A sanitizer report ends the test that raised it (halt_on_error, abort_on_error): ctest fails it.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_WAIT_POLICY=passive
(cd build-check && ctest --output-on-failure -j"$(nproc)" -L 'unit|physics')

targets=$(ls build-check/fuzz)
[ -n "$targets" ] || { echo "check-build: no fuzz target was built" >&2; exit 1; }
echo "$targets" | xargs -P "$(nproc)" -I{} tools/fuzz.sh {} "$fuzz_seconds" -seed=1
