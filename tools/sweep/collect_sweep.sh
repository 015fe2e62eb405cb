#!/bin/sh
# Copies a finished sweep's report, index and plots into docs/sweeps/ (the committed results,
# docs/sweeps.md#shipped-sweeps): <name>.md (its report.md, image links adjusted), <name>.csv (its
# sweep.csv), <name>_sweep.png, <name>_shares.png, <name>_contours.png.
# Usage: tools/sweep/collect_sweep.sh runs/case1-e-mu [...]
set -e
cd "$(dirname "$0")/../.."
mkdir -p docs/sweeps
for dir in "$@"; do
  name=$(basename "$dir")
  build/bin/millsim report "$dir" > /dev/null
  sed -e "s|](sweep.png)|](${name}_sweep.png)|" -e "s|](shares.png)|](${name}_shares.png)|" \
    -e "s|](contours.png)|](${name}_contours.png)|" "$dir/report.md" > "docs/sweeps/$name.md"
  cp "$dir/sweep.csv" "docs/sweeps/$name.csv"
  for p in sweep shares contours; do  # a plot the sweep could not draw (no numeric swept value, no density) loses its link
    if [ -f "$dir/$p.png" ]; then cp "$dir/$p.png" "docs/sweeps/${name}_$p.png"
    else sed -i "/](${name}_$p.png)/d" "docs/sweeps/$name.md"; fi
  done
  echo "collected $dir into docs/sweeps/"
done
