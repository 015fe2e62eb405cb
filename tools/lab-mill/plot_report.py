#!/usr/bin/env python3
"""Plots of a `millsim report` (docs/report.md): the position density in x-z with its limit
contour and the mill outline, the top view (x-y), and the power and centre-of-gravity series
with the averaging window.

Usage: /usr/bin/python3 tools/lab-mill/plot_report.py RUN_DIR [REPORT_DIR]
(REPORT_DIR defaults to RUN_DIR/report). Writes density_xz.png, density_xy.png and series.png
into REPORT_DIR. Needs Debian's python3-matplotlib and python3-numpy (tools/install-deps.sh)."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_table(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    reader = csv.reader(rows)
    names = next(reader)
    data = np.array([[float(v) for v in row] for row in reader])
    return {name: data[:, i] for i, name in enumerate(names)}


def grid(table, u, v):
    us, vs = np.unique(table[u]), np.unique(table[v])
    values = table["balls_per_cell"].reshape(len(vs), len(us))
    return us, vs, values


def plot_density_xz(report_dir, report):
    table = read_table(os.path.join(report_dir, "density_xz.csv"))
    xs, zs, values = grid(table, "x_m", "z_m")
    fig, ax = plt.subplots(figsize=(6.4, 6.0))
    shown = np.ma.masked_where(values <= 0, values)
    mesh = ax.pcolormesh(xs, zs, shown, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="balls per cell and sample")
    contour = read_table(os.path.join(report_dir, "limit_contour_xz.csv"))
    for x0, z0, x1, z1 in zip(contour["x0_m"], contour["z0_m"], contour["x1_m"], contour["z1_m"]):
        ax.plot([x0, x1], [z0, z1], color="red", linewidth=1.2)
    angle = np.linspace(0, 2 * np.pi, 361)
    mill = report["mill"]
    for key, style in (("shell_radius_m", "k-"), ("mean_radius_m", "k--"), ("inner_radius_m", "k:")):
        if mill.get(key):
            ax.plot(mill[key] * np.cos(angle), mill[key] * np.sin(angle), style, linewidth=0.8)
    density = report["density"]
    inner, outer = density["band_m"]
    for radius in (inner, outer):  # the band where shoulder and toe are read
        ax.plot(radius * np.cos(angle), radius * np.sin(angle), color="orange", linewidth=0.6)
    for degrees, sign in ((density["shoulder_deg"], 1.0), (density["toe_deg"], -1.0)):
        if degrees is not None:  # from 6 o'clock, the shoulder on the rising side (+x)
            a = np.radians(degrees)
            ax.plot([0, sign * outer * np.sin(a)], [0, -outer * np.cos(a)], color="orange", linewidth=1.2)
    ax.set_title(f"position density {density['window_s'][0]:.2f}-{density['window_s'][1]:.2f} s, limit contour (red)\n"
                 f"shoulder {density['shoulder_deg']:.1f} deg, toe {density['toe_deg']:.1f} deg from 6 o'clock (orange)\n"
                 "shell, mean and innermost circles (black), band of the angles (orange)", fontsize=8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir, "density_xz.png"), dpi=110)
    plt.close(fig)


def plot_density_xy(report_dir):
    table = read_table(os.path.join(report_dir, "density_xy.csv"))
    xs, ys, values = grid(table, "x_m", "y_m")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    mesh = ax.pcolormesh(xs, ys, np.ma.masked_where(values <= 0, values), shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="balls per cell and sample")
    ax.set_title("top view (x-y): axial organisation of the charge", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m, mill axis)")
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir, "density_xy.png"), dpi=110)
    plt.close(fig)


def plot_series(run_dir, report_dir, report):
    energy = read_table(os.path.join(run_dir, "energy.csv"))
    cog = read_table(os.path.join(run_dir, "centre_of_gravity.csv"))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    for column, label in (("drive_avg_W", "rotation"), ("dissipation_avg_W", "dissipation"),
                          ("sliding_avg_W", "sliding"), ("normal_avg_W", "normal"), ("tangential_avg_W", "tangential")):
        top.plot(energy["time_s"], energy[column], label=label, linewidth=0.8)
    top.set_ylabel("power (W, interval averages)")
    top.legend(fontsize=8, ncol=3)
    bottom.plot(cog["time_s"], 1000 * cog["x_m"], label="x")
    bottom.plot(cog["time_s"], 1000 * cog["z_m"], label="z")
    bottom.set_ylabel("centre of gravity (mm)")
    bottom.set_xlabel("time (s)")
    bottom.legend(fontsize=8)
    start, end = report["window_s"]
    for ax in (top, bottom):
        ax.axvspan(start, end, color="0.9", zorder=0)
    top.set_title(f"averaging window {start:.2f}-{end:.2f} s (grey)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir, "series.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    run_dir = sys.argv[1]
    report_dir = sys.argv[2] if len(sys.argv) > 2 else os.path.join(run_dir, "report")
    with open(os.path.join(report_dir, "report.json")) as f:
        report = json.load(f)
    if "density" in report:
        plot_density_xz(report_dir, report)
        plot_density_xy(report_dir)
    plot_series(run_dir, report_dir, report)
    print(f"wrote plots to {report_dir}")


if __name__ == "__main__":
    main()
