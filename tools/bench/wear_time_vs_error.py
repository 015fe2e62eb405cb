#!/usr/bin/env python3
"""The table and plot of tools/bench/wear-time-vs-error.sh from its variants' study folders.

    wear_time_vs_error.py RUNS_DIR MILLSIM TABLE.md PLOT.png

Per finished variant (a folder with report.md and wall_s): its wall time on 2 cores; the profile
RMS against the measured profiles at 7060 and 12120 h (study.csv); the RMS difference of its
profiles at 23669 and 41541 h from reference-seed1's (the reference's own noise: reference-seed2
against reference-seed1); the calibrated K (wear_constant.txt); c_k, the last rotation's
convergence of the study's wear model in step 1's run (`millsim wear`, docs/wear.md); the RMS
difference of its 41541 h profile from the shipped variant's. A second table gives the seed noise:
each variant `<name>-seed2` (reference-seed2: reference-seed1) against its seed-1 twin. A third
gives the timing twins: each variant `<name>-retime` (the same settings run again in one sitting
with the others, as the machine's speed drifts between hours) with its time against
shipped-retime's and whether its results are byte-identical to its first run's. Writes the tables
(Markdown) and a plot of wall time against each error with the Pareto front marked (timing twins
left out: their errors are their first runs').
"""
import filecmp
import csv
import math
import os
import pathlib
import subprocess
import sys

OUTPUT_HOURS = (7060, 12120)   # measured profiles in the repository (data/duolift_5p8m_profiles.csv)
REFERENCE_HOURS = (23669, 41541)  # beyond the measurements: against the reference study
REFERENCE, REFERENCE_TWIN = "reference-seed1", "reference-seed2"
SHIPPED = "shipped"
SEED_SUFFIX = "-seed2"
RETIME_SUFFIX = "-retime"


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(row for row in f if not row.startswith("#")))


def profile(folder, hours):
    path = folder / "profiles" / f"profile_{hours}h.csv"
    return [float(r["z_mm"]) for r in rows_of(path)] if path.exists() else None


def rms_between(a, b):
    if a is None or b is None or len(a) != len(b):
        return math.nan
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))


def measured_rms(folder, hours):
    for r in rows_of(folder / "study.csv"):
        if abs(float(r["hours"]) - hours) < 1e-6:
            return float(r["rms_mm"])
    return math.nan


def last_convergence(folder, millsim, model):
    """c_k of `model` at the last recorded rotation of step 1's run, NaN with one rotation."""
    run = folder / "steps" / "1_2383h" / "run"
    out = folder / "step1_wear"
    if not (out / "convergence.csv").exists():
        subprocess.run([millsim, "wear", str(run), "-o", str(out), "--no-plots"], check=True,
                       stdout=subprocess.DEVNULL)
    values = [float(r["convergence"]) for r in rows_of(out / "convergence.csv") if r["model"] == model]
    return values[-1] if values else math.nan


def variant(folder, millsim, reference, shipped):
    info = {r.split(":", 1)[0].strip(): r.split(":", 1)[1].strip()
            for r in (folder / "study_info.yaml").read_text().splitlines() if ":" in r}
    # a variant that ran beside other work (a seed twin, whose time is its twin's) has no wall time here
    comparable = not (folder / "wall_not_comparable").exists()
    v = {"name": folder.name, "wall_min": float((folder / "wall_s").read_text()) / 60.0 if comparable else math.nan,
         "K": float((folder / "wear_constant.txt").read_text()),
         "settings": (folder / "settings").read_text().strip() if (folder / "settings").exists() else ""}
    for h in OUTPUT_HOURS:
        v[f"rms_{h}"] = measured_rms(folder, h)
    for h in REFERENCE_HOURS:
        v[f"ref_{h}"] = rms_between(profile(folder, h), profile(reference, h)) if reference else math.nan
    last = REFERENCE_HOURS[-1]
    v["shipped_last"] = rms_between(profile(folder, last), profile(shipped, last)) if shipped else math.nan
    v["profiles"] = {h: profile(folder, h) for h in REFERENCE_HOURS}
    v["c_k"] = last_convergence(folder, millsim, info.get("wear_model", "tangential_damping_energy"))
    return v


def pareto(points):
    """Indices of the points no other point beats in both time and error (NaN errors left out)."""
    front = []
    for i, (t, e) in enumerate(points):
        if math.isnan(e) or math.isnan(t):
            continue
        if not any(t2 <= t and e2 <= e and (t2 < t or e2 < e) for j, (t2, e2) in enumerate(points)
                   if j != i and not math.isnan(e2) and not math.isnan(t2)):
            front.append(i)
    return front


def fmt(x, digits=2):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def write_table(variants, retimed, path, runs_dir):
    errors = [f"rms_{h}" for h in OUTPUT_HOURS] + [f"ref_{h}" for h in REFERENCE_HOURS]
    lines = ["# The wear study's time against error", "",
             "Written by `tools/bench/wear-time-vs-error.sh report` from the study folders in "
             f"`{runs_dir}` (docs/performance.md#the-wear-studys-time-against-error). Wall time on 2 cores, "
             "calibration included. RMS (mm): against the measured average profile at 7060 and 12120 h; "
             "against reference-seed1's profile at 23669 and 41541 h (reference-seed2's row: the "
             "reference's own noise). c_k: step 1's last rotation, the study's wear model. "
             "vs shipped: the RMS difference from the shipped variant's 41541 h profile. "
             "Wall '-': the variant ran beside other work (a seed twin: its time is its twin's). "
             "On the Pareto front of wall time against an error: *.", "",
             "| variant | wall (min) | RMS 7060 h | RMS 12120 h | vs ref 23669 h | vs ref 41541 h | vs shipped 41541 h | K (m^2/N) | c_k | settings |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    fronts = {e: set(pareto([(v["wall_min"], v[e]) for v in variants])) for e in errors}
    for i, v in enumerate(variants):
        cells = [fmt(v[e]) + ("*" if i in fronts[e] else "") for e in errors]
        lines.append(f"| {v['name']} | {fmt(v['wall_min'], 1)} | " + " | ".join(cells) +
                     f" | {fmt(v['shipped_last'])} | {v['K']:.3e} | {fmt(v['c_k'], 3)} | `{v['settings'] or 'shipped'}` |")
    lines += seed_noise_table(variants)
    lines += retime_table(retimed, runs_dir)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def seed_twin(name):
    """The seed-1 variant a seed-2 variant repeats, or None."""
    if name == REFERENCE_TWIN:
        return REFERENCE
    if name.endswith(SEED_SUFFIX):
        return SHIPPED if name == SHIPPED + SEED_SUFFIX else name[:-len(SEED_SUFFIX)]
    return None


def seed_noise_table(variants):
    """Each seed-2 variant against its seed-1 twin: how far the lattice seed alone moves each error."""
    by_name = {v["name"]: v for v in variants}
    pairs = [(by_name[seed_twin(v["name"])], v) for v in variants
             if seed_twin(v["name"]) in by_name]
    if not pairs:
        return []
    lines = ["", "## Seed noise", "",
             "The same setting on lattice seeds 1 and 2: the difference of the RMS against the measured "
             "profiles, the RMS difference between the two studies' profiles, and K's relative difference.", "",
             "| seed 1 | seed 2 | d RMS 7060 h | d RMS 12120 h | between, 23669 h | between, 41541 h | d K / K |",
             "|---|---|---|---|---|---|---|"]
    for a, b in pairs:
        between = [rms_between(a["profiles"][h], b["profiles"][h]) for h in REFERENCE_HOURS]
        lines.append(f"| {a['name']} | {b['name']} | {fmt(b['rms_7060'] - a['rms_7060'])} | "
                     f"{fmt(b['rms_12120'] - a['rms_12120'])} | {fmt(between[0])} | {fmt(between[1])} | "
                     f"{fmt(100 * (b['K'] - a['K']) / a['K'], 1)} % |")
    return lines


def same_results(first, again):
    """Whether two runs of one setting wrote the same profiles, calibration and study table."""
    names = ["study.csv", "wear_constant.txt"] + \
        [str(p.relative_to(first)) for p in sorted((first / "profiles").glob("*.csv"))]
    return all((again / n).exists() and filecmp.cmp(first / n, again / n, shallow=False) for n in names)


def retime_table(retimed, runs_dir):
    """The timing twins: run again in one sitting, their times against shipped-retime's."""
    if not retimed:
        return []
    base = next((t for t in retimed if t["name"] == SHIPPED + RETIME_SUFFIX), None)
    lines = ["", "## Times from one sitting", "",
             "The machine's speed drifts 20-40 % an hour, so the first runs' times above come from "
             "different hours. These variants ran again one after the other (`<name>-retime`); "
             "their time against shipped-retime's is the comparable ratio.", "",
             "| variant | first run (min) | again (min) | against shipped, again | results byte-identical |",
             "|---|---|---|---|---|"]
    for t in retimed:
        first = runs_dir / t["name"][:-len(RETIME_SUFFIX)]
        first_min = float((first / "wall_s").read_text()) / 60.0 if (first / "wall_s").exists() else math.nan
        ratio = t["wall_min"] / base["wall_min"] if base else math.nan
        same = "yes" if same_results(first, runs_dir / t["name"]) else "**no**"
        lines.append(f"| {t['name'][:-len(RETIME_SUFFIX)]} | {fmt(first_min, 1)} | {fmt(t['wall_min'], 1)} | "
                     f"{fmt(ratio)} | {same} |")
    return lines


def plot(variants, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    errors = [(f"rms_{h}", f"RMS vs measured, {h} h (mm)") for h in OUTPUT_HOURS] + \
             [(f"ref_{h}", f"RMS vs reference, {h} h (mm)") for h in REFERENCE_HOURS]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for ax, (key, label) in zip(axes.flat, errors):
        points = [(v["wall_min"], v[key]) for v in variants]
        front = pareto(points)
        for i, (v, (t, e)) in enumerate(zip(variants, points)):
            if math.isnan(e) or math.isnan(t):
                continue
            ax.plot(t, e, "o", color="C3" if i in front else "C0")
            ax.annotate(v["name"], (t, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        line = sorted((points[i] for i in front))
        if line:
            ax.plot(*zip(*line), "-", color="C3", lw=1, label="Pareto front")
            ax.legend(fontsize=8)
        ax.set_xlabel("wall time on 2 cores (min)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    fig.suptitle("1D periodic wear study: wall time against error")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main():
    runs_dir, millsim, table, image = pathlib.Path(sys.argv[1]), sys.argv[2], pathlib.Path(sys.argv[3]), pathlib.Path(sys.argv[4])
    done = sorted(p for p in runs_dir.iterdir() if (p / "report.md").exists() and (p / "wall_s").exists())
    reference = runs_dir / REFERENCE if (runs_dir / REFERENCE / "report.md").exists() else None
    shipped = runs_dir / SHIPPED if (runs_dir / SHIPPED / "report.md").exists() else None
    retimed = [{"name": p.name, "wall_min": float((p / "wall_s").read_text()) / 60.0}
               for p in done if p.name.endswith(RETIME_SUFFIX)]
    variants = [variant(p, millsim, reference if p.name != REFERENCE else None,
                        shipped if p.name != SHIPPED else None)
                for p in done if not p.name.endswith(RETIME_SUFFIX)]
    order = {REFERENCE: 0, REFERENCE_TWIN: 1, "shipped": 2}
    variants.sort(key=lambda v: (order.get(v["name"], 3), math.isnan(v["wall_min"]),
                                 0.0 if math.isnan(v["wall_min"]) else v["wall_min"]))
    write_table(variants, retimed, table, runs_dir)
    print(table.read_text())
    if variants:
        plot(variants, image)
        print(f"wrote {table} and {image}")
    waiting = sorted(p.name for p in runs_dir.iterdir() if p.is_dir() and p not in done)
    if waiting:
        print("not finished yet: " + ", ".join(waiting))


if __name__ == "__main__":
    main()
