#!/usr/bin/env python3
"""Reconstructs the laboratory liners of docs/lab-mill.md#study-definition as plate profile files (angle_deg,radius_m),
frozen in scenarios/lab-mill/liners/ and plotted to docs/img/lab-liners.png.

The lab liners are published only as pictures: these are reconstructions, made exactly as
docs/liners.md#the-laboratory-liners says, and must not be changed to fit a power (a change needs another reason).

- perfecto_abab_v2 (40 repeats of 9 degrees; the lab study's liner): an A plate and a B plate of
  4.5 degrees each, each a raised-cosine wave over its sector on a base of constant thickness b
  (the same for A and B, so the plates meet at b above the shell), B's wave 0.6 of A's. Two rules
  fixed before any run: the mean diameter is 0.772 m (A's wave height h_A for a given b), and b
  is the smallest value on a 0.5 mm grid for which no valley seats a 15 mm ball self-locking at
  mu = 0.75 with a 5 degree margin (every touched flank at least atan(0.75) + 5 = 41.9 degrees
  off the radial; tools/liners/valley_seats.py). The search walks the grid up from b = 0.
- perfecto_abab_v1 (the first stand-in, a ball-locking sensitivity case): the same waves with no
  base, starting and ending on the shell, A's height chosen for the mean diameter 0.772 m.
- duolift_eu (20 plates of 18 degrees): the industrial Duolift plate (scenarios/industrial-wear/
  data/duolift_5p8m_profiles.csv, column 0h_avg), heights read with the tangent-line datum (z up from
  the horizontal tangent at the lowest point of the 2.9 m shell, as the file's note advises;
  height above the curved shell = R - |(x, z) - (0, R)|), extended to x = +-250 mm with both ends
  at the average of the two end values of z, x mapped linearly onto the 18 degree sector (the
  mill turns from -x to +x at the bottom, which is the direction of rising angle in millsim's
  convention), heights scaled by one factor so that the mean diameter is 0.7636 m.

Mean diameters use the same polygon area as millsim (millsim::mean_diameter).
Usage: /usr/bin/python3 tools/liners/make_lab_liners.py [--data DIR] [--out DIR] [--no-plot]
"""
import argparse
import csv
import math
import os

import valley_seats

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SHELL_RADIUS = 0.400  # m, lab shell diameter 0.800 m
PERFECTO_PLATES = 40  # repeats of 9 degrees
PERFECTO_DIAMETER = 0.772  # m, mean diameter
BALL_RADIUS = 0.0075  # m, the lab mill's 15 mm balls
LOCK_MU, LOCK_MARGIN_DEG = 0.75, 5.0
BASE_GRID = 0.0005  # m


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


def perfecto(amplitude, base=0.0, points_per_plate=90):
    angles, radii = [], []
    for plate, height in ((0, amplitude), (1, 0.6 * amplitude)):
        for k in range(points_per_plate + (1 if plate == 1 else 0)):
            u = k / points_per_plate
            angles.append(4.5 * (plate + u))
            radii.append(SHELL_RADIUS - base - height * 0.5 * (1.0 - math.cos(2.0 * math.pi * u)))
    return angles, radii


def perfecto_wave_for(base):
    """A's wave height on a base of thickness `base` for the mean diameter 0.772 m."""
    return scale_to(PERFECTO_DIAMETER, lambda s: perfecto(s, base), PERFECTO_PLATES, 0.1)


def perfecto_seats(base):
    amplitude = perfecto_wave_for(base)
    angles, radii = perfecto(amplitude, base)
    return amplitude, valley_seats.seats(angles, radii, 9.0, BALL_RADIUS)


def locks(found):
    return bool(valley_seats.locking_seats(found, LOCK_MU, LOCK_MARGIN_DEG))


def smallest_base():
    """The rule's b: the first grid value from 0 up whose valleys lock no ball; also the grid
    values below it that lock (b, h_A, seats, [(b, locking seats)])."""
    rejected = []
    for k in range(int(0.014 / BASE_GRID)):
        base = k * BASE_GRID
        amplitude, found = perfecto_seats(base)
        if not locks(found):
            return base, amplitude, found, rejected
        rejected.append((base, found))
    raise SystemExit("make_lab_liners: no base under 14 mm locks no ball (the rule has no answer)")


def seat_lines(found):
    return [f"  {valley_seats.describe(seat, LOCK_MU, LOCK_MARGIN_DEG)}" for seat in found]


def duolift_heights(data_dir):
    rows = [r for r in csv.DictReader(l for l in open(os.path.join(data_dir, "duolift_5p8m_profiles.csv"))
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


def write(out_dir, name, angles, radii, header):
    path = os.path.join(out_dir, name + ".csv")
    with open(path, "w") as out:
        for line in header:
            out.write("# " + line + "\n")
        out.write("angle_deg,radius_m\n")
        for a, r in zip(angles, radii):
            out.write(f"{a:.10g},{r:.10g}\n")
    return path


COORDINATES = ["angle_deg: from the repeat's start, rising along the liner's motion (mill turning negatively about +y);",
               "radius_m: distance of the liner surface from the mill axis"]


def make_perfecto_v1(out_dir):
    a, found = perfecto_seats(0.0)
    angles, radii = perfecto(a)
    flanks = sorted(f.off_radial_deg for f in found[0].flanks)
    holds_from = math.tan(math.radians(0.5 * sum(flanks)))
    write(out_dir, "perfecto_abab_v1", angles, radii, [
        "liner: perfecto_abab_v1 (laboratory mill, docs/liners.md#the-laboratory-liners), plates_per_ring: 40 (one repeat = an A and a B plate, 9 deg)",
        "VERSION 1, A BALL-LOCKING SENSITIVITY CASE: its valleys seat a 15 mm ball in a wedge of flanks "
        f"{flanks[0]:.1f} and {flanks[1]:.1f} deg off the radial,",
        f"which holds the ball by friction alone once mu exceeds {holds_from:.2f} (tools/liners/valley_seats.py); "
        "the lab study's liner is perfecto_abab_v2.",
        "RECONSTRUCTION (the liner is published only as a picture): A and B plates of 4.5 deg, each a raised-cosine",
        f"wave starting and ending on the 0.400 m shell radius; A {1000 * a:.4f} mm high, B 0.6 of A; A's height",
        f"chosen for the mean diameter 0.772 m (got {mean_diameter(angles, radii, 40):.6f} m). Made by tools/liners/make_lab_liners.py.",
        "Frozen before the first full run: do not change it to fit the power."] + COORDINATES)
    print(f"perfecto_abab_v1: A height {1000 * a:.3f} mm, mean diameter {mean_diameter(angles, radii, 40):.6f} m")
    return angles, radii


def make_perfecto_v2(out_dir):
    base, a, found, rejected = smallest_base()
    angles, radii = perfecto(a, base)
    below = rejected[-1] if rejected else None
    numerics = (f"valley_seats numerics: the profile's polyline as written (90 points a plate), centre angles swept every "
                f"{valley_seats.SWEEP_STEP_DEG} deg, the outermost clear centre in closed form (the ray's first "
                f"entry into a segment's capsule), seats refined by golden-section search to 1e-9 rad, a side touched within "
                f"{valley_seats.CONTACT_TOLERANCE:g} m")
    write(out_dir, "perfecto_abab_v2", angles, radii, [
        "liner: perfecto_abab_v2 (laboratory mill, docs/liners.md#the-laboratory-liners), plates_per_ring: 40 (one repeat = an A and a B plate, 9 deg)",
        "THE LAB STUDY'S LINER (version 2). RECONSTRUCTION (the liner is published only as a picture): A and B plates",
        "of 4.5 deg, each a raised-cosine wave over its sector on a base of constant thickness b (the same for A and B,",
        "so the plates meet at b above the 0.400 m shell radius), B's wave 0.6 of A's.",
        "Rules fixed before any run: (1) the mean diameter is 0.772 m (A's wave height h_A for the given b);",
        "(2) b is the smallest value on a 0.5 mm grid for which no valley seats a 15 mm ball self-locking at",
        f"mu = {LOCK_MU} with a {LOCK_MARGIN_DEG:g} deg margin: every flank a seated ball touches stands at least "
        f"{valley_seats.lock_limit_deg(LOCK_MU, LOCK_MARGIN_DEG):.1f} deg off the radial.",
        f"Result: b = {1000 * base:.1f} mm, h_A = {1000 * a:.4f} mm (B's wave {600 * a:.4f} mm), mean diameter "
        f"{mean_diameter(angles, radii, 40):.6f} m; seats:"] +
        seat_lines(found) +
        ([f"b = {1000 * below[0]:.1f} mm (the grid value below) fails the rule:"] + seat_lines(valley_seats.locking_seats(below[1], LOCK_MU, LOCK_MARGIN_DEG))
         if below else []) +
        [numerics + ". Made by tools/liners/make_lab_liners.py.",
         "Frozen before the first run on it: do not change it to fit the power."] + COORDINATES)
    print(f"perfecto_abab_v2: b {1000 * base:.1f} mm, A wave {1000 * a:.3f} mm, mean diameter {mean_diameter(angles, radii, 40):.6f} m")
    for line in seat_lines(found):
        print(line)
    return angles, radii


def make_duolift(out_dir, data_dir):
    x, h = duolift_heights(data_dir)
    s = scale_to(0.7636, lambda f: duolift(f, x, h), 20, 1.0)
    da, dr = duolift(s, x, h)
    write(out_dir, "duolift_eu", da, dr, [
        "liner: duolift_eu (laboratory mill, docs/lab-mill.md#study-definition), plates_per_ring: 20 (18 deg each)",
        "RECONSTRUCTION from the industrial Duolift plate (duolift_5p8m_profiles.csv, 0h_avg) as docs/lab-mill.md#study-definition says:",
        "heights above the 2.9 m shell with the tangent-line datum (the data file's advice), ends extended to",
        "+-250 mm at the average of the two end values of z, x mapped linearly onto the 18 deg sector (mill turning",
        f"from -x to +x at the bottom = rising angle), heights scaled by {s:.6f} for the mean diameter 0.7636 m",
        f"(got {mean_diameter(da, dr, 20):.6f} m). Made by tools/liners/make_lab_liners.py.",
        "Frozen before the first full run: do not change it to fit the power.",
        "angle_deg: from the plate's start, rising along the liner's motion; radius_m: surface distance from the axis"])
    print(f"duolift_eu: height scale {s:.6f}, mean diameter {mean_diameter(da, dr, 20):.6f} m")
    return da, dr


def plot(liners, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: plot skipped (tools/install-deps.sh)")
        return
    fig, axes = plt.subplots(len(liners), 1, figsize=(9, 2.6 * len(liners)))
    for ax, (name, angles, radii, repeat) in zip(axes, liners):
        ax.plot(angles, [1000 * (SHELL_RADIUS - r) for r in radii], "-", lw=1.2)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("height above the shell (mm)")
        ax.set_xlim(0, repeat)
        ax.set_ylim(bottom=0)
        ax.set_aspect("auto")
    axes[-1].set_xlabel("angle along the liner's motion (deg)")
    fig.suptitle("laboratory liners, reconstructed (docs/liners.md#the-laboratory-liners); shell radius 0.400 m", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print("plot:", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", default=os.path.join(ROOT, "scenarios", "industrial-wear", "data"),
                        help="the folder of duolift_5p8m_profiles.csv")
    parser.add_argument("--out", default=os.path.join(ROOT, "scenarios", "lab-mill", "liners"))
    parser.add_argument("--no-plot", action="store_true", help="leave docs/img/lab-liners.png as it is")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    v2 = make_perfecto_v2(args.out)
    v1 = make_perfecto_v1(args.out)
    duolift_eu = make_duolift(args.out, args.data)
    if not args.no_plot:
        plot([("perfecto_abab_v2 (9 deg repeat; the lab study's liner)", *v2, 9.0),
              ("perfecto_abab_v1 (9 deg repeat; locks balls: a sensitivity case)", *v1, 9.0),
              ("duolift_eu (18 deg plate)", *duolift_eu, 18.0)], os.path.join(ROOT, "docs", "img", "lab-liners.png"))


if __name__ == "__main__":
    main()
