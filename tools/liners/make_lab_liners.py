#!/usr/bin/env python3
"""Reconstructs the two laboratory liners of docs/lab-mill.md#study-definition as plate profile files (angle_deg,radius_m),
frozen in scenarios/lab-mill/liners/ and plotted to docs/img/lab-liners.png.

The lab liners are published only as pictures: these are reconstructions, made exactly as
docs/lab-mill.md#study-definition says, and must not be changed to fit a power (a change needs another reason).

- perfecto_abab (40 repeats of 9 degrees): an A plate and a B plate of 4.5 degrees each, each a
  raised-cosine wave over its sector starting and ending on the shell, B 0.6 as high as A; A's
  height chosen so that the mean diameter is 0.772 m.
- duolift_eu (20 plates of 18 degrees): the industrial Duolift plate (scenarios/industrial-wear/
  data/duolift_5p8m_profiles.csv, column 0h_avg), heights read with the tangent-line datum (z up from
  the horizontal tangent at the lowest point of the 2.9 m shell, as the file's note advises;
  height above the curved shell = R - |(x, z) - (0, R)|), extended to x = +-250 mm with both ends
  at the average of the two end values of z, x mapped linearly onto the 18 degree sector (the
  mill turns from -x to +x at the bottom, which is the direction of rising angle in millsim's
  convention), heights scaled by one factor so that the mean diameter is 0.7636 m.

Mean diameters use the same polygon area as millsim (millsim::mean_diameter).
Usage: /usr/bin/python3 tools/liners/make_lab_liners.py [data_dir]
"""
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SHARED = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "scenarios", "industrial-wear", "data")
OUT = os.path.join(ROOT, "scenarios", "lab-mill", "liners")
SHELL_RADIUS = 0.400  # m, lab shell diameter 0.800 m


def mean_diameter(angles_deg, radii, plates):
    plate = sum(0.5 * radii[k - 1] * radii[k] * math.sin(math.radians(angles_deg[k] - angles_deg[k - 1]))
                for k in range(1, len(radii)))
    return 2.0 * math.sqrt(plates * plate / math.pi)


def scale_to(target, make, plates, high):
    """The factor s in [0, high] with mean_diameter(make(s)) == target (bisection; the diameter
    falls as s grows while the liner stays well inside the shell)."""
    low = 0.0
    for _ in range(200):
        s = 0.5 * (low + high)
        angles, radii = make(s)
        if mean_diameter(angles, radii, plates) > target:
            low = s
        else:
            high = s
    return 0.5 * (low + high)


def perfecto(amplitude, points_per_plate=90):
    angles, radii = [], []
    for plate, height in ((0, amplitude), (1, 0.6 * amplitude)):
        for k in range(points_per_plate + (1 if plate == 1 else 0)):
            u = k / points_per_plate
            angles.append(4.5 * (plate + u))
            radii.append(SHELL_RADIUS - height * 0.5 * (1.0 - math.cos(2.0 * math.pi * u)))
    return angles, radii


def duolift_heights():
    rows = [r for r in csv.DictReader(l for l in open(os.path.join(SHARED, "duolift_5p8m_profiles.csv"))
                                      if not l.startswith("#"))]
    x = [float(r["x_mm"]) for r in rows]
    z = [float(r["0h_avg"]) for r in rows]
    end = 0.5 * (z[0] + z[-1])
    x = [-250.0] + x + [250.0]
    z = [end] + z + [end]
    R = 2900.0  # mm, industrial shell radius
    heights = [R - math.hypot(xi, R - zi) for xi, zi in zip(x, z)]  # above the curved shell, mm
    return x, heights


def duolift(scale, x, heights):
    angles = [18.0 * (xi + 250.0) / 500.0 for xi in x]
    radii = [SHELL_RADIUS - scale * h / 1000.0 for h in heights]
    return angles, radii


def write(name, angles, radii, header):
    path = os.path.join(OUT, name + ".csv")
    with open(path, "w") as out:
        for line in header:
            out.write("# " + line + "\n")
        out.write("angle_deg,radius_m\n")
        for a, r in zip(angles, radii):
            out.write(f"{a:.10g},{r:.10g}\n")
    return path


def main():
    os.makedirs(OUT, exist_ok=True)
    a = scale_to(0.772, lambda s: perfecto(s), 40, 0.1)
    pa, pr = perfecto(a)
    write("perfecto_abab", pa, pr, [
        "liner: perfecto_abab (laboratory mill, docs/lab-mill.md#study-definition), plates_per_ring: 40 (one repeat = an A and a B plate, 9 deg)",
        "RECONSTRUCTION (the liner is published only as a picture): A and B plates of 4.5 deg, each a raised-cosine",
        f"wave starting and ending on the 0.400 m shell radius; A {1000 * a:.4f} mm high, B 0.6 of A; A's height",
        f"chosen for the mean diameter 0.772 m (got {mean_diameter(pa, pr, 40):.6f} m). Made by tools/liners/make_lab_liners.py.",
        "Frozen before the first full run: do not change it to fit the power.",
        "angle_deg: from the repeat's start, rising along the liner's motion (mill turning negatively about +y);",
        "radius_m: distance of the liner surface from the mill axis"])
    x, h = duolift_heights()
    s = scale_to(0.7636, lambda f: duolift(f, x, h), 20, 1.0)
    da, dr = duolift(s, x, h)
    write("duolift_eu", da, dr, [
        "liner: duolift_eu (laboratory mill, docs/lab-mill.md#study-definition), plates_per_ring: 20 (18 deg each)",
        "RECONSTRUCTION from the industrial Duolift plate (duolift_5p8m_profiles.csv, 0h_avg) as docs/lab-mill.md#study-definition says:",
        "heights above the 2.9 m shell with the tangent-line datum (the data file's advice), ends extended to",
        "+-250 mm at the average of the two end values of z, x mapped linearly onto the 18 deg sector (mill turning",
        f"from -x to +x at the bottom = rising angle), heights scaled by {s:.6f} for the mean diameter 0.7636 m",
        f"(got {mean_diameter(da, dr, 20):.6f} m). Made by tools/liners/make_lab_liners.py.",
        "Frozen before the first full run: do not change it to fit the power.",
        "angle_deg: from the plate's start, rising along the liner's motion; radius_m: surface distance from the axis"])
    print(f"perfecto_abab: A height {1000 * a:.3f} mm, mean diameter {mean_diameter(pa, pr, 40):.6f} m")
    print(f"duolift_eu: height scale {s:.6f}, mean diameter {mean_diameter(da, dr, 20):.6f} m")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: plot skipped (tools/install-deps.sh)")
        return
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5))
    for ax, (name, angles, radii, repeat) in zip(axes, (("perfecto_abab (9 deg repeat)", pa, pr, 9.0),
                                                        ("duolift_eu (18 deg plate)", da, dr, 18.0))):
        ax.plot(angles, [1000 * (SHELL_RADIUS - r) for r in radii], "-", lw=1.2)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("height above the shell (mm)")
        ax.set_xlim(0, repeat)
        ax.set_ylim(bottom=0)
    axes[-1].set_xlabel("angle along the liner's motion (deg)")
    fig.suptitle("laboratory liners, reconstructed (docs/lab-mill.md#study-definition); shell radius 0.400 m", fontsize=10)
    fig.tight_layout()
    path = os.path.join(ROOT, "docs", "img", "lab-liners.png")
    fig.savefig(path, dpi=110)
    print("plot:", path)


if __name__ == "__main__":
    main()
