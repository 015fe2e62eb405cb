#!/usr/bin/env bash
# Time per step against the number of balls, 1e3 to 1e5, in a turning drum whose size grows with
# the charge (radius ~ n^(1/3), length = radius, 40 % filling, 10 mm balls packed at 1.99 r, so that
# every size starts with about three contacts per ball) over 1,000 steps at dt = 1e-5 s: shows whether the cost is O(n). Prints one JSON line per size and
# the cost per ball-step relative to the smallest drum.
# Usage: tools/bench/scaling.sh [threads]   (default 1)
source "$(dirname "$0")/common.sh"
threads="${1:-1}"
out=$(mktemp -d)
first=""
for n in 1000 3000 10000 30000 100000; do
  # lattice volume per ball (2.1 r)^3; the charge fills 40 % of the drum's volume pi R^2 R
  R=$(awk -v n="$n" 'BEGIN { r = 0.005; printf "%.4f", ((n * (1.99 * r) ^ 3) / (0.4 * 3.14159265)) ^ (1 / 3) + 3 * r }')
  cat > "$out/drum$n.yaml" <<YAML
scenario: scaling-$n
materials: {steel: {density: 7640}}
time: {dt: 1.0e-5, end: 0.01}
bodies:
  - {type: lattice, material: steel, radius: 0.005, low: [-$R, -$(awk -v R="$R" 'BEGIN { print R / 2 }'), -$R],
     high: [$R, $(awk -v R="$R" 'BEGIN { print R / 2 }'), $R], cylinder_radius: $R, spacing: 0.00995, count: $n}
  - {type: mesh, name: shell, material: steel, cylinder: {radius: $R, length: $R, segments: 96, rows: 4},
     motion: {axis: [0, 1, 0], rpm: -30}}
  - {type: plane, material: steel, point: [0, -$(awk -v R="$R" 'BEGIN { print R / 2 }'), 0], normal: [0, 1, 0]}
  - {type: plane, material: steel, point: [0, $(awk -v R="$R" 'BEGIN { print R / 2 }'), 0], normal: [0, -1, 0]}
contact: {type: linear_spring_slider_damper, kn: 1.0e5, restitution: 0.5, mu: 0.5}
YAML
  "$MILLSIM" run "$out/drum$n.yaml" -q -o "$out/run$n" --threads "$threads" --set output.final_state=false
  line=$("$PY" - "$out/run$n/summary.json" "$first" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
per_ball = s["wall_s"] / s["steps"] / s["balls"] * 1e9
first = float(sys.argv[2]) if sys.argv[2] else per_ball
print(json.dumps({"bench": "scaling", "balls": s["balls"], "threads": s["threads"], "steps": s["steps"],
                  "s_per_step": round(s["wall_s"] / s["steps"], 6), "ns_per_ball_step": round(per_ball, 1),
                  "relative_to_smallest": round(per_ball / first, 2), "contacts_per_ball": round(s["contacts_mean"] / s["balls"], 3),
                  "ns_per_ball_or_contact_step": round(s["wall_s"] / s["steps"] / (s["balls"] + s["contacts_mean"]) * 1e9, 1)}))
PY
)
  echo "$line"
  [ -n "$first" ] || first=$(echo "$line" | sed 's/.*"ns_per_ball_step": \([0-9.]*\).*/\1/')
done
rm -rf "$out"
