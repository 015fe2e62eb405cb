#!/usr/bin/env python3
"""Writes the results section of docs/lab-mill.md from the reported lab-mill runs (tools/lab-mill/study.sh
calls it).

Usage: python3 tools/lab-mill/write_study.py RUNS_DIR OUTPUT_MD

OUTPUT_MD is hand-written (the study's definition and its discussion) except for the part between the
lines BEGIN and END below, which this script replaces and nothing else. For every RUNS_DIR/CASE with a
report/report.json (from `millsim report`) and a summary.json it tabulates the predicted power terms with
their standard errors, the artificial power, shoulder and toe, the balls carried round by the liner, wall
time and particle-steps/s; it compares case 1 with the measured power of ../shared/data/lab_mill_cases.yaml
(when that file is there) and with the reference figures of the seed's YADE model (docs/lab-mill.md,
"Study definition"), and copies the density plots to docs/img/lab-mill/."""
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from liner_name import liner_profile  # noqa: E402  (beside this script)

ORDER = ["case1", "case1-e03", "case2", "case3", "case4", "case1-v1"]
# reference figures of the seed's YADE model (docs/lab-mill.md, "Study definition"; for comparison, never
# used by a test)
YADE = {"case1": ("YADE, e = 0.8", 1384.0), "case1-e03": ("YADE, e = 0.3", 1395.5)}
YADE_NOTE = {"case1-e03": "1392-1399 W (mid value used)"}
# the generated part of OUTPUT_MD lies between these two lines (both kept)
BEGIN = "<!-- BEGIN results: written by tools/lab-mill/write_study.py from the runs; do not edit by hand -->"
END = "<!-- END results -->"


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


def wall_text(summary):
    """The run's wall time; a run resumed from a checkpoint reports only its last invocation's,
    so say so (and from when)."""
    text = f"{summary['wall_s'] / 60:.1f} min"
    if "/checkpoints/" in summary.get("initial_state", ""):
        text += f" (resumed at {summary['start_s']:.2f} s: that part only)"
    return text


def liner_of(run):
    """The liner profile a run was made on (its scenario.resolved.yaml, read by liner_name.py), so
    that a table never mixes stand-ins unseen."""
    try:
        profile = liner_profile(os.path.join(run, "scenario.resolved.yaml"))
    except OSError:
        return "?"
    return os.path.splitext(os.path.basename(profile))[0] if profile else "smooth shell"


def load_case(runs, case):
    report_file = os.path.join(runs, case, "report", "report.json")
    summary_file = os.path.join(runs, case, "summary.json")
    if not (os.path.exists(report_file) and os.path.exists(summary_file)):
        return None
    with open(report_file) as f:
        report = json.load(f)
    with open(summary_file) as f:
        summary = json.load(f)
    summary["liner_profile"] = liner_of(os.path.join(runs, case))
    return report, summary


def power_table(cases, measured):
    lines = ["| case | liner | balls | rpm | rotation (W) | normal | tangential | sliding | clamp | dissipation (W) | "
             "artificial | reference | difference |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"]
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
            f"| {case} | {summary['liner_profile']} | {summary['balls']} | {rpm:.2f} | {pm(rotation)} | {share['normal']:.1f} % | "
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
            f"{wall_text(summary)} | {summary['particle_steps_per_s']:.2e} | {summary['threads']} |")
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


def results_section(runs, image_dir):
    cases = [(c, loaded) for c in ORDER if (loaded := load_case(runs, c))]
    missing = [c for c in ORDER if c not in dict(cases)]
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    lines = ["Every number in this section is averaged over the study's window 2.5-5 s with its standard error "
             "(batch means; docs/report.md). Case 1's measured power is the calibration reference; cases 2-4 are "
             "predictions (their measurements are not in the repository).", ""]
    if missing:
        lines += [f"Not yet run: {', '.join(missing)} (`tools/lab-mill/study.sh {' '.join(missing)}`).", ""]
    lines += ["### Power", "", "Dissipation shares are of the total dissipation (normal + tangential + sliding + "
              "clamp loss); artificial power = rotation - dissipation.", ""]
    lines += power_table(cases, measured_powers(repo)) + [""]
    lines += ["### Charge motion and cost", "", "Shoulder and toe from 6 o'clock where the position density limit "
              "contour leaves the liner; balls carried by the liner: in its valleys and moving with it in the final "
              "state (docs/report.md). Wall time on this project's 2-core machine, shared with other work.", ""]
    lines += motion_table(cases) + [""]
    for case, _ in cases:
        figures = copy_figures(runs, case, image_dir)
        if figures:
            lines += [f"#### {case}", ""] + [f"![{case} {f}](img/lab-mill/{f})" for f in figures] + [""]
    return lines, len(cases)


def main():
    runs, output = sys.argv[1], sys.argv[2]
    docs = os.path.dirname(os.path.abspath(output))
    image_dir = os.path.join(docs, "img", "lab-mill")
    if not os.path.exists(output):
        sys.exit(f"write_study.py: {output} not found (it holds the study's hand-written parts and the lines "
                 f"{BEGIN!r} and {END!r} between which the results go)")
    with open(output) as f:
        text = f.read()
    begin, end = text.find(BEGIN), text.find(END)
    if begin < 0 or end < begin:
        sys.exit(f"write_study.py: {output} lacks the line {BEGIN!r} followed by the line {END!r}")
    os.makedirs(image_dir, exist_ok=True)
    lines, count = results_section(runs, image_dir)
    text = text[:begin + len(BEGIN)] + "\n" + "\n".join(lines) + "\n" + text[end:]
    with open(output, "w") as f:
        f.write(text)
    print(f"wrote the results of {count} cases into {output}")


if __name__ == "__main__":
    main()
