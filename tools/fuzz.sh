#!/usr/bin/env bash
# Runs one libFuzzer target (docs/reliability.md#fuzzing) for SECONDS on its seeds
# (tests/fuzz/seeds.txt) and the corpus it grew before (BUILD/fuzz-corpus/TARGET), after rerunning
# every regression input (tests/fuzz/regressions/TARGET). Needs the checking build:
# tools/check-build.sh. Exits non-zero on a crash, a hang (an input over 30 s), a memory blow-up
# (over 2 GB), an exception other than millsim's input and numerical errors, or a sanitizer
# report, in millsim's code; the input is kept in BUILD/fuzz-findings/TARGET/. Findings whose
# report starts in a third-party library (tools/fuzz_origin.awk) are counted and kept apart.
# Extra arguments go to libFuzzer (e.g. -seed=1 for a repeatable run).
#   tools/fuzz.sh fuzz_scenario 60
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  echo "usage: tools/fuzz.sh TARGET SECONDS [libFuzzer options]; targets: $(ls "${MILLSIM_CHECK_BUILD:-build-check}/fuzz" 2>/dev/null | tr '\n' ' ')" >&2
  exit 2
fi
target=$1 seconds=$2
shift 2
build=${MILLSIM_CHECK_BUILD:-build-check}
binary=$build/fuzz/$target
if [ ! -x "$binary" ]; then
  echo "fuzz: $binary not built: run tools/check-build.sh first (or set MILLSIM_CHECK_BUILD)" >&2
  exit 2
fi
corpus=$build/fuzz-corpus/$target findings=$build/fuzz-findings/$target seeds=$build/fuzz-seeds/$target
mkdir -p "$corpus" "$findings"
rm -rf "$seeds" && mkdir -p "$seeds"
grep -v '^#' tests/fuzz/seeds.txt | while read -r name path; do
  if [ "$name" = "$target" ]; then
    if [ -d "$path" ]; then cp "$path"/* "$seeds"/; else cp "$path" "$seeds"/; fi
  fi
done
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
# -detect_leaks=0: libFuzzer's own check after each input also counts what HDF5 and VTK keep in
# their caches; LeakSanitizer still checks at the exit of every fuzzing process and test.
options=(-timeout=30 -rss_limit_mb=2048 -max_len=65536 -detect_leaks=0 -artifact_prefix="$findings/" -print_final_stats=1)
regressions=tests/fuzz/regressions/$target
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  "$binary" "${options[@]}" "$regressions"/* > "$build/fuzz-$target-regressions.log" 2>&1 ||
    { tail -40 "$build/fuzz-$target-regressions.log"; echo "fuzz $target: a regression input fails again" >&2; exit 1; }
fi
log=$build/fuzz-$target.log
# Fork mode goes on after a finding, so that one crash inside a third-party parser does not end
# the search; each finding is then replayed and placed by the first frame of its report.
status=0
"$binary" "${options[@]}" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -max_total_time="$seconds" "$@" \
  "$corpus" "$seeds" > "$log" 2>&1 || status=$?
runs=$(grep -o '^#[0-9]*:' "$log" | tail -1 | tr -d '#:')
failed=0 third_party=()
for finding in "$findings"/crash-* "$findings"/leak-* "$findings"/timeout-* "$findings"/oom-*; do
  [ -e "$finding" ] || continue
  replay=$finding.log
  ("$binary" "${options[@]}" "$finding" > "$replay" 2>&1) 2>/dev/null || true
  origin=$(awk -v repo="$PWD" -f tools/fuzz_origin.awk "$replay")
  if [ "$origin" = millsim ]; then
    failed=$((failed + 1))
    echo "fuzz $target: finding in millsim's code: $finding (replay: $replay)" >&2
    grep -E '^(==[0-9]+==ERROR|SUMMARY|millsim fuzz:)|^    #[0-9]+ .* in millsim' "$replay" | head -8 >&2 || true
  else
    mkdir -p "$findings/third-party" && mv "$finding" "$replay" "$findings/third-party/"
    third_party+=("$origin")
  fi
done
summary="fuzz $target: ${runs:-?} executions in $seconds s"
if [ ${#third_party[@]} -gt 0 ]; then
  summary+=", ${#third_party[@]} inside third-party code ($(printf '%s\n' "${third_party[@]}" | sort | uniq -c | \
    awk '{printf "%s%s x%s", (NR > 1 ? ", " : ""), $2, $1}'); $findings/third-party/, docs/reliability.md#fuzzing)"
fi
if [ $failed -gt 0 ] || [ $status -ne 0 ]; then
  [ $status -ne 0 ] && tail -30 "$log"
  echo "$summary: FAILED, $failed in millsim's code (libFuzzer exit $status; log $log)" >&2
  exit 1
fi
echo "$summary, none in millsim's code (corpus $(ls "$corpus" | wc -l) inputs)"
