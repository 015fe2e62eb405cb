#!/usr/bin/python3
"""Plots of a wear study's folder (what `millsim run STUDY.yaml` and `millsim report STUDY_DIR` write):
profiles.png, the predicted master-plate profiles at every written hour over the measured ones
(one sequential colour per hour; solid: predicted, dashed with markers: measured; shaded: the
band, when the study ran it), and, after a calibration,
calibration_<model>.png: per interval, the real height-loss rate along the plate against K x the
DEM rate (K of the interval and the hour-weighted K).

Usage: /usr/bin/python3 tools/wear/plot_study.py STUDY_DIR   (millsim runs it after a study and its report)
Needs Debian's python3-matplotlib (tools/install-deps.sh).
"""
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_wear import plt, read_rows  # noqa: E402  (installed beside this script; sets the Agg backend)


def study_info(folder):
    """The flat `key: value` lines of study_info.yaml that the plots need."""
    info = {}
    for line in (folder / "study_info.yaml").read_text().splitlines():
        key, _, value = line.partition(":")
        info[key.strip()] = value.strip().strip('"')
    return info


def hours_of(path):
    return float(re.search(r"_([0-9.]+)h\.csv$", path.name).group(1))


def measured_columns(path):
    """hours -> z (mm) from the measured profiles: <h>h_avg, or the mean of <h>h_max and <h>h_min."""
    rows = read_rows(path)
    x = [float(r["x_mm"]) for r in rows]
    found = {}
    for name in rows[0]:
        m = re.match(r"([0-9.]+)h_(avg|max)$", name)
        if not m:
            continue
        h = m.group(1)
        if m.group(2) == "avg":
            found[float(h)] = [float(r[name]) for r in rows]
        else:
            found[float(h)] = [0.5 * (float(r[h + "h_max"]) + float(r[h + "h_min"])) for r in rows]
    return x, found


def profiles_by_hour(folder):
    """hours -> (x, z) of a study folder's profiles/profile_<h>h.csv."""
    out = {}
    for path in (folder / "profiles").glob("profile_*h.csv"):
        rows = read_rows(path)
        out[hours_of(path)] = ([float(r["x_mm"]) for r in rows], [float(r["z_mm"]) for r in rows])
    return out


def plot_profiles(folder, info):
    """One sequential colour per hour: predicted solid, measured of the same hour dashed with
    markers, the band (the study at K - and K + its half-width, bands/k_low and bands/k_high)
    shaded."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    fig, ax = plt.subplots(figsize=(9, 5.5))
    predicted = profiles_by_hour(folder)
    low = profiles_by_hour(folder / "bands" / "k_low") if (folder / "bands" / "k_low" / "profiles").is_dir() else {}
    high = profiles_by_hour(folder / "bands" / "k_high") if (folder / "bands" / "k_high" / "profiles").is_dir() else {}
    measured_x, measured = measured_columns(Path(info["measured"])) if info.get("measured") else ([], {})
    hours = sorted(set(predicted) | set(measured))
    cmap = plt.get_cmap("viridis")
    colour = {h: cmap(0.9 * i / max(1, len(hours) - 1)) for i, h in enumerate(hours)}
    for h in sorted(predicted):
        x, z = predicted[h]
        ax.plot(x, z, "-", lw=1.6, color=colour[h])
        if h in low and h in high:
            ax.fill_between(x, low[h][1], high[h][1], color=colour[h], alpha=0.25, lw=0)
    for h, z in sorted(measured.items()):
        ax.plot(measured_x, z, "--o", ms=3, lw=1.0, color=colour[h])
    hour_handles = [Patch(color=colour[h], label=f"{h:g} h") for h in hours]
    style = [Line2D([], [], color="k", lw=1.6, label="predicted"),
             Line2D([], [], color="k", ls="--", marker="o", ms=3, lw=1.0, label="measured")]
    if low and high:
        style.append(Patch(color="k", alpha=0.25, label="band: K -/+ its half-width"))
    legend = ax.legend(handles=hour_handles, fontsize=7, ncol=2, loc="lower left", title="hours", title_fontsize=7)
    ax.add_artist(legend)
    ax.legend(handles=style, fontsize=7, loc="lower right")
    ax.set_xlabel("x along the plate (mm)")
    ax.set_ylabel("z (mm, tangent-line datum)")
    ax.set_title(f"{info.get('name', folder.name)}: master-plate profiles")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "profiles.png", dpi=120)
    plt.close(fig)


def plot_calibration(folder):
    files = sorted(folder.glob("calibration_*_*h-*h.csv"))
    models = sorted(set(re.match(r"calibration_(.+)_[0-9.]+h-[0-9.]+h\.csv", f.name).group(1) for f in files))
    for model in models:
        mine = [f for f in files if re.match(rf"calibration_{model}_[0-9.]+h-[0-9.]+h\.csv", f.name)]
        fig, axes = plt.subplots(1, len(mine), figsize=(5 * len(mine), 4), squeeze=False)
        for ax, path in zip(axes[0], mine):
            rows = read_rows(path)
            x = [float(r["x_mm"]) for r in rows]
            scale = 1e3 * 3600 * 1000  # m/s -> mm per 1000 h
            ax.plot(x, [scale * float(r["real_m_s"]) for r in rows], "k-o", ms=3, label="real (measured profiles)")
            ax.plot(x, [scale * float(r["K_interval_x_dem_m_s"]) for r in rows], "-", label="K of the interval x DEM")
            ax.plot(x, [scale * float(r["K_x_dem_m_s"]) for r in rows], "--", label="hour-weighted K x DEM")
            ax.set_title(path.stem.replace("calibration_", ""), fontsize=9)
            ax.set_xlabel("x along the plate (mm)")
            ax.set_ylabel("height-loss rate (mm / 1000 h)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(folder / f"calibration_{model}.png", dpi=110)
        plt.close(fig)


def main():
    folder = Path(sys.argv[1])
    info = study_info(folder)
    plot_profiles(folder, info)
    plot_calibration(folder)
    print(f"wrote {folder / 'profiles.png'}" + (" and calibration_<model>.png" if (folder / "calibration.csv").exists() else ""))


if __name__ == "__main__":
    main()
