#!/usr/bin/python3
"""Plots the physics validation data that the physics tests write (MILLSIM_PHYSICS_DATA).

Usage: tools/physics-plots.sh  (runs the tests, then this script), or
       /usr/bin/python3 tools/plot_physics.py DATA_DIR OUTPUT_DIR
Needs Debian's python3-matplotlib (tools/install-deps.sh).
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def trajectories(data, out):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    c1 = table(data / "case1_trajectory.csv")
    ax = axes[0][0]
    ax.plot([t * 1e3 for t in c1["t_s"]], [x * 1e3 for x in c1["overlap_m"]], label="millsim, dt = 1e-6 s")
    ax.plot([t * 1e3 for t in c1["t_s"]], [x * 1e3 for x in c1["overlap_exact_m"]], "--", label="closed form")
    ax.set(title="case 1: sphere-sphere impact", xlabel="time in contact (ms)", ylabel="overlap (mm)")
    ax.legend()
    c2 = table(data / "case2_trajectory.csv")
    ax = axes[0][1]
    ax.plot([t * 1e3 for t in c2["t_s"]], [x * 1e3 for x in c2["overlap_m"]], label="millsim")
    ax.plot([t * 1e3 for t in c2["t_s"]], [x * 1e3 for x in c2["overlap_exact_m"]], "--", label="closed form")
    ax.set(title="case 2: sphere-facet impact", xlabel="time in contact (ms)", ylabel="overlap (mm)")
    ax.legend()
    c3 = table(data / "case3_tangential.csv")
    ax = axes[1][0]
    ax.plot([t * 1e3 for t in c3["t_s"]], c3["p_tangential_W"], label="millsim")
    ax.plot([t * 1e3 for t in c3["t_s"]], c3["p_exact_W"], "--", label="closed form")
    ax.set(title="case 3: tangential power, no sliding", xlabel="time (ms)", ylabel="P_tangential (W)")
    ax.legend()
    c4 = table(data / "case4_sliding.csv")
    ax = axes[1][1]
    ax.plot([t * 1e3 for t in c4["t_s"]], c4["p_sliding_W"], label="millsim")
    ax.plot([t * 1e3 for t in c4["t_s"]], c4["p_exact_W"], "--", label="closed form")
    ax.set(title="case 4: sliding power", xlabel="time (ms)", ylabel="P_sliding (W)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "physics-analytic-cases.png", dpi=110)


def convergence(data, out):
    c = table(data / "case1_convergence.csv")
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(c["dt_s"], c["damped_error"], "o-", label="damped (cn = 18.6 N s/m): first order")
    ax.loglog(c["dt_s"], c["undamped_error"], "s-", label="undamped: second order")
    ax.set(xlabel="dt (s)", ylabel="max overlap error / max overlap", title="case 1: convergence")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "physics-convergence.png", dpi=110)


def restitution(data, out):
    c = table(data / "restitution_vs_steps.csv")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for e in sorted(set(c["e_nominal"])):
        idx = [i for i, x in enumerate(c["e_nominal"]) if x == e]
        n = [c["steps_per_contact"][i] for i in idx]
        axes[0].semilogx(n, [c["e_eff_worst"][i] for i in idx], "o-", label=f"e = {e}")
        axes[1].loglog(n, [max(c["p_n"][i], 1e-6) for i in idx], "o-", label=f"e = {e}")
    axes[0].set(xlabel="steps per contact time", ylabel="worst-case effective restitution",
                title="effective restitution vs steps per contact")
    axes[1].set(xlabel="steps per contact time", ylabel="p_n (artificial energy fraction, worst phase)",
                title="artificial energy per collision")
    for ax in axes:
        ax.legend()
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "physics-restitution.png", dpi=110)


def main():
    data, out = Path(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    trajectories(data, out)
    convergence(data, out)
    restitution(data, out)
    print(f"plots written to {out}")


if __name__ == "__main__":
    main()
