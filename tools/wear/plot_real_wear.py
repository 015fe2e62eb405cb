#!/usr/bin/python3
"""The real height-loss rate along the plate for one or more intervals, from the CSVs `millsim
real-wear` writes, with the earlier profile of the first beneath (docs/wear.md#real-wear-from-measured-profiles).

Usage: /usr/bin/python3 tools/wear/plot_real_wear.py OUT.png REAL.csv[:LABEL] [REAL.csv[:LABEL] ...]
Needs Debian's python3-matplotlib (tools/install-deps.sh).
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return [float(r["x_nominal_mm"]) for r in rows], [float(r["rate_m_s"]) for r in rows]


def main():
    out, inputs = Path(sys.argv[1]), sys.argv[2:]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for item in inputs:
        path, _, label = item.partition(":")
        x, rate = read(path)
        # m/s is awkward to read: mm per 1,000 operating hours
        ax.plot(x, [r * 3.6e9 for r in rate], "o-", ms=3, label=label or Path(path).stem)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(xlabel="position along the plate, x (mm; the mill turns from -x to +x at the bottom)",
           ylabel="real height-loss rate (mm per 1000 h)", title="real wear rate from the measured profiles")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
