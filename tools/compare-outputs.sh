#!/usr/bin/env bash
# Runs four reference jobs with one millsim build and compares their outputs with another build's,
# file by file: the check that a refactoring changed no result (docs/architecture.md).
#
#   tools/compare-outputs.sh run BIN OUT      # runs the jobs with millsim binary BIN into OUT/<job>
#   tools/compare-outputs.sh compare A B      # compares two such folders; exit 1 on any difference
#
# The jobs: the drum example, the lab mill's smoke case, one rotation of the 1D periodic industrial
# slice with its six wear models recording from half a rotation, and a one-step wear study on that
# slice with K calibrated on the 2383 and 7060 h profiles (1 + 1 rotations; about 6 min on 2 cores
# for all four). Every .h5 is compared with h5diff (installed by tools/install-deps.sh --compare),
# every .csv and .vtp with cmp; the other files with cmp once the jobs' own folder in them is written
# alike, and: summary.json and step.json without their wall times, memory and speed; run.yaml
# without the working folder; the resolved files without their first line (the path they were
# resolved from); report.md without its wall-time line; log files (wall times) and the plots'
# .png files (written only where matplotlib is installed) are left out.
set -euo pipefail
cd "$(dirname "$0")/.."

run_jobs() {
  local bin out
  bin="$(realpath "$1")"
  out="$(realpath -m "$2")"
  mkdir -p "$out"
  local slice=scenarios/industrial-wear/slice-1d-periodic.yaml
  local half_rotation=2.2255 rotation=4.451
  local wear_sets=()
  for i in 0 1 2 3 4 5; do wear_sets+=(--set "wear.$i.record_from=$half_rotation"); done
  "$bin" run scenarios/examples/drum.yaml -o "$out/drum" --threads 2 >"$out/drum.log" 2>&1
  "$bin" run scenarios/lab-mill/case1-smoke.yaml -o "$out/case1-smoke" --threads 2 >"$out/case1-smoke.log" 2>&1
  "$bin" run "$slice" -o "$out/slice" --threads 2 --set "time.end=$rotation" "${wear_sets[@]}" \
    >"$out/slice.log" 2>&1
  "$bin" run scenarios/industrial-wear/study-1d-4-steps.yaml -o "$out/study" --threads 2 \
    --set 'study.steps=[2383, 7060]' --set 'study.outputs=[7060]' \
    --set study.first_rotations=1 --set study.settle_rotations=0 --set study.record_rotations=1 \
    >"$out/study.log" 2>&1
  echo "compare-outputs: jobs written to $out"
}

# A file's text with its jobs folder written as OUT (paths in run.yaml, step.json, resolved files).
in_root() { sed "s|$2|OUT|g" "$1"; }

# A JSON file without the keys that measure the machine rather than the result.
json_without_timing() {
  in_root "$1" "$2" |
    sed -E 's/"(wall_s|particle_steps_per_s|peak_memory_mib|wall_time_s|working_dir)": [^,}]*,? ?//g; s/"phase_wall_s": \{[^}]*\},? ?//g'
}

# compare_file A B ROOT_A ROOT_B: whether the two files hold the same result.
compare_file() {
  local a="$1" b="$2" ra="$3" rb="$4" name
  name="$(basename "$a")"
  case "$name" in
    *.h5) h5diff -q "$a" "$b" >/dev/null 2>&1 ;;
    summary.json | step.json) cmp -s <(json_without_timing "$a" "$ra") <(json_without_timing "$b" "$rb") ;;
    run.yaml) cmp -s <(in_root "$a" "$ra" | grep -v '^working_dir:') <(in_root "$b" "$rb" | grep -v '^working_dir:') ;;
    scenario.resolved.yaml | study.resolved.yaml) cmp -s <(in_root "$a" "$ra" | tail -n +2) <(in_root "$b" "$rb" | tail -n +2) ;;
    report.md) cmp -s <(in_root "$a" "$ra" | grep -v 'of wall time together') <(in_root "$b" "$rb" | grep -v 'of wall time together') ;;
    *.csv | *.vtp) cmp -s "$a" "$b" ;;
    *) cmp -s <(in_root "$a" "$ra") <(in_root "$b" "$rb") ;;
  esac
}

compare_dirs() {
  local a="$1" b="$2" differ=0 same=0
  command -v h5diff >/dev/null || { echo "compare-outputs: h5diff missing (tools/install-deps.sh --compare)" >&2; exit 2; }
  while IFS= read -r rel; do
    if [ ! -e "$b/$rel" ]; then echo "only in $a: $rel"; differ=$((differ + 1)); continue; fi
    if compare_file "$a/$rel" "$b/$rel" "$(realpath "$a")" "$(realpath "$b")"; then same=$((same + 1)); else echo "differs: $rel"; differ=$((differ + 1)); fi
  done < <(cd "$a" && find . -type f ! -name '*.log' ! -name '*.png' | sed 's|^\./||' | sort)
  while IFS= read -r rel; do
    [ -e "$a/$rel" ] || { echo "only in $b: $rel"; differ=$((differ + 1)); }
  done < <(cd "$b" && find . -type f ! -name '*.log' ! -name '*.png' | sed 's|^\./||' | sort)
  echo "compare-outputs: $same files identical, $differ differ or are missing"
  [ "$differ" -eq 0 ]
}

case "${1:-}" in
  run) [ $# -eq 3 ] || { echo "usage: $0 run BIN OUT" >&2; exit 2; }; run_jobs "$2" "$3" ;;
  compare) [ $# -eq 3 ] || { echo "usage: $0 compare A B" >&2; exit 2; }; compare_dirs "$2" "$3" ;;
  *) sed -n 2,15p "$0" >&2; exit 2 ;;
esac
