# Shared by the benchmarks (sourced): the peers' drum files and its settled state.
# The settled state (60,000 steps from the jittered start, 0.6 s) is made once and kept in
# runs/bench/peers-settled.h5; delete it to make it again (after a physics change).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
MILLSIM=build/bin/millsim
PEERS=scenarios/examples/peers-drum.yaml
SETTLED=runs/bench/peers-settled.h5
PY=/usr/bin/python3  # Debian's, with matplotlib (tools/install-deps.sh --docs)

[ -x "$MILLSIM" ] || { echo "build first: tools/build.sh" >&2; exit 1; }
tools/peers/generate.sh > /dev/null

settled_peers_state() {
  if [ -f "$SETTLED" ]; then return; fi
  echo "bench: settling the peers' drum for 0.6 s (60,000 steps, once) -> $SETTLED" >&2
  "$MILLSIM" run "$PEERS" -q -o runs/bench/settle --set time.end=0.6 --set recorders=[] --threads "${SETTLE_THREADS:-2}"
  mkdir -p "$(dirname "$SETTLED")"
  mv runs/bench/settle/final_state.h5 "$SETTLED"
}

# Runs the peers' drum from the settled state: run_from_settled OUT THREADS END [--set ...]
run_from_settled() {
  local out="$1" threads="$2" end="$3"
  shift 3
  "$MILLSIM" run "$PEERS" -q -o "$out" --threads "$threads" --set "initial_state.file=$SETTLED" \
    --set "time.end=$end" --set output.final_state=false "$@"
}
