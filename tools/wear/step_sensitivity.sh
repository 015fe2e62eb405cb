#!/bin/sh
# Step-size sensitivity and the first interval's K (docs/wear-study.md#step-size-sensitivity):
# runs scenarios/industrial-wear/study-1d-2k.yaml and study-1d-k-first-interval.yaml after
# study-1d-4-steps.yaml (runs/study-1d-4-steps must be complete), reusing its step-1 DEM run (the
# same scenario, overrides and liner: the same run), and prints the RMS between the 2K profile at
# 2383 + d h and the K profile at 2383 + 2d h.
# Usage: tools/wear/step_sensitivity.sh [THREADS]
set -e
cd "$(dirname "$0")/../.."
threads=${1:-2}
base=runs/study-1d-4-steps
[ -f "$base/steps/1_2383h/step.json" ] || { echo "run study-1d-4-steps first: build/bin/millsim run scenarios/industrial-wear/study-1d-4-steps.yaml"; exit 2; }
for study in study-1d-2k study-1d-k-first-interval; do
  mkdir -p "runs/$study/steps/1_2383h"
  [ -d "runs/$study/steps/1_2383h/run" ] || cp -r "$base/steps/1_2383h/run" "runs/$study/steps/1_2383h/run"
  # a study that stops (e.g. 2K folds the lifter's top within a step) still leaves its profiles so far
  build/bin/millsim run "scenarios/industrial-wear/$study.yaml" --threads "$threads" -o "runs/$study" || echo "($study stopped: its profiles so far are compared)"
done
/usr/bin/python3 tools/wear/step_sensitivity.py "$base" runs/study-1d-2k
build/bin/millsim report runs/study-1d-k-first-interval | grep 'profile at'

