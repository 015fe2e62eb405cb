#!/usr/bin/env bash
# Regenerates the validation plots of docs/physics.md from the physics tests' own data.
# Needs a build (tools/build.sh) and python3-matplotlib (tools/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
data=$(mktemp -d)
MILLSIM_PHYSICS_DATA="$data" build/bin/millsim_physics_tests > /dev/null
/usr/bin/python3 tools/plot_physics.py "$data" docs/img
cp "$data"/case1_convergence.csv "$data"/restitution_*.csv docs/img/
echo "data in $data (the small tables are copied to docs/img/)"
