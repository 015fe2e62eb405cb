#!/usr/bin/env bash
# Runs one libFuzzer target (docs/reliability.md#fuzzing) for SECONDS on its seeds
# (tests/fuzz/seeds.txt) and the corpus it grew before (BUILD/fuzz-corpus/TARGET), after rerunning
# every regression input (tests/fuzz/regressions/TARGET). Needs the checking build:
# tools/check-build.sh. Exits non-zero on a crash, a hang (an input over 30 s), a memory blow-up
# (over 2 GB), an exception other than millsim's input and numerical errors, or a sanitizer
# report, in millsim's code; the input is kept in BUILD/fuzz-findings/TARGET/. Findings whose
# report starts in a third-party library at a known fault (tests/fuzz/third-party.txt) are
# counted and kept apart, in BUILD/fuzz-findings/TARGET/third-party/.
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
replays=$build/fuzz-replays/$target
rm -rf "$findings.previous" "$replays" "$seeds"
[ -d "$findings" ] && mv "$findings" "$findings.previous"  # this run's findings only
mkdir -p "$corpus" "$findings" "$replays" "$seeds"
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
# their caches; LeakSanitizer still checks at the exit of every fuzzing process, and its reports
# fail the run (below).
limits=(-timeout=30 -rss_limit_mb=2048 -detect_leaks=0)
# The fuzzing processes' own reports: a sanitizer report in full in report.PID (libFuzzer's fork
# mode copies only a job log's ERROR: lines), and the folder each process wrote its inputs to
# (tests/fuzz/fuzz_support.hpp), left behind with the input of a process that crashed.
fork_reports=$build/fuzz-tmp/$target
rm -rf "$fork_reports" && mkdir -p "$fork_reports/replays"
export TMPDIR=$fork_reports/replays  # what replays that crash leave behind
regressions=tests/fuzz/regressions/$target
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  "$binary" "${limits[@]}" "$regressions"/* > "$replays/regressions.log" 2>&1 ||
    { tail -40 "$replays/regressions.log"; echo "fuzz $target: a regression input fails again" >&2; exit 1; }
fi

# The finding's origin: "millsim", or the third-party library and the reference of
# tests/fuzz/third-party.txt that sets it apart.
origin_of() {
  local kind=$1 replay=$2 library
  case $kind in timeout-*|oom-*|leak-*) echo millsim; return ;; esac
  library=$(awk -v repo="$PWD" -f tools/fuzz_origin.awk "$replay")
  [ "$library" = millsim ] && { echo millsim; return; }
  # millsim's own buffers go to HDF5 through these: a fault under them may be millsim's
  grep -qE "^    #[0-9]+ 0x[0-9a-f]+ in H5(A|D)read " "$replay" && { echo millsim; return; }
  while read -r listed pattern reference; do
    if [ "$listed" = "$library" ] && grep -qE "^    #[0-9]+ 0x[0-9a-f]+ in ($pattern) " "$replay"; then
      echo "$library ($reference)"
      return
    fi
  done < <(grep -v '^#' tests/fuzz/third-party.txt)
  echo millsim
}

# The fuzzing processes' folders that hold FINDING's bytes in one of their files.
folders_holding() {
  local folder
  for folder in "$fork_reports"/millsim-fuzz-*; do
    [ -d "$folder" ] || continue
    if [ -n "$(find "$folder" -type f -exec cmp -s {} "$1" \; -print -quit)" ]; then echo "$folder"; fi
  done
  return 0
}

# Where a finding that ran clean on replay started, by the reports of the fuzzing processes that
# crashed on its bytes (every folder holding them: the start-up merge and a job may both have):
# the third-party origin only when each such process left a report of its own (one folder per
# process id: a reused id would mix two processes) and each report places it at a listed fault,
# else "millsim (...)". Collects those reports in REPORTS.
fork_origin_of() {
  local name=$1 finding=$2 reports=$3 folder pid origin="" this
  local -a same_pid
  : > "$reports"
  while IFS= read -r folder; do
    pid=${folder##*/millsim-fuzz-} pid=${pid%%-*}
    same_pid=("$fork_reports/millsim-fuzz-$pid-"*)
    if [ ${#same_pid[@]} -ne 1 ] || [ ! -f "$fork_reports/report.$pid" ]; then
      echo "millsim (not reproduced on replay; process $pid left no report of its own)"
      return 0
    fi
    cat "$fork_reports/report.$pid" >> "$reports"
    this=$(origin_of "$name" "$fork_reports/report.$pid")
    if [ "${this%% *}" = millsim ]; then
      echo "millsim (by its fuzzing process's report; not reproduced on replay)"
      return 0
    fi
    origin=$this
  done < <(folders_holding "$finding")
  if [ -z "$origin" ]; then
    echo "millsim (not reproduced on replay, no fuzzing process's folder holds it)"
  else
    echo "$origin (by its fuzzing process's report; not reproduced on replay)"
  fi
}

log=$build/fuzz-$target.log
# Fork mode goes on after a finding, so that one crash inside a third-party parser does not end
# the search; each finding is then replayed and placed (origin_of). libFuzzer's own exit code is
# the last job's, so it is not used: the run is good when libFuzzer ended its search normally.
TMPDIR=$fork_reports ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$fork_reports/report" \
  UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$fork_reports/report" \
  "$binary" "${limits[@]}" -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 -fork=1 \
  -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -max_total_time="$seconds" "$@" "$corpus" "$seeds" > "$log" 2>&1 || true
runs=$(grep -o '^#[0-9]*:' "$log" | tail -1 | tr -d '#:' || true)
failed=0 third_party=() placed_by_fork=0
if ! grep -q '^INFO: exiting:' "$log"; then
  tail -30 "$log"
  echo "fuzz $target: libFuzzer did not end its search normally (log $log)" >&2
  failed=1
fi
if grep -qs 'ERROR: LeakSanitizer' "$log" "$fork_reports"/report.*; then
  grep -hs -A12 'ERROR: LeakSanitizer' "$log" "$fork_reports"/report.* | head -30 >&2 || true
  echo "fuzz $target: a fuzzing process leaked memory (log $log)" >&2
  failed=$((failed + 1))
fi
for finding in "$findings"/*; do
  [ -f "$finding" ] || continue
  name=$(basename "$finding")
  replay=$replays/$name.log
  report=$replay
  if "$binary" "${limits[@]}" "$finding" > "$replay" 2>&1; then
    # A fault whose report depends on the heap as earlier inputs left it (a read through a
    # damaged offset lands in a redzone or in live memory) is placed by the report of the process
    # it crashed.
    report=$replays/$name.fuzzing-process.log
    origin=$(fork_origin_of "$name" "$finding" "$report")
  else
    origin=$(origin_of "$name" "$replay")
  fi
  if [ "${origin%% *}" = millsim ]; then
    failed=$((failed + 1))
    echo "fuzz $target: finding in millsim's code: $finding, $origin (report: $report)" >&2
    grep -E '^(==[0-9]+==ERROR|SUMMARY|millsim fuzz:)|^    #[0-9]+ .* in millsim|runtime error' "$report" | head -8 >&2 || true
  else
    mkdir -p "$findings/third-party" && mv "$finding" "$findings/third-party/"
    third_party+=("${origin%% *}")
    case $origin in *"not reproduced on replay"*) placed_by_fork=$((placed_by_fork + 1)) ;; esac
  fi
done
summary="fuzz $target: ${runs:-?} executions in $seconds s"
if [ ${#third_party[@]} -gt 0 ]; then
  summary+=", ${#third_party[@]} inside third-party code ($(printf '%s\n' "${third_party[@]}" | sort | uniq -c |
    awk '{printf "%s%s x%s", (NR > 1 ? ", " : ""), $2, $1}'); tests/fuzz/third-party.txt"
  [ $placed_by_fork -gt 0 ] && summary+="; $placed_by_fork of them placed by their fuzzing process's report"
  summary+=")"
fi
if [ $failed -gt 0 ]; then
  echo "$summary: FAILED, $failed in millsim's code (log $log)" >&2
  exit 1
fi
echo "$summary, none in millsim's code (corpus $(ls "$corpus" | wc -l) inputs)"
