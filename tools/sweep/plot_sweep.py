#!/usr/bin/env python3
"""Plots of a sweep's index (docs/sweeps.md#the-report), each figure a page a person reads at a glance:

- sweep.png: each figure of merit once, against the grid's main axis (the numeric swept key with
  the most values), one line per value of the other swept keys, standard errors as error bars,
  one legend beside the panels;
- shares.png: the dissipation shares (normal, tangential, sliding, clamp) as stacked bars per
  variant;
- contours.png: the density-limit contours of every variant overlaid (each variant's
  report/limit_contour_xz.csv), legend beside the axes.

    tools/sweep/plot_sweep.py runs/<sweep>      (millsim run / millsim report call it)
"""
import csv
import math
import os
import re
import sys

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

# the figures of merit, in the panels' order (the dissipation terms in W are the shares' bars)
MERIT = {
    "drive_W": "drive power (W)",
    "artificial_pct": "artificial power (%)",
    "shoulder_deg": "shoulder (deg)",
    "toe_deg": "toe (deg)",
    "min_height_mm": "lowest point (mm)",
    "worn_volume_m3": "worn volume per plate (m^3)",
    "profile_rms_mm": "last profile RMS error (mm)",
}
SHARES = [("normal_share_pct", "normal damping"), ("tangential_share_pct", "tangential damping"),
          ("sliding_share_pct", "sliding"), ("clamp_share_pct", "clamp loss")]
COLUMNS_PER_ROW = 3


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_index(folder):
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        columns = next(csv.reader(f))
    keys = columns[4:columns.index("drive_W")]  # name, status, exit_code, wall_s, the swept keys, the figures
    return rows, keys, columns


def sweep_info(folder, rows, keys):
    """sweep_info.yaml; for a sweep.csv alone (a results page's copy), each variant's swept values."""
    path = os.path.join(folder, "sweep_info.yaml")
    if os.path.exists(path):
        with open(path) as f:
            return yaml.safe_load(f)
    return {"name": os.path.basename(os.path.normpath(folder)),
            "variants": [{"name": r["name"], "values": {k: r[k] for k in keys}} for r in rows]}


def set_values(info):
    """Each variant's own values (what it sets), by name: lines are grouped by these, not by values
    the base derives per variant (time.dt: auto)."""
    return {v["name"]: {k: str(x) for k, x in (v.get("values") or {}).items()} for v in info["variants"]}


def wear_labels(folder, columns):
    """A label per wear column, with the unit sweep_units.csv gives (W/m^2 for an energy)."""
    units = {}
    path = os.path.join(folder, "sweep_units.csv")
    if os.path.exists(path):
        with open(path, newline="") as f:
            units = {r["column"]: r["unit"] for r in csv.DictReader(f)}
    labels = {}
    for c in columns:
        if c.startswith("wear_") and not c.endswith("_err"):
            unit = units.get(c, "W/m^2")
            # the column's suffix as millsim writes it (wear_units.hpp: unit_slug of the value unit)
            value_unit = "W_m2" if unit == "W/m^2" else slug(unit[:-len("/(m^2 s)")]) + "_per_m2_s"
            name = c[len("wear_"):]
            if name.endswith("_" + value_unit):
                name = name[:-len(value_unit) - 1]
            labels[c] = f"{name} rate ({unit})"
    return labels


def slug(unit):
    """A unit as a column-name part: letters and digits kept, anything else one '_'."""
    return re.sub(r"[^A-Za-z0-9]+", "_", unit).strip("_") or "1"


def groups_of(rows, key, others, own):
    """The line each ok variant belongs to (its own values of the other keys), in sorted order."""
    labels = set()
    for r in rows:
        if r["status"] == "ok" and not math.isnan(number(r[key])):
            mine = own.get(r["name"], {})
            labels.add(", ".join(f"{o}={mine[o]}" for o in others if o in mine))
    return sorted(labels)


def main_axis(rows, keys):
    """The numeric swept key with the most distinct values (the first such in the grid's order)."""
    best, most = None, 1
    for k in keys:
        values = {number(r[k]) for r in rows if r["status"] == "ok" and not math.isnan(number(r[k]))}
        if len(values) > most:
            best, most = k, len(values)
    return best


def figure_against(ax, rows, key, figure, others, own, colours):
    """One line per group, in the group's colour of every panel (`colours`: label -> colour)."""
    groups = {}
    for r in rows:
        if r["status"] != "ok" or math.isnan(number(r.get(figure))) or math.isnan(number(r[key])):
            continue
        mine = own.get(r["name"], {})
        label = ", ".join(f"{o}={mine[o]}" for o in others if o in mine)
        groups.setdefault(label, []).append((number(r[key]), number(r[figure]), number(r.get(figure + "_err"))))
    for label, points in sorted(groups.items()):
        points.sort()
        err = [0.0 if math.isnan(p[2]) else p[2] for p in points]
        ax.errorbar([p[0] for p in points], [p[1] for p in points], yerr=err, marker="o", capsize=3,
                    color=colours[label])
    ax.set_xlabel(key)
    ax.grid(alpha=0.3)


def plot_figures(folder, rows, keys, columns):
    info = sweep_info(folder, rows, keys)
    own = set_values(info)
    ok = [r for r in rows if r["status"] == "ok"]
    labels = dict(MERIT, **wear_labels(folder, columns))
    figures = [f for f in labels if any(not math.isnan(number(r.get(f))) for r in ok)]
    key = main_axis(rows, keys)
    if not figures or key is None:
        print("plot_sweep: no numeric swept value with two values, or no figure, to plot")
        return
    others = [k for k in keys if k != key]
    colours = {label: f"C{k % 10}" for k, label in enumerate(groups_of(rows, key, others, own))}
    rows_of_panels = math.ceil(len(figures) / COLUMNS_PER_ROW)
    cols = min(COLUMNS_PER_ROW, len(figures))
    fig, axes = plt.subplots(rows_of_panels, cols, figsize=(4.3 * cols + 2.6, 3.2 * rows_of_panels), squeeze=False)
    for i, figure in enumerate(figures):
        ax = axes[i // cols][i % cols]
        figure_against(ax, rows, key, figure, others, own, colours)
        ax.set_title(labels[figure], fontsize=9)
    for j in range(len(figures), rows_of_panels * cols):
        axes[j // cols][j % cols].axis("off")
    if len(colours) > 1:  # one legend for every panel, from the groups (not from one panel's lines)
        handles = [Line2D([], [], color=c, marker="o", label=label) for label, c in colours.items()]
        fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, title=", ".join(others))
    fig.suptitle(f"sweep {info.get('name', '')}: figures against {key}", fontsize=10)
    fig.tight_layout()
    save(fig, folder, "sweep.png")


def plot_shares(folder, rows):
    ok = [r for r in rows if r["status"] == "ok" and not math.isnan(number(r.get("normal_share_pct")))]
    if not ok:
        return
    fig, ax = plt.subplots(figsize=(max(5.0, 0.45 * len(ok) + 2.5), 4.0))
    bottom = [0.0] * len(ok)
    for k, (column, label) in enumerate(SHARES):
        values = [0.0 if math.isnan(number(r.get(column))) else number(r.get(column)) for r in ok]
        ax.bar(range(len(ok)), values, bottom=bottom, color=f"C{k}", label=label)
        bottom = [b + v for b, v in zip(bottom, values)]
    ax.set_xticks(range(len(ok)))
    ax.set_xticklabels([r["name"] for r in ok], rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("share of the dissipation (%)")
    ax.set_ylim(0, 100)
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)
    ax.set_title("where the energy goes, per variant", fontsize=10)
    fig.tight_layout()
    save(fig, folder, "shares.png")


def save(fig, folder, name):
    out = os.path.join(folder, name)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print("wrote", out)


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
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=7)
    fig.tight_layout()
    save(fig, folder, "contours.png")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    rows, keys, columns = read_index(folder)
    plot_figures(folder, rows, keys, columns)
    plot_shares(folder, rows)
    plot_contours(folder, rows)


if __name__ == "__main__":
    main()
