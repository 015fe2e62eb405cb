#!/usr/bin/env bash
# Runs the dense bed of scenarios/examples/dense-bed.yaml at multiples of docs/physics.md#time-integration-and-time-step-rules's stability
# bound 0.22 sqrt(m/k) and prints, per multiple, the exit status and the steps run.
# Usage: tools/bench/stability-limit.sh [multiples...]   (default: 0.9 1 2 2.5 3 4)
set -euo pipefail
cd "$(dirname "$0")/../.."
millsim=build/bin/millsim
bound=$(awk 'BEGIN { m = 4 / 3 * 3.141592653589793 * 7640 * 0.0075^3; print 0.22 * sqrt(m / 1e5) }')
out=$(mktemp -d)
echo "factor,dt_s,exit_code,steps,status"
for f in "${@:-0.9 1 2 2.5 3 4}"; do
  for factor in $f; do
    dt=$(awk -v f="$factor" -v b="$bound" 'BEGIN { printf "%.6e", f * b }')
    set +e
    "$millsim" run scenarios/examples/dense-bed.yaml -q -o "$out/$factor" --set time.dt="$dt" --set recorders=[] 2>/dev/null
    code=$?
    set -e
    steps=$(grep -o '"steps": [0-9]*' "$out/$factor/summary.json" | grep -o '[0-9]*$')
    status=$(grep -o '"status": "[a-z_]*"' "$out/$factor/summary.json" | cut -d'"' -f4)
    echo "$factor,$dt,$code,$steps,$status"
  done
done
