#!/usr/bin/env python3
"""tools/liners/make_lab_liners.py: version 2 of the Perfecto stand-in follows its two rules, and the
generator reproduces every committed lab liner byte for byte (version 1 unchanged).

The rules are checked on the committed file with this test's own arithmetic: the mean diameter
by the shoelace area of the profile's polygon, b from the file's outermost radius (where A and B
meet), h_A from its innermost; no seat locks (tools/liners/valley_seats.py, tested on known V
valleys by test_valley_seats.py); and the profile rebuilt here on every grid value below b, with
its wave height found here for the same mean diameter, fails the rule."""
import filecmp
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "liners"))
import valley_seats  # noqa: E402

LINERS = os.path.join(ROOT, "scenarios", "lab-mill", "liners")
SHELL, PLATES, DIAMETER, BALL = 0.400, 40, 0.772, 0.0075
MU, MARGIN, GRID = 0.75, 5.0, 0.0005


def shoelace_mean_diameter(angles_deg, radii, plates):
    """The diameter of the circle with the area inside the whole ring of plates."""
    x = [r * math.sin(math.radians(a)) for a, r in zip(angles_deg, radii)]
    z = [r * math.cos(math.radians(a)) for a, r in zip(angles_deg, radii)]
    # one plate's polygon with the axis: the triangle fan from the origin
    area = 0.5 * sum(x[k] * z[k - 1] - x[k - 1] * z[k] for k in range(1, len(x)))
    return 2.0 * math.sqrt(plates * area / math.pi)


def raised_cosine_plate(base, a_height, points=90):
    """The version-2 repeat as the rule defines it, written here independently of the generator."""
    angles, radii = [], []
    for plate, height in ((0, a_height), (1, 0.6 * a_height)):
        for k in range(points + plate):
            u = k / points
            angles.append(4.5 * (plate + u))
            radii.append(SHELL - base - height * (1.0 - math.cos(2.0 * math.pi * u)) / 2.0)
    return angles, radii


def wave_for_diameter(base):
    low, high = 0.0, 0.05
    for _ in range(100):
        mid = 0.5 * (low + high)
        if shoelace_mean_diameter(*raised_cosine_plate(base, mid), PLATES) > DIAMETER:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


class PerfectoVersion2(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.angles, cls.radii = valley_seats.read_profile(os.path.join(LINERS, "perfecto_abab_v2.csv"))
        cls.base = SHELL - max(cls.radii)

    def test_mean_diameter(self):
        self.assertAlmostEqual(shoelace_mean_diameter(self.angles, self.radii, PLATES), DIAMETER, delta=1e-6)

    def test_the_base_is_on_the_grid_and_the_waves_follow_the_shape(self):
        self.assertAlmostEqual(self.base / GRID, round(self.base / GRID), delta=1e-6)
        self.assertGreater(self.base, 0.0)
        a_height = SHELL - self.base - min(self.radii)
        angles, radii = raised_cosine_plate(round(self.base / GRID) * GRID, a_height)
        self.assertEqual(len(radii), len(self.radii))
        for r, expected in zip(self.radii, radii):
            self.assertAlmostEqual(r, expected, delta=1e-9)

    def test_no_seat_locks(self):
        found = valley_seats.seats(self.angles, self.radii, 9.0, BALL)
        self.assertEqual(len(found), 2, found)  # the valleys where A meets B and B meets A
        self.assertEqual(valley_seats.locking_seats(found, MU, MARGIN), [])

    def test_every_grid_value_below_fails_the_rule(self):
        for k in range(round(self.base / GRID)):
            below = k * GRID
            found = valley_seats.seats(*raised_cosine_plate(below, wave_for_diameter(below)), 9.0, BALL)
            self.assertTrue(valley_seats.locking_seats(found, MU, MARGIN), (below, found))


class Generator(unittest.TestCase):
    def test_reproduces_the_committed_liners(self):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([sys.executable, os.path.join(ROOT, "tools", "liners", "make_lab_liners.py"),
                            "--out", out, "--no-plot"], check=True, stdout=subprocess.DEVNULL)
            for name in ("perfecto_abab_v2.csv", "perfecto_abab_v1.csv", "duolift_eu.csv"):
                self.assertTrue(filecmp.cmp(os.path.join(out, name), os.path.join(LINERS, name), shallow=False), name)

    def test_version_1_is_the_first_stand_in(self):
        # version 1: no base, A's wave for the same mean diameter (35.4 mm)
        angles, radii = valley_seats.read_profile(os.path.join(LINERS, "perfecto_abab_v1.csv"))
        self.assertEqual(max(radii), SHELL)
        expected = raised_cosine_plate(0.0, wave_for_diameter(0.0))[1]
        for r, e in zip(radii, expected):
            self.assertAlmostEqual(r, e, delta=1e-9)
        self.assertTrue(valley_seats.locking_seats(valley_seats.seats(angles, radii, 9.0, BALL), MU, 0.0))


if __name__ == "__main__":
    unittest.main()
