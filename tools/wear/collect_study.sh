#!/bin/sh
# Copies a finished study's report, profiles and plots into docs/wear-study/ (the committed
# results, docs/wear-study.md#shipped-studies): <name>.md (its report.md), <name>_<h>h.csv (its
# profiles/profile_<h>h.csv), <name>_calibration.csv, <name>_*.png.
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
  done
  cp "$dir/study.csv" "docs/wear-study/${name}_summary.csv"
  [ -f "$dir/calibration.csv" ] && cp "$dir/calibration.csv" "docs/wear-study/${name}_calibration.csv"
  for p in "$dir"/*.png; do cp "$p" "docs/wear-study/${name}_$(basename "$p")"; done
  echo "collected $dir into docs/wear-study/"
done
