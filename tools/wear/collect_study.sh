#!/bin/sh
# Copies a finished study's report, profiles and plots into docs/wear-study/ (the committed
# results, docs/wear-study.md#shipped-studies): <name>.md (its report.md), <name>_<h>h.csv (its
# profiles/profile_<h>h.csv; with a band also <name>_<h>h_band.csv, its profiles/band_<h>h.csv:
# x_mm, z at K -, K and K +), <name>_calibration.csv, <name>_wear_constant_band.yaml, <name>_*.png.
# Usage: tools/wear/collect_study.sh runs/study-1d-4-steps [...]
set -e
cd "$(dirname "$0")/../.."
mkdir -p docs/wear-study
for dir in "$@"; do
  name=$(basename "$dir")
  build/bin/millsim report "$dir" > /dev/null
  sed "s|](profiles.png)|](${name}_profiles.png)|" "$dir/report.md" > "docs/wear-study/$name.md"
  for f in "$dir"/profiles/profile_*h.csv; do
    h=$(basename "$f" .csv | sed 's/^profile_//')
    cp "$f" "docs/wear-study/${name}_$h.csv"
    band="$dir/profiles/band_$h.csv"
    if [ -f "$band" ]; then cp "$band" "docs/wear-study/${name}_${h}_band.csv"; fi
  done
  cp "$dir/study.csv" "docs/wear-study/${name}_summary.csv"
  if [ -f "$dir/calibration.csv" ]; then cp "$dir/calibration.csv" "docs/wear-study/${name}_calibration.csv"; fi
  if [ -f "$dir/wear_constant_band.yaml" ]; then cp "$dir/wear_constant_band.yaml" "docs/wear-study/${name}_wear_constant_band.yaml"; fi
  for p in "$dir"/*.png; do cp "$p" "docs/wear-study/${name}_$(basename "$p")"; done
  echo "collected $dir into docs/wear-study/"
done
