#!/usr/bin/env bash
# Variants per hour of the local sweep pool (docs/sweeps.md#local-pool): the same sweep of
# VARIANTS variants of the lab smoke scene (case1-smoke, 19,054 balls, 0.15 s each, mu varied) run
# with -j 2 --threads 1 and with -j 1 --threads 2, alternately REPEATS times (default 2), each time
# from scratch. Prints one line per sweep and the median variants per hour of each setting.
# Usage: [VARIANTS=4] [REPEATS=2] tools/bench/sweep_pool.sh [BUILD_DIR=build]
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
values=$(python3 -c "n=${VARIANTS:-4}; print(', '.join(str(round(0.25 + 0.5 * k / max(1, n - 1), 4)) for k in range(n)))")
cat > "$out/sweep.yaml" <<EOF
study:
  type: sweep
  name: pool-bench
  base: $PWD/scenarios/lab-mill/case1-smoke.yaml
  set: ["recorders=[{type: energy_csv, interval: 0.01}]"]
  grid: {contact.mu: [$values]}
EOF
declare -A rates
for repeat in $(seq "${REPEATS:-2}"); do
  for setting in "2 1" "1 2"; do
    read -r jobs threads <<<"$setting"
    rm -rf "$out/run"
    start=$(date +%s.%N)
    OMP_WAIT_POLICY=passive "$build/bin/millsim" run "$out/sweep.yaml" -o "$out/run" -j "$jobs" --threads "$threads" -q
    end=$(date +%s.%N)
    rate=$(python3 -c "print(round(${VARIANTS:-4} * 3600 / ($end - $start), 1))")
    rates["$setting"]+="$rate "
    echo "repeat $repeat: -j $jobs --threads $threads: $(python3 -c "print(round($end - $start, 1))") s for ${VARIANTS:-4} variants, $rate variants/h"
  done
done
for setting in "2 1" "1 2"; do
  read -r jobs threads <<<"$setting"
  echo "-j $jobs --threads $threads: median $(python3 -c "import statistics; print(round(statistics.median([${rates[$setting]// /,}0][:-1]), 1))") variants/h"
done
