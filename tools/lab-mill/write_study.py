#!/usr/bin/env python3
"""Writes docs/lab-mill.md from the reported lab-mill runs (tools/lab-mill/study.sh calls it).

Usage: python3 tools/lab-mill/write_study.py RUNS_DIR OUTPUT_MD

For every RUNS_DIR/CASE with a report/report.json (from `millsim report`) and a summary.json it
tabulates the predicted power terms with their standard errors, the artificial power, shoulder and
toe, the balls carried round by the liner, wall time and particle-steps/s; it compares case 1 with
the measured power of ../shared/data/lab_mill_cases.yaml (when that file is there) and with SPEC
3's YADE figures, copies the density plots to docs/img/lab-mill/, and appends the hand-written
discussion docs/lab-mill-discussion.md."""
import json
import os
import shutil
import sys

ORDER = ["case1", "case1-e03", "case2", "case3", "case4"]
# SPEC 3's reference figures of the seed's YADE model (for comparison, never used by a test)
YADE = {"case1": ("YADE, e = 0.8", 1384.0), "case1-e03": ("YADE, e = 0.3", 1395.5)}
YADE_NOTE = {"case1-e03": "1392-1399 W (mid value used)"}


def measured_powers(repo):
    path = os.path.join(repo, "..", "shared", "data", "lab_mill_cases.yaml")
    if not os.path.exists(path):
        return {}
    try:
        import yaml
    except ImportError:
        return {}
    with open(path) as f:
        data = yaml.safe_load(f)
    return {name: case.get("measured_power_W") for name, case in data.get("cases", {}).items()}


def pm(value, digits=1):
    mean, error = value
    return f"{mean:.{digits}f} ± {error:.{digits}f}"


def load_case(runs, case):
    report_file = os.path.join(runs, case, "report", "report.json")
    summary_file = os.path.join(runs, case, "summary.json")
    if not (os.path.exists(report_file) and os.path.exists(summary_file)):
        return None
    with open(report_file) as f:
        report = json.load(f)
    with open(summary_file) as f:
        summary = json.load(f)
    return report, summary


def power_table(cases, measured):
    lines = ["| case | balls | rpm | rotation (W) | normal | tangential | sliding | clamp | dissipation (W) | "
             "artificial | reference | difference |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"]
    for case, (report, summary) in cases:
        power = report["power_W"]
        derived = summary["derived"]
        rpm = next(v for k, v in derived.items() if k.endswith(".rpm"))
        rotation = power["drive_avg_W"]
        share = report["dissipation_share_pct"]
        reference, difference = "prediction", ""
        base = case.split("-")[0]
        if measured.get(base):
            reference = f"measured {measured[base]:.0f} W"
            difference = f"{100 * (rotation[0] / measured[base] - 1):+.1f} %"
        if case in YADE:
            label, value = YADE[case]
            reference += f"; {label}: {YADE_NOTE.get(case, f'{value:.0f} W')}"
            difference += f"{'; ' if difference else ''}{100 * (rotation[0] / value - 1):+.1f} %"
        art = report["artificial_pct"]
        lines.append(
            f"| {case} | {summary['balls']} | {rpm:.2f} | {pm(rotation)} | {share['normal']:.1f} % | "
            f"{share['tangential']:.1f} % | {share['sliding']:.1f} % | {share['clamp']:.1f} % | "
            f"{pm(power['dissipation_avg_W'])} | {pm(power['artificial_avg_W'])} W ({art[0]:+.2f} ± {art[1]:.2f} %) | "
            f"{reference} | {difference} |")
    return lines


def motion_table(cases):
    lines = ["| case | steady from (detected) | window | centre of gravity x, z (mm) | shoulder | toe | "
             "carried by the liner | wall time | particle-steps/s | threads |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|"]
    for case, (report, summary) in cases:
        steady = report["steady_state"]
        steady_text = f"{steady['start_s']:.1f} s" if steady["found"] else "not found"
        density = report.get("density", {})
        carried = report.get("carried_balls")
        carried_text = (f"{carried['carried']} ({100 * carried['carried'] / carried['total']:.1f} %), "
                        f"{carried['carried_above_axis']} above the axis") if carried else "-"
        cog = report["centre_of_gravity_m"]
        angles = (f"{density['shoulder_deg']:.1f}°", f"{density['toe_deg']:.1f}°") if density else ("-", "-")
        lines.append(
            f"| {case} | {steady_text} | {report['window_s'][0]:.1f}-{report['window_s'][1]:.1f} s | "
            f"{1000 * cog['x'][0]:.1f}, {1000 * cog['z'][0]:.1f} | {angles[0]} | {angles[1]} | {carried_text} | "
            f"{summary['wall_s'] / 60:.1f} min | {summary['particle_steps_per_s']:.2e} | {summary['threads']} |")
    return lines


def copy_figures(runs, case, image_dir):
    names = []
    for name in ("density_xz.png", "density_xy.png", "series.png"):
        source = os.path.join(runs, case, "report", name)
        if os.path.exists(source):
            target = f"{case}-{name}"
            shutil.copyfile(source, os.path.join(image_dir, target))
            names.append(target)
    return names


def main():
    runs, output = sys.argv[1], sys.argv[2]
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    docs = os.path.dirname(os.path.abspath(output))
    image_dir = os.path.join(docs, "img", "lab-mill")
    os.makedirs(image_dir, exist_ok=True)
    cases = [(c, loaded) for c in ORDER if (loaded := load_case(runs, c))]
    missing = [c for c in ORDER if c not in dict(cases)]
    lines = ["# Laboratory-mill study (SPEC 3)", "",
             "Generated by `tools/lab-mill/study.sh` (which runs, reports and plots every case, then calls "
             "`tools/lab-mill/write_study.py`); do not edit the tables by hand. The model is SPEC 3's calibrated "
             "one (kn = kt = 1e5 N/m, e = 0.8 from a ball-ball impact, ct = cn, mu = 0.75, dt = 1e-5 s, 5 s, "
             "rotating end walls with friction), the liners are the frozen reconstructions of docs/liners.md, and "
             "every number below is averaged over SPEC's window 2.5-5 s with its standard error (batch means; "
             "docs/report.md). Case 1's measured power is the calibration reference; cases 2-4 are predictions "
             "(their measurements are not in the repository).", ""]
    if missing:
        lines += [f"Not yet run: {', '.join(missing)} (`tools/lab-mill/study.sh {' '.join(missing)}`).", ""]
    lines += ["## Power", "", "Dissipation shares are of the total dissipation (normal + tangential + sliding + "
              "clamp loss); artificial power = rotation - dissipation.", ""]
    lines += power_table(cases, measured_powers(repo)) + [""]
    lines += ["## Charge motion and cost", "", "Shoulder and toe from 6 o'clock where the position density limit "
              "contour leaves the liner; balls carried by the liner: in its valleys and moving with it in the final "
              "state (docs/report.md). Wall time on this project's 2-core machine, shared with other work.", ""]
    lines += motion_table(cases) + [""]
    for case, _ in cases:
        figures = copy_figures(runs, case, image_dir)
        if figures:
            lines += [f"### {case}", ""] + [f"![{case} {f}](img/lab-mill/{f})" for f in figures] + [""]
    discussion = os.path.join(docs, "lab-mill-discussion.md")
    if os.path.exists(discussion):
        with open(discussion) as f:
            lines += [f.read().rstrip(), ""]
    with open(output, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {output} ({len(cases)} cases)")


if __name__ == "__main__":
    main()
