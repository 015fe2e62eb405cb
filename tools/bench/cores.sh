#!/usr/bin/env bash
# How many cores' worth this machine's CPUs give, against how much millsim's threads get out of
# them: lab-mill case 1 from its steady state (2,000 steps, no recorders), in rounds of
#   alone       one one-thread run pinned to CPU 0, then one pinned to CPU 1;
#   together    two one-thread runs at once, pinned to CPUs 0 and 1 (independent jobs: no
#               sharing, no barriers - the most two threads can get out of this machine);
#   threads     one two-thread run on both CPUs.
# Prints each run, then medians: `together_sum / alone` is the machine's ceiling for a two-thread
# speed-up (2.0 on two full cores; less where the vCPUs share a core, caches or memory
# bandwidth, or are taken by other guests), `threads / alone` is millsim's. Both are also given
# against the faster CPU alone: where one vCPU runs slower than the other, equal thread shares
# wait for the slower one.
# Usage: [REPEATS=n] tools/bench/cores.sh   (default 3 rounds; a round takes about a minute)
source "$(dirname "$0")/common.sh"
lab_case1_state
out=$(mktemp -d)
rate() { "$PY" -c "import json; print(round(json.load(open('$1/summary.json'))['particle_steps_per_s']))"; }
for round in $(seq "${REPEATS:-3}"); do
  for cpu in 0 1; do
    LAUNCH=(taskset -c "$cpu")
    run_case1_from_steady "$out/alone$cpu" 1 0.02 --set recorders=[]
    echo "alone cpu$cpu $(rate "$out/alone$cpu")"
  done
  LAUNCH=(taskset -c 0)
  run_case1_from_steady "$out/together0" 1 0.02 --set recorders=[] &
  first=$!
  LAUNCH=(taskset -c 1)
  run_case1_from_steady "$out/together1" 1 0.02 --set recorders=[]
  wait "$first"
  echo "together $(rate "$out/together0") $(rate "$out/together1")"
  LAUNCH=(taskset -c 0,1)
  run_case1_from_steady "$out/threads" 2 0.02 --set recorders=[]
  echo "threads $(rate "$out/threads")"
done | tee "$out/runs.txt"
"$PY" - "$out/runs.txt" <<'SUMMARY'
import statistics, sys
alone, together, threads = {"cpu0": [], "cpu1": []}, [], []
for line in open(sys.argv[1]):
    words = line.split()
    if words[0] == "alone": alone[words[1]].append(float(words[2]))
    elif words[0] == "together": together.append(float(words[1]) + float(words[2]))
    elif words[0] == "threads": threads.append(float(words[1]))
a0, a1 = statistics.median(alone["cpu0"]), statistics.median(alone["cpu1"])
a, t, p = statistics.median(alone["cpu0"] + alone["cpu1"]), statistics.median(together), statistics.median(threads)
print(f"summary medians, particle-steps/s: one thread alone on cpu0 {a0:.3g}, on cpu1 {a1:.3g} (both {a:.3g}); "
      f"two one-thread jobs together {t:.3g} (sum); two threads {p:.3g}")
print(f"summary machine ceiling together/alone {t / a:.2f} (against the faster CPU {t / max(a0, a1):.2f}); "
      f"millsim two threads/alone {p / a:.2f} (against the faster CPU {p / max(a0, a1):.2f})")
SUMMARY
rm -rf "$out"
