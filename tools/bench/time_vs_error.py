#!/usr/bin/env python3
"""Analysis of tools/bench/time-vs-error.sh's runs: window averages with standard errors, errors
relative to the reference (the first run), a JSON line per run, a table and a plot.
Standard errors are batch means (tools/window_stats.py)."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from window_stats import mean_and_error, window_rows  # noqa: E402

WINDOW = [0.6, 0.8]  # simulated seconds; the command line may give another (the lab-mill scene's)


def column(path, name):
    return [float(r[name]) for r in window_rows(path, WINDOW[0], WINDOW[1])]


def analyse(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    energy, cog = os.path.join(run, "energy.csv"), os.path.join(run, "centre_of_gravity.csv")
    return {
        "label": open(os.path.join(run, "label")).read().strip(),
        "dt_s": summary["dt_s"],
        "wall_s": summary["wall_s"],
        "threads": summary["threads"],
        "power": mean_and_error(column(energy, "drive_avg_W")),
        "cog_x": mean_and_error(column(cog, "x_m")),
        "cog_z": mean_and_error(column(cog, "z_m")),
    }


def compare(value, reference):
    difference = value[0] - reference[0]
    error = math.hypot(value[1], reference[1])
    return difference, error, abs(difference) < 2.0 * error


def main(folder, plot, scene="peers' drum, 0.60-0.80 s from the settled state"):
    runs = sorted((d for d in os.listdir(folder) if d.startswith("run")), key=lambda d: int(d[3:]))
    results = [analyse(os.path.join(folder, d)) for d in runs]
    reference = results[0]
    print(f"{'run':28s} {'wall s':>7s} {'P drive W':>16s} {'dP %':>14s} {'cog x mm':>14s} {'dx mm':>13s} "
          f"{'cog z mm':>14s} {'dz mm':>13s}")
    for r in results:
        p, x, z = compare(r["power"], reference["power"]), compare(r["cog_x"], reference["cog_x"]), \
            compare(r["cog_z"], reference["cog_z"])
        r["power_error_pct"] = 100 * p[0] / reference["power"][0]
        r["power_error_se_pct"] = 100 * p[1] / reference["power"][0]
        r["power_within_noise"] = p[2]
        r["cog_x_error_mm"], r["cog_x_error_se_mm"], r["cog_x_within_noise"] = 1e3 * x[0], 1e3 * x[1], x[2]
        r["cog_z_error_mm"], r["cog_z_error_se_mm"], r["cog_z_within_noise"] = 1e3 * z[0], 1e3 * z[1], z[2]
        print(json.dumps({"bench": "time-vs-error", **{k: v for k, v in r.items()}}))
        noise = lambda within: " (noise)" if within else ""
        print(f"# {r['label']:26s} {r['wall_s']:7.1f} {r['power'][0]:9.1f} +- {r['power'][1]:4.1f} "
              f"{r['power_error_pct']:+6.2f} +- {r['power_error_se_pct']:4.2f}{noise(p[2])} "
              f"{1e3 * r['cog_x'][0]:7.2f} +- {1e3 * r['cog_x'][1]:4.2f} {r['cog_x_error_mm']:+6.2f} +- "
              f"{r['cog_x_error_se_mm']:4.2f}{noise(x[2])} {1e3 * r['cog_z'][0]:7.2f} +- {1e3 * r['cog_z'][1]:4.2f} "
              f"{r['cog_z_error_mm']:+6.2f} +- {r['cog_z_error_se_mm']:4.2f}{noise(z[2])}")
    within = [r for r in results[1:] if abs(r["power_error_pct"]) <= 1.0 or r["power_within_noise"]]
    dt_runs = [r for r in within if "skin" not in r["label"] and "sweep" not in r["label"]]
    if dt_runs:
        best = max(dt_runs, key=lambda r: r["dt_s"])
        print(f"# largest dt with the averaged power within 1 % of the reference or within its noise: "
              f"{best['dt_s']:g} s ({best['power_error_pct']:+.2f} +- {best['power_error_se_pct']:.2f} %)")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("# no matplotlib: plot skipped (tools/install-deps.sh)")
        return
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    markers = "osD^v<>p"
    for n, r in enumerate(results[1:]):
        style = dict(fmt=markers[n % len(markers)], capsize=3, label=r["label"])
        axes[0].errorbar(r["wall_s"], r["power_error_pct"], yerr=2 * r["power_error_se_pct"], **style)
        axes[1].errorbar(r["wall_s"], r["cog_z_error_mm"], yerr=2 * r["cog_z_error_se_mm"], **style)
    axes[1].legend(fontsize=7, loc="lower right")
    axes[0].axhspan(-1, 1, color="0.9")
    axes[0].set_ylabel("rotation power - reference (%)")
    axes[1].set_ylabel("centre of gravity z - reference (mm)")
    for a in axes:
        a.axhline(0, color="k", lw=0.5)
        a.set_xlabel(f"wall time of the {WINDOW[1] - WINDOW[0]:g} s window (s, {reference['threads']} threads)")
    fig.suptitle(f"{scene}; reference dt = {reference['dt_s']:g} s "
                 f"({reference['wall_s']:.0f} s); bars: 2 standard errors", fontsize=9)
    fig.tight_layout()
    fig.savefig(plot, dpi=110)
    print(f"# plot: {plot}")


if __name__ == "__main__":
    # folder plot [start end "scene label"]
    if len(sys.argv) > 4:
        WINDOW[:] = [float(sys.argv[3]), float(sys.argv[4])]
    main(sys.argv[1], sys.argv[2], *sys.argv[5:6])
