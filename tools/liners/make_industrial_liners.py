#!/usr/bin/env python3
"""Converts the measured Duolift plate profiles of the 5.8 m cement mill
(scenarios/industrial-wear/data/duolift_5p8m_profiles.csv) into plate profile files of the
liner reader (angle_deg,radius_m) in scenarios/industrial-wear/liners/, one per measurement:
duolift_5p8m_0h.csv, _2383h.csv, _7060h.csv, _12120h.csv.

The conversion (docs/decisions.md D47), as for the lab reconstruction of the same plate:
- the average profile of a measurement is its `avg` column, or the mean of `max` and `min`
  where the file gives ridge and valley (7060 h; a few stations there have max < min: read as
  given);
- z is read with the tangent-line datum (z up from the horizontal tangent at the lowest point of
  the 2.9 m shell), so the height above the curved shell is R - |(x, z) - (0, R)|;
- the stations run from -240 to +240 mm: the plate is extended to -+250 mm, both ends at the
  average of the two end values of z, so that neighbouring plates meet;
- x maps linearly onto the plate's 10 degree sector (36 plates a ring), rising angle along the
  liner's motion (the mill turns from -x to +x over the plate at the bottom).

Usage: /usr/bin/python3 tools/liners/make_industrial_liners.py
"""
import csv
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "scenarios", "industrial-wear", "data", "duolift_5p8m_profiles.csv")
OUT = os.path.join(ROOT, "scenarios", "industrial-wear", "liners")
SHELL_RADIUS_MM = 2900.0
SECTOR_DEG = 10.0
HALF_SPAN_MM = 250.0


def read_columns():
    rows = list(csv.DictReader(line for line in open(DATA) if not line.startswith("#")))
    x = [float(r["x_mm"]) for r in rows]
    if any(b <= a for a, b in zip(x, x[1:])):
        raise SystemExit(f"{DATA}: the stations x_mm are not increasing")
    profiles = {}
    for hours in ("0h", "2383h", "7060h", "12120h"):
        if hours + "_avg" in rows[0]:
            profiles[hours] = [float(r[hours + "_avg"]) for r in rows]
        else:
            profiles[hours] = [0.5 * (float(r[hours + "_max"]) + float(r[hours + "_min"])) for r in rows]
    return x, profiles


def plate_profile(x, z):
    end = 0.5 * (z[0] + z[-1])
    xs = [-HALF_SPAN_MM] + x + [HALF_SPAN_MM]
    zs = [end] + z + [end]
    heights = [SHELL_RADIUS_MM - math.hypot(xi, SHELL_RADIUS_MM - zi) for xi, zi in zip(xs, zs)]
    angles = [SECTOR_DEG * (xi + HALF_SPAN_MM) / (2 * HALF_SPAN_MM) for xi in xs]
    radii = [(SHELL_RADIUS_MM - h) / 1000.0 for h in heights]
    return angles, radii, heights


def main():
    os.makedirs(OUT, exist_ok=True)
    x, profiles = read_columns()
    for hours, z in profiles.items():
        angles, radii, heights = plate_profile(x, z)
        source = f"{hours}_avg" if hours != "7060h" else "mean of 7060h_max and 7060h_min (read as given)"
        path = os.path.join(OUT, f"duolift_5p8m_{hours}.csv")
        with open(path, "w") as out:
            out.write(f"# liner: Duolift plate of the 5.8 m cement mill after {hours} (docs/decisions.md D47), plates_per_ring: 36 (10 deg each)\n")
            out.write(f"# from scenarios/industrial-wear/data/duolift_5p8m_profiles.csv, column {source}: heights above the\n")
            out.write("# 2.9 m shell with the tangent-line datum, ends extended to +-250 mm at the average of the two end values\n")
            out.write("# of z, x mapped linearly onto the 10 deg sector (rising angle along the liner's motion).\n")
            out.write(f"# Made by tools/liners/make_industrial_liners.py; heights {min(heights):.1f} to {max(heights):.1f} mm.\n")
            out.write("# angle_deg: from the plate's start, rising along the liner's motion; radius_m: surface distance from the axis\n")
            out.write("angle_deg,radius_m\n")
            for a, r in zip(angles, radii):
                out.write(f"{a:.10g},{r:.10g}\n")
        print(f"{path}: {len(angles)} points, heights {min(heights):.1f}-{max(heights):.1f} mm")


if __name__ == "__main__":
    main()
