#!/usr/bin/python3
"""Plots of a run's master plate (what `millsim wear RUN` writes): each wear model's rate along the
plate with its spread over plates and axial stripes, the plate profile beneath, optionally the
measured height loss between the 2383 h and 7060 h profiles beside it, and the convergence per
rotation; on a 2D mesh also the plate seen from the axis and the axial spectrum.

Usage: millsim wear RUN [--measured PROFILES_CSV]   (runs this script), or
       /usr/bin/python3 tools/wear/plot_wear.py WEAR_DIR [--measured WEAR_DIR/measured_loss.csv]
Needs Debian's python3-matplotlib (tools/install-deps.sh).
"""
import argparse
import csv
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def measured_loss(path):
    """x (mm) and the 2383-7060 h height loss (mm) from the measured_loss.csv `millsim wear
    --measured` writes (checked there)."""
    rows = read_rows(path)
    return column(rows, "x_mm"), column(rows, "loss_mm"), column(rows, "z_2383h_mm")


def by_model(rows):
    groups = defaultdict(list)
    for row in rows:
        groups[(row["model"], row["mesh"])].append(row)
    for key in groups:
        groups[key].sort(key=lambda r: float(r["x_nominal_mm"]))
    return groups


def column(rows, name):
    return [float(r[name]) for r in rows]


def rate_label(rows):
    """The axis label of a model's rate, in the unit master_plate.csv gives (W/m^2 for an energy)."""
    unit = rows[0].get("rate_unit") or "W/m^2"
    return "rate (" + unit.replace("m^2", "m$^2$") + ")"


def is_2d(rows):
    return len({round(float(r["y_m"]), 4) for r in rows}) > 3


def binned_along_plate(rows, bins=35):
    """A 2D master plate's rates averaged (by area) in equal bins of x: its profile along the plate."""
    sums, areas = [0.0] * bins, [0.0] * bins
    for r in rows:
        b = min(bins - 1, max(0, int((float(r["x_nominal_mm"]) + 250.0) / 500.0 * bins)))
        sums[b] += float(r["rate_mean"]) * float(r["area_m2"])  # area-weighted: the triangles differ in size
        areas[b] += float(r["area_m2"])
    x = [-250.0 + 500.0 * (b + 0.5) / bins for b in range(bins) if areas[b] > 0]
    return x, [sums[b] / areas[b] for b in range(bins) if areas[b] > 0]


def plot_top_view(model, mesh, rows, out):
    """The master plate seen from the axis, unrolled: rate over (x along the plate, y along the axis)."""
    fig, ax = plt.subplots(figsize=(9, 4.8))
    x, y = column(rows, "x_nominal_mm"), [1e3 * v for v in column(rows, "y_m")]
    shade = ax.tricontourf(x, y, column(rows, "rate_mean"), levels=30, cmap="viridis")
    fig.colorbar(shade, ax=ax, label=rate_label(rows))
    ax.set(xlabel="position along the plate, x (mm)", ylabel="axial position y (mm)", aspect="equal",
           title=f"{model} on {mesh}: master plate seen from the axis")
    fig.tight_layout()
    fig.savefig(out / f"top_{model}_{mesh}.png", dpi=120)
    plt.close(fig)


def plot_series(fig, ax, series, file, **style):
    """One line per (model, mesh) of (x, y) points, a legend, and the figure saved and closed."""
    for (model, mesh), points in sorted(series.items()):
        ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=f"{model} ({mesh})", **style)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def plot_spectra(path, out):
    if not path.exists():
        return
    series = defaultdict(list)
    for r in read_rows(path):
        series[(r["model"], r["mesh"])].append((float(r["wavelength_mm"]), float(r["relative_amplitude"])))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.axvspan(50, 85, color="0.9", label="50-85 mm")
    ax.set(xscale="log", xlabel="axial wavelength (mm)", ylabel="amplitude / plate mean",
           title="axial spectrum of the master-plate rates")
    plot_series(fig, ax, series, out / "axial_spectrum.png", ms=3)


def plot_model(model, mesh, rows, measured, out):
    if is_2d(rows):
        plot_top_view(model, mesh, rows, out)
        x, mean = binned_along_plate(rows)
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.plot(x, mean, "C0-", label=f"{model}, master plate averaged over y")
        ax.set(xlabel="position along the plate, x (mm)", ylabel=rate_label(rows), title=f"{model} on {mesh}")
        if measured:
            twin = ax.twinx()
            twin.plot(measured[0], measured[1], "C3o--", ms=3, label="measured loss 2383-7060 h")
            twin.set_ylabel("measured height loss (mm)", color="C3")
        ax.legend(fontsize=8, loc="upper left")
        fig.tight_layout()
        fig.savefig(out / f"rate_{model}_{mesh}.png", dpi=120)
        plt.close(fig)
        return
    fig, (ax, prof) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    x = column(rows, "x_nominal_mm")
    mean, std = column(rows, "rate_mean"), column(rows, "rate_std")
    ax.fill_between(x, column(rows, "rate_min"), column(rows, "rate_max"), color="C0", alpha=0.15, label="min-max")
    ax.fill_between(x, [m - s for m, s in zip(mean, std)], [m + s for m, s in zip(mean, std)], color="C0", alpha=0.3,
                    label="mean +- std")
    ax.plot(x, mean, "C0-", label=f"{model}, master plate")
    ax.set(ylabel=rate_label(rows), title=f"{model} on {mesh}: rate along the plate")
    handles, labels = ax.get_legend_handles_labels()
    if measured:
        twin = ax.twinx()
        twin.plot(measured[0], measured[1], "C3o--", ms=3, label="measured loss 2383-7060 h")
        twin.set_ylabel("measured height loss (mm)", color="C3")
        h2, l2 = twin.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    ax.legend(handles, labels, fontsize=8, loc="upper left")
    prof.plot(x, [1e3 * r for r in column(rows, "radius_m")], "k-", label="model plate (facet centres)")
    prof.set(xlabel="position along the plate, x (mm; the mill turns from -x to +x at the bottom)",
             ylabel="radius (mm)")
    prof.invert_yaxis()  # the axis is up: a lifter (smaller radius) points up on the plot
    prof.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(out / f"rate_{model}_{mesh}.png", dpi=120)
    plt.close(fig)


def plot_all(groups, measured, out):
    fig, ax = plt.subplots(figsize=(8, 5))
    for (model, mesh), rows in sorted(groups.items()):
        x, mean = binned_along_plate(rows) if is_2d(rows) else (column(rows, "x_nominal_mm"), column(rows, "rate_mean"))
        average = sum(mean) / len(mean)
        if average > 0:
            ax.plot(x, [m / average for m in mean], label=f"{model} ({mesh})")
    if measured:
        average = sum(measured[1]) / len(measured[1])
        ax.plot(measured[0], [v / average for v in measured[1]], "ko--", ms=3, label="measured loss 2383-7060 h")
    ax.set(xlabel="position along the plate, x (mm)", ylabel="rate / its plate mean",
           title="master-plate rates, each relative to its mean")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "rates_all.png", dpi=120)
    plt.close(fig)


def plot_convergence(path, out):
    rows = read_rows(path)
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    series = defaultdict(list)
    for r in rows:
        series[(r["model"], r["mesh"])].append((int(r["rotation"]), float(r["convergence"])))
    ax.set(xlabel="rotations recorded, k", ylabel="c$_k$ = sum|R$_k$ - R$_{k-1}$| / sum R$_k$", yscale="log",
           title="convergence of the master-plate rates")
    plot_series(fig, ax, series, out / "convergence.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("wear_dir", type=Path)
    parser.add_argument("--measured", type=Path, help="measured_loss.csv as millsim wear --measured writes it")
    args = parser.parse_args()
    measured = measured_loss(args.measured) if args.measured else None
    groups = by_model(read_rows(args.wear_dir / "master_plate.csv"))
    for (model, mesh), rows in groups.items():
        plot_model(model, mesh, rows, measured, args.wear_dir)
    plot_all(groups, measured, args.wear_dir)
    plot_convergence(args.wear_dir / "convergence.csv", args.wear_dir)
    plot_spectra(args.wear_dir / "axial_spectrum.csv", args.wear_dir)
    print(f"wrote the plots in {args.wear_dir}")


if __name__ == "__main__":
    main()
