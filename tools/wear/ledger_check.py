#!/usr/bin/python3
"""Normal damping and sliding wear summed over the liner against the energy ledger's ball-liner
dissipation over the same window (docs/wear.md#wear-against-the-energy-ledger-on-the-liner).

Reads RUN/energy.csv (energy_csv with its mesh_*_J columns) and RUN/wear/master_plate.csv
(`millsim wear RUN`); FROM is the models' record_from in seconds. The wear totals are
sum over master facets of value_per_area_mean x area x facets (the plates' facets are copies).
Usage: /usr/bin/python3 tools/wear/ledger_check.py RUN FROM
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path


def main():
    run, start = Path(sys.argv[1]), float(sys.argv[2])
    with open(run / "energy.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    first = min(rows, key=lambda r: abs(float(r["time_s"]) - start))
    last = rows[-1]
    totals = defaultdict(float)
    with open(run / "wear" / "master_plate.csv") as f:
        for r in csv.DictReader(f):
            totals[r["model"]] += float(r["value_per_area_mean"]) * float(r["area_m2"]) * int(r["facets"])
    print(f"window {float(first['time_s']):.4f}-{float(last['time_s']):.4f} s")
    for model, column in (("normal_damping_energy", "mesh_normal_J"), ("sliding_energy", "mesh_sliding_J")):
        ledger = float(last[column]) - float(first[column])
        print(f"{model:24s} wear {totals[model]:12.1f} J  ledger {column} {ledger:12.1f} J  "
              f"ratio {totals[model] / ledger:.5f}")


if __name__ == "__main__":
    main()
