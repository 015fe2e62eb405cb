#!/usr/bin/env python3
"""Where a ball seats in a liner profile's valleys, and how steep the flanks it touches are.

Usage: /usr/bin/python3 tools/liners/valley_seats.py PROFILE.csv PLATE_DEG BALL_RADIUS_M [MU]

For each valley of one plate (profile copied to both neighbours), finds the outermost position of
a ball's centre that keeps the ball clear of the profile (radial bisection on a 0.005 degree
sweep), and the angle between its contact normals and the inward radial. A ball wedged between
flanks whose normals stand more than 90 - atan(MU) degrees from the radial (flanks less than
atan(MU) off the radial) is self-locking by friction (docs/lab-mill.md). Needs python3-numpy."""
import csv
import math
import sys

import numpy as np


def read_profile(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    return np.radians([float(r["angle_deg"]) for r in rows]), np.array([float(r["radius_m"]) for r in rows])


def main():
    path, plate, radius = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    mu = float(sys.argv[4]) if len(sys.argv) > 4 else 0.75
    angle, r = read_profile(path)
    span = math.radians(plate)
    angle = np.concatenate([angle - span, angle, angle + span])
    r = np.concatenate([r, r, r])
    dense = np.linspace(angle.min(), angle.max(), 20000)
    rd = np.interp(dense, angle, r)
    px, pz = rd * np.sin(dense), rd * np.cos(dense)
    seats = []
    for degrees in np.arange(-1.0, plate + 1.0, 0.005):
        a = math.radians(degrees)
        low, high = rd.min() - 2 * radius, rd.max()
        for _ in range(40):
            mid = 0.5 * (low + high)
            clear = np.min(np.hypot(px - mid * math.sin(a), pz - mid * math.cos(a))) > radius
            low, high = (mid, high) if clear else (low, mid)
        seats.append((degrees, low))
    print(f"{path}: ball radius {radius} m, friction angle {math.degrees(math.atan(mu)):.1f} deg")
    for k in range(1, len(seats) - 1):
        (d, c), (_, before), (_, after) = seats[k], seats[k - 1], seats[k + 1]
        if not (c >= before and c > after) or not (0.0 <= d < plate):
            continue
        a = math.radians(d)
        cx, cz = c * math.sin(a), c * math.cos(a)
        near = np.hypot(px - cx, pz - cz) < radius + 2e-5
        normals = [math.degrees(math.acos(max(-1.0, min(1.0, (-(cx - x) * cx - (cz - z) * cz) / c /
                                                          math.hypot(cx - x, cz - z)))))
                   for x, z in zip(px[near], pz[near])]
        off_radial = 90.0 - max(normals)
        print(f"  seat at {d:.2f} deg: centre {c:.4f} m from the axis; contact normals up to {max(normals):.0f} deg "
              f"from the inward radial (flank {off_radial:.0f} deg off the radial: "
              f"{'self-locking' if math.tan(math.radians(off_radial)) < mu else 'not locking'} for mu = {mu})")


if __name__ == "__main__":
    main()
