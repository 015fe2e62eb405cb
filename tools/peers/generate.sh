#!/usr/bin/env bash
# Writes the peers' drum liner (liner.stl) and jittered balls (balls_jitter.data) for
# scenarios/examples/peers-drum.yaml. Idempotent; the files are generated, never committed.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-$here/../../scenarios/examples/peers-data}"
mkdir -p "$out"
if [ ! -f "$out/liner.stl" ]; then python3 "$here/make_mesh.py" "$out" > /dev/null; fi
if [ ! -f "$out/balls_jitter.data" ]; then
  python3 "$here/make_balls.py" "$out/balls_jitter.data" --jitter 0.0003 --seed 1 > /dev/null
fi
echo "peers scene files in $out"
