#!/usr/bin/env python3
"""Plots of a sweep's index (docs/sweeps.md): sweep.png, each figure against each swept value, one
line per value of the other swept keys, with standard errors as error bars; contours.png, the
density-limit contours of every variant overlaid (each variant's report/limit_contour_xz.csv).

    tools/sweep/plot_sweep.py runs/<sweep>      (millsim run / millsim report call it)
"""
import csv
import math
import os
import sys

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {
    "drive_W": "drive power (W)",
    "dissipation_W": "dissipation (W)",
    "normal_W": "normal damping (W)",
    "tangential_W": "tangential damping (W)",
    "sliding_W": "sliding (W)",
    "clamp_W": "clamp loss (W)",
    "clamp_share_pct": "clamp share (%)",
    "normal_share_pct": "normal damping share (%)",
    "tangential_share_pct": "tangential damping share (%)",
    "sliding_share_pct": "sliding share (%)",
    "artificial_pct": "artificial power (%)",
    "shoulder_deg": "shoulder (deg)",
    "toe_deg": "toe (deg)",
    "min_height_mm": "lowest point (mm)",
    "worn_volume_m3": "worn volume per plate (m^3)",
    "profile_rms_mm": "last profile RMS error (mm)",
}


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return math.nan
    return value


def read_index(folder):
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        columns = next(csv.reader(f))
    keys = columns[4:columns.index("drive_W")]  # name, status, exit_code, wall_s, the swept keys, the figures
    return rows, keys


def set_values(folder):
    """Each variant's own values (what it sets), by name: lines are grouped by these, not by values
    the base derives per variant (time.dt: auto)."""
    with open(os.path.join(folder, "sweep_info.yaml")) as f:
        info = yaml.safe_load(f)
    return {v["name"]: {k: str(x) for k, x in (v.get("values") or {}).items()} for v in info["variants"]}


def figure_against(ax, rows, key, figure, others, own):
    groups = {}
    for r in rows:
        if r["status"] != "ok" or math.isnan(number(r.get(figure))) or math.isnan(number(r[key])):
            continue
        mine = own.get(r["name"], {})
        label = ", ".join(f"{o}={mine[o]}" for o in others if o in mine)
        groups.setdefault(label, []).append((number(r[key]), number(r[figure]), number(r.get(figure + "_err"))))
    for label, points in sorted(groups.items()):
        points.sort()
        x = [p[0] for p in points]
        y = [p[1] for p in points]
        err = [0.0 if math.isnan(p[2]) else p[2] for p in points]
        ax.errorbar(x, y, yerr=err, marker="o", capsize=3, label=label or None)
    ax.set_xlabel(key)
    ax.set_ylabel(LABELS[figure])
    if any(groups):
        ax.legend(fontsize=6)


def plot_figures(folder, rows, keys):
    own = set_values(folder)
    ok = [r for r in rows if r["status"] == "ok"]
    wear = [c for c in (rows[0].keys() if rows else []) if c.startswith("wear_") and not c.endswith("_err")]
    for c in wear:
        LABELS.setdefault(c, c[len("wear_"):-len("_W_m2")] + " (W/m^2)")
    figures = [f for f in LABELS if any(not math.isnan(number(r.get(f))) for r in ok)]
    numeric = [k for k in keys if len({number(r[k]) for r in ok if not math.isnan(number(r[k]))}) > 1]
    if not figures or not numeric:
        print("plot_sweep: no numeric swept value or figure to plot")
        return
    fig, axes = plt.subplots(len(figures), len(numeric), figsize=(4.2 * len(numeric), 3.0 * len(figures)), squeeze=False)
    for j, key in enumerate(numeric):
        others = [k for k in keys if k != key]
        for i, figure in enumerate(figures):
            figure_against(axes[i][j], rows, key, figure, others, own)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "sweep.png"), dpi=110)
    print("wrote", os.path.join(folder, "sweep.png"))


def plot_contours(folder, rows):
    fig, ax = plt.subplots(figsize=(6, 6))
    drawn = 0
    for r in rows:
        path = os.path.join(folder, "variants", r["name"], "report", "limit_contour_xz.csv")
        if r["status"] != "ok" or not os.path.exists(path):
            continue
        with open(path) as f:
            lines = [line for line in f if not line.startswith("#")]
        segments = list(csv.DictReader(lines))
        colour = f"C{drawn % 10}"
        for k, s in enumerate(segments):
            values = [number(v) for v in s.values()]
            ax.plot(values[0:4:2], values[1:4:2], color=colour, lw=0.8, label=r["name"] if k == 0 else None)
        drawn += 1
    if not drawn:
        plt.close(fig)
        return
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title("density-limit contours")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "contours.png"), dpi=110)
    print("wrote", os.path.join(folder, "contours.png"))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    rows, keys = read_index(folder)
    plot_figures(folder, rows, keys)
    plot_contours(folder, rows)


if __name__ == "__main__":
    main()
